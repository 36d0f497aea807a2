% columns.lp -- each joint's motion subspace seen from the root: the columns of the Jacobians.
%
%   col(R) = Ad(pose(R)) S_R      a twist [angular; linear] in root axes, reference point the root's
%                                 origin, per unit of the joint's coordinate (sign included)
% A free flyer's col(R) is its six columns side by side (6 x 6), one per DoF of qd = [linear; angular].
% Built for the segments a query's Jacobian or centre of mass needs (demand.lp keeps only those).

var(col(R), twist, 6 * D) :- seg_parent(R, _), seg_nv(R, D).

closure(joint_column(R), joint_column) :- seg_parent(R, _), active(columns).
arg(joint_column(R), pose, pose(R)) :- closure(joint_column(R), _).
arg(joint_column(R), out, col(R)) :- closure(joint_column(R), _).
variant(joint_column(R), V, X) :- closure(joint_column(R), _), seg_variant(R, V, X).

site(joint_column(R), R, outward, 7) :- closure(joint_column(R), _).
