% support.lp -- the support relation of the joint-space quantities (Featherstone's lambda, RBDA 6.1).
%
%   supports(R, A):  the joint moving segment A supports segment R (A is R or an ancestor of R that
%                    a joint moves); exactly the nonzeros (i, j), j <= i in the tree, of M
%   nv(N):           N velocity DoFs, the joints' nv summed (1 a revolute or prismatic joint, 6 a free flyer,
%                    0 a mimic follower)
% Derived from R upwards, one step per parent: linear in depth per joint, and only when a query asks
% for the whole joint-space matrix (active(support)).

nv(N) :- N = #sum{ D, J : tree_joint(J), joint_dof(J, _, D), not follower(J) }.   % followers: mimic.lp

supports(R, R) :- seg_parent(R, _), active(support).
supports(R, Ap) :- supports(R, A), seg_parent(A, Ap), seg_parent(Ap, _).
