% solver_energy.lp -- kinetic, potential and mechanical energy (energy.lp); on request (kl:output) any of them.
active(position) :- solver(_, energy).
active(velocity) :- solver(_, energy).
active(energy) :- solver(_, energy).
output(kinetic_energy) :- solver(_, energy), not explicit_outputs.
output(potential_energy) :- solver(_, energy), not explicit_outputs.
output(mechanical_energy) :- solver(_, energy), not explicit_outputs.
named_output(energy, kinetic_energy).  named_output(energy, potential_energy).
named_output(energy, mechanical_energy).
output(V) :- solver(Q, energy), wants_output(Q, V), named_output(energy, V).
