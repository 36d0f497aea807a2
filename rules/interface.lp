% interface.lp -- what a solver's interface shows, in Pinocchio's conventions.
%
% 6-vectors at the interface are Pinocchio's: motions [linear; angular] (twists, accelerations),
% forces [force; torque]; dyn2b's screws are [angular; linear] (wrenches [torque; force]). So an output
% screw V is shown as iface(V), its halves swapped; an output the model fixes (a constant: the root
% frame's pose, twist or acceleration) is shown as a copy. Screw inputs are converted where they enter
% (external.lp); constraint directions when they are folded (codegen/ir.py).
%
%   screw_quantity(Q): a variable of quantity Q is a screw in dyn2b's order
%   shown(V): V is a member of the solver's output struct (an output, or the interface's copy of one)
%   takes(S, A): solver S's interface has the joint array A (q, qd, qdd, tau) whether or not its
%                outputs read it (a Jacobian of a frame no joint moves still takes q, and ignores it),
%                so that generic code passes the same arrays to every solver of a query

screw_quantity(twist).       screw_quantity(acceleration).       screw_quantity(wrench).
screw_quantity(twist_root).  screw_quantity(acceleration_root).  screw_quantity(wrench_root).

swapped(V) :- output(V), var(V, Q, _), screw_quantity(Q).
copied(V) :- output(V), constant(V, _), not swapped(V).
converted(V) :- swapped(V).
converted(V) :- copied(V).
shown(V) :- output(V), not converted(V).
shown(iface(V)) :- converted(V).
needed(iface(V)) :- converted(V).
var(iface(V), Q, N) :- converted(V), var(V, Q, N).

closure(to_interface(V), screw_swap) :- swapped(V).
closure(to_interface(V), copy_array) :- copied(V).
arg(to_interface(V), in, V) :- converted(V).
arg(to_interface(V), out, iface(V)) :- converted(V).
variant(to_interface(V), n, N) :- copied(V), var(V, _, N).
role(screw_swap, in, in).  role(screw_swap, out, out).  role(copy_array, in, in).  role(copy_array, out, out).

% After every sweep (the interface sweep, schedule.lp), at every call (also of a split solver).
site(to_interface(V), R, interface, 0) :- converted(V), root(R).
rate_dependent(C) :- needed_closure(C), site(C, _, interface, _).

% The joint arrays every solver takes (mimic followers have no coordinates of their own).
takes(fpk, q).  takes(jacobian, q).  takes(com, q).  takes(crba, q).  takes(gravity, q).  takes(minv, q).
takes(fvk, q).  takes(fvk, qd).  takes(nle, q).  takes(nle, qd).
takes(fak, q).  takes(fak, qd).  takes(fak, qdd).
takes(rnea, q).  takes(rnea, qd).  takes(rnea, qdd).
takes(regressor, q).  takes(regressor, qd).  takes(regressor, qdd).
takes(rnea_derivatives, q).  takes(rnea_derivatives, qd).  takes(rnea_derivatives, qdd).
takes(aba, q).  takes(aba, qd).  takes(aba, tau).
takes(hd, q).  takes(hd, qd).  takes(hd, tau).
takes(aba_derivatives, q).  takes(aba_derivatives, qd).  takes(aba_derivatives, tau).
needed(q(J)) :- solver(_, S), takes(S, q), tree_joint(J), not follower(J).
needed(qd(J)) :- solver(_, S), takes(S, qd), tree_joint(J), not follower(J).
needed(qdd(J)) :- solver(_, S), takes(S, qdd), tree_joint(J), not follower(J).
needed(tau(J)) :- solver(_, S), takes(S, tau), tree_joint(J), not follower(J).
