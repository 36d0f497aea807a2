% joint_order.lp -- the order of the joints in the joint arrays (q, qd, qdd, tau; solver.joints).
%
%   joint_order(J, I): tree joint J is joint I (from 0) of the joint arrays; its slices of q and of
%                      qd, qdd, tau follow the slices of the joints before it, back to back.
%   idx_q(J, S), idx_v(J, S): J's slice of q starts at S, of qd, qdd, tau at S (the end of this file).
%
% A model that records its own joint order (kl:joint-index; an MJCF model: MuJoCo's m.joint(i), the
% qpos/qvel order) keeps it. Otherwise the order is Pinocchio's URDF reader's: depth first from the
% root over the tree of frames, the children of a frame by name (the last segment of the frame's IRI,
% percent-decoded: the model's own name), equal names by IRI. For a URDF a link's children are its
% joints' frames, fixed joints included, so this is the walk over links by joint name that Pinocchio
% makes. Joints without a recorded index come first, in that order, and the recorded ones follow by
% index (an MJCF model given a floating base: the free flyer, then MuJoCo's joints).
%
% Linear in the frames: the depth-first successor of a frame is its first child or, for a leaf, the next
% sibling of the nearest frame on its way back to the root (itself included) that has one; walking the
% successors from the root counts the joints. Only the sorting of a frame's children is quadratic, in
% their number.
%
% Input facts: frame_own_name(F, Name) (translator/facts.py: the last segment of F's IRI, decoded),
% joint_index(J, I) (kl:joint-index), instance_joint(J, I) and robot_instance(I, Prefix, NS, Rank) (systems).

% indexed(J): the model records tree joint J's place in its joint order; walked: some joint has none.
indexed(J) :- joint_index(J, _), tree_joint(J).
walked :- tree_joint(J), not indexed(J).

% child_before(A, B): A and B are children of one frame, and A comes first (by name, then IRI).
child_before(A, B) :- walked, parent(A, P), parent(B, P), frame_own_name(A, NA), frame_own_name(B, NB),
                      NA < NB.
child_before(A, B) :- walked, parent(A, P), parent(B, P), frame_own_name(A, N), frame_own_name(B, N),
                      A < B.
% child_rank(F, K): F is child K (from 0) of its parent.
child_rank(F, K) :- walked, parent(F, _), K = #count{ A : child_before(A, F) }.
% next_child(A, B): B is the child right after its sibling A.
next_child(A, B) :- parent(A, P), parent(B, P), child_rank(A, K), child_rank(B, K + 1).
has_next_child(A) :- next_child(A, _).

% back_from(L, A): walking back from leaf L, the traversal passes A (L itself, then each parent of a
% frame that is its parent's last child).
back_from(L, L) :- walked, leaf(L).
back_from(L, P) :- back_from(L, A), not has_next_child(A), parent(A, P).

% preorder_next(F, G): G follows F in the depth-first pre-order of frames.
preorder_next(F, G) :- parent(G, F), child_rank(G, 0).
preorder_next(L, G) :- back_from(L, A), next_child(A, G).

% walked_joint(F, J): tree joint J, without a recorded index, moves frame F (its segment's reference).
walked_joint(F, J) :- seg_joint(F, J, _, _), not indexed(J).
walked_frame(F) :- walked_joint(F, _).

% joints_up_to(F, K): K joints without a recorded index move F or frames before F in pre-order.
joints_up_to(R, 0) :- walked, root(R), depth(R, 0).
joints_up_to(G, K + 1) :- joints_up_to(F, K), preorder_next(F, G), walked_frame(G).
joints_up_to(G, K) :- joints_up_to(F, K), preorder_next(F, G), not walked_frame(G).

% walked_joints(N), indexed_joints(N): the number of tree joints without and with a recorded index.
walked_joints(N) :- N = #count{ J : tree_joint(J), not indexed(J) }.
indexed_joints(N) :- N = #count{ J : indexed(J) }.

% walk_place(J, W): tree joint J is the W-th (from 0) joint of the walk.
walk_place(J, K - 1) :- walked_joint(F, J), joints_up_to(F, K).
joint_order(J, W) :- walk_place(J, W), not in_system.

% A system of robot instances (translator/system.py: instance_joint(J, I), robot_instance(I, _, _, Rank))
% takes its joints instance by instance in the system's order (kl:rank), each instance's in the walk's
% order, as Pinocchio's appendModel appends a model's joints after those already there. Joints of no
% instance come first.
in_system :- instance_joint(_, _).
joint_rank(J, K) :- instance_joint(J, I), robot_instance(I, _, _, K), tree_joint(J).
joint_rank(J, -1) :- in_system, tree_joint(J), not instance_joint(J, _).
joint_order(J, P) :- in_system, walk_place(J, W), joint_rank(J, R),
                     P = #count{ J2 : walk_place(J2, _), joint_rank(J2, R2), R2 < R;
                                 J2 : walk_place(J2, W2), joint_rank(J2, R), W2 < W }.
joint_order(J, N + I) :- indexed(J), joint_index(J, I), walked_joints(N).

% The recorded indices number the indexed joints from 0, each once.
error(joint_index_repeated, J2, J1) :- indexed(J1), indexed(J2), joint_index(J1, I), joint_index(J2, I), J1 < J2.
error(joint_index_range, J, N) :- indexed(J), joint_index(J, I), indexed_joints(N), I >= N.

% -- the joint arrays' layout ----------------------------------------------------------------------------
% idx_q(J, S), idx_v(J, S): tree joint J's slice of q starts at S, its slices of qd, qdd and tau at S
% (Pinocchio's idx_q, idx_v): the joints in joint_order, each slice joint_dof's size, back to back. A mimic
% follower has no slice of its own and is at its leader's (Pinocchio's JointModelMimic).
% slice_start(K, Q, V): the joints before joint K (in joint_order) take Q entries of q and V of qd.
slice_size(J, NQ, NV) :- tree_joint(J), joint_dof(J, NQ, NV), not follower(J).
slice_size(J, 0, 0) :- follower(J).
slice_start(0, 0, 0).
slice_start(K + 1, Q + NQ, V + NV) :- slice_start(K, Q, V), joint_order(J, K), slice_size(J, NQ, NV).
idx_q(J, Q) :- joint_order(J, K), slice_start(K, Q, _), not follower(J).
idx_v(J, V) :- joint_order(J, K), slice_start(K, _, V), not follower(J).
idx_q(F, Q) :- mimic_leader(F, L), idx_q(L, Q).
idx_v(F, V) :- mimic_leader(F, L), idx_v(L, V).
