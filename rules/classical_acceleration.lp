% classical_acceleration.lp -- the classical acceleration of a frame F (Pinocchio's
% getFrameClassicalAcceleration), an output of fak (kl:classical-acceleration-of): the acceleration of
% F's origin and F's angular acceleration, [linear (3); angular (3)], in F's axes (reference local, the
% default) or in root axes (local_world_aligned):
%
%   classical_acc(F) = [dv + w x v; dw]          [w; v] = F's twist, [dw; dv] = its spatial
%                                                 acceleration, F's axes and origin (FAK's)
%   local_world_aligned: both halves rotated by pose(F)
% F's twist and acceleration are its segment's moved by F's constant pose in it (as twist_frame,
% velocity.lp). With qdd = 0 it is dJ qd, the drift of an operational-space task (jacobian_dot.lp).

classical_frame(F) :- wants(Q, classical_acceleration, F), solver(Q, fak), seg(F, _).
output(classical_acc(F)) :- classical_frame(F).
var(classical_acc(F), classical_acceleration, 6) :- classical_frame(F).

% classical_reference(K): local unless the query names one (kl:reference).
classical_reference(K) :- jacobian_reference(Q, K), wants(Q, classical_acceleration, _).
has_classical_reference :- jacobian_reference(Q, _), wants(Q, classical_acceleration, _).
classical_reference(local) :- classical_frame(_), not has_classical_reference.

closure(classical_acc(F), classical_acceleration) :- classical_frame(F), active(acceleration).
arg(classical_acc(F), twist, twist(R)) :- closure(classical_acc(F), _), seg(F, R).
arg(classical_acc(F), acc, acc(R)) :- closure(classical_acc(F), _), seg(F, R).
arg(classical_acc(F), offset, const_pose(F)) :- closure(classical_acc(F), _), seg(F, R), F != R.
arg(classical_acc(F), pose, pose(F)) :- closure(classical_acc(F), _), classical_reference(local_world_aligned).
arg(classical_acc(F), out, classical_acc(F)) :- closure(classical_acc(F), _).
variant(classical_acc(F), reference, K) :- closure(classical_acc(F), _), classical_reference(K).

site(classical_acc(F), R, outward, 10) :- closure(classical_acc(F), _), seg(F, R).

role(classical_acceleration, twist, in).  role(classical_acceleration, acc, in).
role(classical_acceleration, offset, in). role(classical_acceleration, pose, in).
role(classical_acceleration, out, out).

% Only fak computes accelerations of frames; world axes about the root's origin are no frame's.
error(classical_solver, F, S) :- wants(Q, classical_acceleration, F), solver(Q, S), S != fak.
error(classical_reference, Q, world) :- jacobian_reference(Q, world), wants(Q, classical_acceleration, _).
