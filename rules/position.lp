% position.lp -- forward position kinematics: the pose of every frame w.r.t. the root.
%
%   rel(R)  = C(P) . J(q)        pose of segment R w.r.t. its parent segment's reference frame,
%                               C(P) the constant pose of the joint's parent-side frame P in that segment
%   pose(R) = pose(Rp) . rel(R)  pose of a segment's reference frame w.r.t. the root
%   pose(F) = pose(R) . C(F)     any other frame F of segment R
%
% Variables: var(V, Quantity, Size). pose(root) is the identity, a constant.

var(pose(F), pose, 12) :- seg(F, _).
var(rel(R), pose, 12) :- seg_joint(R, _, _, _).
var(const_pose(F), pose, 12) :- seg(F, R), F != R.
var(q(J), joint_position, 1) :- tree_joint(J).
constant(pose(R), identity) :- root(R), segment_ref(R).
constant(const_pose(F), static_chain) :- seg(F, R), F != R.

% joint_pose: rel(R) from q(J) about J's axis; offset is identity when P is its segment's reference.
closure(joint_pose(R), joint_pose) :- seg_joint(R, J, P, _), active(position).
arg(joint_pose(R), q, q(J)) :- seg_joint(R, J, _, _), active(position).
arg(joint_pose(R), offset, const_pose(P)) :- seg_joint(R, _, P, _), seg(P, Rp), P != Rp, active(position).
arg(joint_pose(R), out, rel(R)) :- seg_joint(R, _, _, _), active(position).
variant(joint_pose(R), V, X) :- seg_variant(R, V, X), active(position).
variant(joint_pose(R), offset, identity) :- seg_joint(R, _, P, _), seg(P, P), active(position).

% pose_compose of a segment reference frame.
closure(pose_segment(R), pose_compose) :- seg_parent(R, _), active(position).
arg(pose_segment(R), a, pose(Rp)) :- seg_parent(R, Rp), active(position).
arg(pose_segment(R), b, rel(R)) :- seg_parent(R, _), active(position).
arg(pose_segment(R), out, pose(R)) :- seg_parent(R, _), active(position).

% pose_compose of any other frame.
closure(pose_frame(F), pose_compose) :- seg(F, R), F != R, active(position).
arg(pose_frame(F), a, pose(R)) :- seg(F, R), F != R, active(position).
arg(pose_frame(F), b, const_pose(F)) :- seg(F, R), F != R, active(position).
arg(pose_frame(F), out, pose(F)) :- seg(F, R), F != R, active(position).

% site(C, R, Sweep, Rank): C runs for segment R in the given sweep; Rank orders steps within a segment.
site(joint_pose(R), R, outward, 1) :- closure(joint_pose(R), _).
site(pose_segment(R), R, outward, 2) :- closure(pose_segment(R), _).
site(pose_frame(F), R, outward, 9) :- closure(pose_frame(F), _), seg(F, R).
