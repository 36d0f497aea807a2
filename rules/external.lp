% external.lp -- external wrenches: the query's wrench inputs (kl:ExternalWrench drivers), in the
% interface's convention, brought to the segments they act on (RNEA: force.lp; hybrid dynamics: drivers.lp).
%
%   fext(K)  the input: the wrench [force; torque] exerted on the robot at driver K's frame F, in F's
%            axes about F's origin (Pinocchio's order and its aba/rnea fext, placed at the frame)
%   fseg(K)  = X_{R<-F}^* swap(fext(K)): the same wrench in its segment R's axes about R's origin, in
%            dyn2b's order [torque; force]; F = R: the swap alone
%
%   ext_wrench(K, F, R): external-wrench driver K acts on frame F of moving segment R
%   wrench_solver(S): solver S takes external wrenches

wrench_solver(rnea).  wrench_solver(hd).

ext_wrench(K, F, R) :- driver(_, K, external_wrench, F), seg(F, R), seg_parent(R, _).
var(fext(K), external_wrench, 6) :- driver(_, K, external_wrench, _).
% every wrench is an input, also one on a frame no joint moves (it changes nothing)
needed(fext(K)) :- driver(Q, K, external_wrench, _), solver(Q, S), wrench_solver(S).
error(driver_unsupported, K, S) :- driver(Q, K, external_wrench, _), solver(Q, S), not wrench_solver(S).

var(fseg(K), wrench, 6) :- ext_wrench(K, _, _).
closure(wrench_in(K), wrench_from_interface) :- ext_wrench(K, _, _).
arg(wrench_in(K), in, fext(K)) :- closure(wrench_in(K), _).
arg(wrench_in(K), offset, const_pose(F)) :- closure(wrench_in(K), _), ext_wrench(K, F, R), F != R.
arg(wrench_in(K), out, fseg(K)) :- closure(wrench_in(K), _).
role(wrench_from_interface, in, in).  role(wrench_from_interface, offset, in).
role(wrench_from_interface, out, out).
% after an extension writes the input (a controller, ext_damping.lp: rank 5), before RNEA subtracts it
% from the body wrench (force.lp, rank 7) or eager drivers from the bias force (policy_drivers.lp, rank 8)
site(wrench_in(K), R, outward, 6) :- closure(wrench_in(K), _), ext_wrench(K, _, R).
