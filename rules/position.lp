% position.lp -- forward position kinematics: the pose of every frame w.r.t. the root.
%
%   rel(R)  = C(P) . J(q)        pose of segment R w.r.t. its parent segment's reference frame,
%                               C(P) the constant pose of the joint's parent-side frame P in that segment
%   pose(R) = pose(Rp) . rel(R)  pose of a segment's reference frame w.r.t. the root
%   pose(F) = pose(R) . C(F)     any other frame F of segment R
% The root's pose is the identity: for its child segments rel(R) is pose(R) itself (rel_of). Without
% twists (pure FPK) rel is not needed at all: pose(R) = (pose(Rp) . C(P)) . J(q) in one closure whose
% constant C(P) the generator writes into the code as literals.
%
% Variables: var(V, Quantity, Size). pose(root) is the identity, a constant.

var(pose(F), pose, 12) :- seg(F, _).
var(rel(R), pose, 12) :- seg_parent(R, Rp), not root(Rp).

% rel_of(R, V): the variable holding the pose of segment R w.r.t. its parent segment.
rel_of(R, rel(R)) :- seg_parent(R, Rp), not root(Rp).
rel_of(R, pose(R)) :- seg_parent(R, Rp), root(Rp).
needs_rel :- active(velocity).
var(const_pose(F), pose, 12) :- seg(F, R), F != R.
var(q(J), joint_position, N) :- tree_joint(J), joint_dof(J, N, _).
constant(pose(R), identity) :- root(R), segment_ref(R).
constant(const_pose(F), static_chain) :- seg(F, R), F != R.

% joint_pose: rel(R) from q(J) about J's axis; offset is identity when P is its segment's reference.
% Built when something needs rel, and for the root's children, whose rel is their pose.
joint_pose_site(R) :- seg_parent(R, _), active(position), needs_rel.
joint_pose_site(R) :- seg_parent(R, Rp), root(Rp), active(position).
closure(joint_pose(R), joint_pose) :- joint_pose_site(R).
arg(joint_pose(R), q, q(J)) :- joint_pose_site(R), seg_joint(R, J, _, _).
arg(joint_pose(R), offset, const_pose(P)) :- joint_pose_site(R), seg_joint(R, _, P, _), seg(P, Rp), P != Rp.
arg(joint_pose(R), out, V) :- joint_pose_site(R), rel_of(R, V).
variant(joint_pose(R), V, X) :- joint_pose_site(R), seg_variant(R, V, X).
variant(joint_pose(R), offset, identity) :- joint_pose_site(R), seg_joint(R, _, P, _), seg(P, P).

% A continuous joint's q(J) is (cos, sin) of its angle: its joint motion reads them (variant coords).
variant(joint_pose(R), coords, cos_sin) :- joint_pose_site(R), seg_joint(R, J, _, _), continuous_joint(J).

% pose_compose of a segment reference frame whose parent moves.
closure(pose_segment(R), pose_compose) :- seg_parent(R, Rp), not root(Rp), active(position), needs_rel.
arg(pose_segment(R), a, pose(Rp)) :- closure(pose_segment(R), _), seg_parent(R, Rp).
arg(pose_segment(R), b, rel(R)) :- closure(pose_segment(R), _).
arg(pose_segment(R), out, pose(R)) :- closure(pose_segment(R), _).

% pose_joint: pure FPK, pose(R) = (pose(Rp) . C(P)) . J(q) for segments whose parent moves; when the
% query outputs pose(P) anyway, pose(R) = pose(P) . J(q) from it.
closure(pose_joint(R), pose_joint) :- seg_parent(R, Rp), not root(Rp), active(position), not needs_rel.
joint_from_output(R, P) :- closure(pose_joint(R), _), seg_joint(R, _, P, _), output(pose(P)).
joint_from_offset(R, P) :- closure(pose_joint(R), _), seg_joint(R, _, P, _), seg(P, Rp), P != Rp,
                           not output(pose(P)).
arg(pose_joint(R), parent, pose(P)) :- joint_from_output(R, P).
arg(pose_joint(R), parent, pose(Rp)) :- closure(pose_joint(R), _), seg_parent(R, Rp), not joint_from_output(R, _).
arg(pose_joint(R), offset, const_pose(P)) :- joint_from_offset(R, P).
arg(pose_joint(R), q, q(J)) :- closure(pose_joint(R), _), seg_joint(R, J, _, _).
arg(pose_joint(R), out, pose(R)) :- closure(pose_joint(R), _).
variant(pose_joint(R), V, X) :- closure(pose_joint(R), _), seg_variant(R, V, X).
variant(pose_joint(R), offset, identity) :- closure(pose_joint(R), _), not joint_from_offset(R, _).
variant(pose_joint(R), coords, cos_sin) :- closure(pose_joint(R), _), seg_joint(R, J, _, _), continuous_joint(J).

% pose_compose of any other frame.
closure(pose_frame(F), pose_compose) :- seg(F, R), F != R, active(position).
arg(pose_frame(F), a, pose(R)) :- seg(F, R), F != R, active(position).
arg(pose_frame(F), b, const_pose(F)) :- seg(F, R), F != R, active(position).
arg(pose_frame(F), out, pose(F)) :- seg(F, R), F != R, active(position).

% site(C, R, Sweep, Rank): C runs for segment R in the given sweep; Rank orders steps within a segment.
site(joint_pose(R), R, outward, 1) :- closure(joint_pose(R), _).
site(pose_segment(R), R, outward, 2) :- closure(pose_segment(R), _).
site(pose_joint(R), R, outward, 2) :- closure(pose_joint(R), _).
% Other frames' poses come right after their segment's (the next segment's pose_joint may read them).
site(pose_frame(F), R, outward, 3) :- closure(pose_frame(F), _), seg(F, R).
