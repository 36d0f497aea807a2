% solver_centroidal.lp -- centroidal dynamics (centroidal.lp): Ag and hg, on request (kl:output) any of Ag,
% hg, dAg and dhg.
active(world) :- solver(_, centroidal).
active(centroidal) :- solver(_, centroidal).
output("Ag") :- solver(_, centroidal), not explicit_outputs.
output("hg") :- solver(_, centroidal), not explicit_outputs.
named_output(centroidal, ag).  named_output(centroidal, hg).
named_output(centroidal, dag).  named_output(centroidal, dhg).
output("Ag") :- solver(Q, centroidal), wants_output(Q, ag).
output("hg") :- solver(Q, centroidal), wants_output(Q, hg).
output("dAg") :- solver(Q, centroidal), wants_output(Q, dag).
output("dhg") :- solver(Q, centroidal), wants_output(Q, dhg).
