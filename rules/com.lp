% com.lp -- the centre of mass of the moving bodies, its Jacobian and the total mass (Pinocchio's
% centerOfMass / jacobianCenterOfMass: the bodies fixed to the root do not count).
%
%   outward:  s(R) = [R_R h_R + m_R p_R; m_R]         first moment and mass of segment R, root axes
%   inward:   s(Rp) += s(R)                            subtree sums; s(root) starts at zero
%   root:     m = s(root).m,  com = s(root).h / m
%   final:    column of A in Jcom = (m_A v + w x h_A) / m,  [w; v] = col(A), s(A) = [h_A; m_A]
% Jcom is 3 x nv, row-major, in root axes: Jcom qd is the velocity of the centre of mass.

active(columns) :- active(com).

var(subtree_mass(R), first_moment_and_mass, 4) :- segment_ref(R).
var(com, position, 3) :- active(com).
var(mass, mass, 1) :- active(com).
var(jcom, com_jacobian, 3 * N) :- active(com), nv(N).
output(com) :- active(com).
output(mass) :- active(com).
output(jcom) :- active(com).

closure(com_zero, zero_array) :- active(com).
arg(com_zero, out, subtree_mass(R)) :- closure(com_zero, _), root(R), segment_ref(R).
variant(com_zero, n, 4) :- closure(com_zero, _).

closure(com_segment(R), com_segment) :- seg_parent(R, _), active(com).
arg(com_segment(R), pose, pose(R)) :- closure(com_segment(R), _).
arg(com_segment(R), inertia, inertia(R)) :- closure(com_segment(R), _).
arg(com_segment(R), out, subtree_mass(R)) :- closure(com_segment(R), _).

closure(com_up(R), com_to_parent) :- seg_parent(R, _), active(com).
arg(com_up(R), child, subtree_mass(R)) :- closure(com_up(R), _).
arg(com_up(R), parent, subtree_mass(Rp)) :- closure(com_up(R), _), seg_parent(R, Rp).

closure(com_total, com_total) :- active(com).
arg(com_total, sum, subtree_mass(R)) :- closure(com_total, _), root(R), segment_ref(R).
arg(com_total, com, com) :- closure(com_total, _).
arg(com_total, mass, mass) :- closure(com_total, _).

closure(com_column(R), com_column) :- seg_parent(R, _), active(com).
arg(com_column(R), col, col(R)) :- closure(com_column(R), _).
arg(com_column(R), sum, subtree_mass(R)) :- closure(com_column(R), _).
arg(com_column(R), mass, mass) :- closure(com_column(R), _).
arg(com_column(R), out, elem(jcom, col(J))) :- closure(com_column(R), _), seg_joint(R, J, _, _),
                                              not folded(com_column(R)).     % a mimic follower's: mimic.lp
variant(com_column(R), stride, N) :- closure(com_column(R), _), nv(N), not folded(com_column(R)).
variant(com_column(R), kind, free) :- closure(com_column(R), _), seg_variant(R, kind, free).     % six columns
variant(com_column(R), n, D) :- closure(com_column(R), _), seg_spherical(R), seg_nv(R, D).        % three

site(com_zero, R, outward, 0) :- closure(com_zero, _), root(R), segment_ref(R).
site(com_segment(R), R, outward, 6) :- closure(com_segment(R), _).
site(com_up(R), R, inward, 1) :- closure(com_up(R), _).
site(com_total, R, inward, 9) :- closure(com_total, _), root(R), segment_ref(R).
site(com_column(R), R, final, 1) :- closure(com_column(R), _).

role(com_segment, pose, in).         role(com_segment, inertia, in).  role(com_segment, out, out).
role(com_to_parent, child, in).      role(com_to_parent, parent, acc).
role(com_total, sum, in).            role(com_total, com, out).       role(com_total, mass, out).
role(com_column, col, in).           role(com_column, sum, in).       role(com_column, mass, in).
role(com_column, out, out).
