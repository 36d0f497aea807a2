% segments.lp -- frames that move together.
%
% A segment is a maximal set of frames connected by static tree edges; it starts at its reference
% frame: the root, or the frame a tree joint moves. Quantities of motion (twists, accelerations,
% wrenches, inertias) live in segment reference frames; other frames are constant offsets from them.

% moving_edge(E): E is a joint. static(E): E is a static pose.
moving_edge(J) :- joint(J).
static(X) :- static_edge(X, _, _).

% segment_ref(R): R is a reference frame: the root, or the frame a tree joint enters its cluster by.
segment_ref(R) :- root(R), depth(R, 0).
segment_ref(R) :- entry(_, R, _, _, _).

% seg(F, R): frame F belongs to the segment whose reference frame is R (its cluster's entry frame).
seg(F, R) :- segment_ref(R), cluster(R, C), cluster(F, C), depth(F, _).

% static_offset(F, P, X, Dir): F's constant pose in its segment = P's constant pose composed with the
% pose X (Dir = fwd) or its inverse (Dir = inv). The code generator folds these numbers.
static_offset(F, P, X, Dir) :- tree_edge(X, P, F, Dir), static(X).

% fixes_axis(F, Ax): F's constant rotation in its segment maps principal axis Ax (x, y, z) to itself
% exactly, as every pose X on its path does (rotation_fixes, translator: R e_Ax = e_Ax to the last bit);
% so a joint about Ax from F rotates its segment about Ax alone (calls.lp's congruence_kernel).
fixes_axis(R, Ax) :- segment_ref(R), axis_index(Ax, _).
fixes_axis(F, Ax) :- static_offset(F, P, X, _), fixes_axis(P, Ax), pose_coord(C, X, _), rotation_fixes(C, Ax).
% axis_index(Ax, I): principal axis Ax is coordinate I of a 3-vector.
axis_index(x, 0). axis_index(y, 1). axis_index(z, 2).

% permuted(F): F's constant rotation in its segment is a signed permutation (within the scalar form's 4-ulp
% snap), as every pose on its path is (rotation_signed_permutation, translator): the scalar form finds its
% products by 0 and +-1 and drops them (calls.lp's congruence_kernel).
permuted(R) :- segment_ref(R).
permuted(F) :- static_offset(F, P, X, _), permuted(P), pose_coord(C, X, _), rotation_signed_permutation(C).

% seg_joint(R, J, P, Dir): segment R is moved by joint J from frame P of the parent segment.
seg_joint(R, J, P, Dir) :- entry(_, R, J, P, Dir).

% seg_variant(R, V, X): the joint moving segment R has kind, axis and sign X (V = kind | axis | sign);
% every operator of a joint is specialised on these.
seg_variant(R, kind, K) :- seg_joint(R, J, _, _), joint_kind(J, K).
seg_variant(R, axis, A) :- seg_joint(R, J, _, _), joint_axis(J, A).
seg_variant(R, sign, S) :- seg_joint(R, J, _, _), joint_sign(J, S).

% seg_free(R): segment R is moved by a free flyer (six DoF, S the identity).
seg_free(R) :- seg_joint(R, J, _, _), joint_kind(J, free).

% seg_spherical(R): segment R is moved by a spherical joint (three DoF, S = [I3; 0]).
seg_spherical(R) :- seg_joint(R, J, _, _), joint_kind(J, spherical).

% seg_nv(R, N): the joint moving segment R has N velocity DoF.
seg_nv(R, N) :- seg_joint(R, J, _, _), joint_dof(J, _, N).

% seg_parent(R, Rp): the parent segment of R.
seg_parent(R, Rp) :- seg_joint(R, _, P, _), seg(P, Rp).

% joint_sign(J, S): +1 when the tree walks J in its own direction, -1 when backwards (q negated).
joint_sign(J, 1)  :- seg_joint(_, J, _, fwd).
joint_sign(J, -1) :- seg_joint(_, J, _, inv).
% A free flyer's pose is of its child w.r.t. its parent: the tree must walk it in its own direction.
error(free_flyer_reversed, J, none) :- seg_joint(_, J, _, inv), joint_kind(J, free).
error(spherical_reversed, J, none) :- seg_joint(_, J, _, inv), joint_kind(J, spherical).   % likewise

% seg_depth(R, D): depth of a segment in the tree of segments (the root segment has depth 0).
seg_depth(R, D) :- segment_ref(R), depth(R, D).

% body_segment(B, R): rigid body B moves with segment R (all its frames are in R).
body_segment(B, R) :- in_body(F, B), seg(F, R).
error(body_split, B, R) :- body_segment(B, R), body_segment(B, R2), R < R2.

% tree_joint(J): J is a tree edge; loop_joint(J): J closes a kinematic loop.
tree_joint(J) :- seg_joint(_, J, _, _).
loop_joint(J) :- joint(J), edge_class(J, C), C != tree.
