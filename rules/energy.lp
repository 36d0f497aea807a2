% energy.lp -- the kinetic, potential and mechanical energy of the moving bodies (Pinocchio's
% computeKineticEnergy, computePotentialEnergy, computeMechanicalEnergy):
%
%   outward, per moving segment R:  T += 1/2 twist(R) . I(R) twist(R)          (velocity.lp's twists)
%                                   V += a0 . (R_R h_R + m_R p_R)               = -m_R g . c_R
%   at the root:                    E = T + V
% a0 the base acceleration's linear part (-gravity), c_R the segment's centre of mass in the root frame,
% pose(R) = (R_R, p_R), I(R) = (., h_R = m_R c, m_R): the potential is zero at the root's origin, as
% Pinocchio's. Bodies fixed to the root count in neither (Pinocchio's universe does not either).

var(kinetic_energy, energy, 1) :- active(energy).
var(potential_energy, energy, 1) :- active(energy).
var(mechanical_energy, energy, 1) :- active(energy).
shape(V, scalar) :- output(V), var(V, energy, 1).

closure(kinetic_zero, zero_array) :- active(energy).
arg(kinetic_zero, out, kinetic_energy) :- closure(kinetic_zero, _).
variant(kinetic_zero, n, 1) :- closure(kinetic_zero, _).
closure(potential_zero, zero_array) :- active(energy).
arg(potential_zero, out, potential_energy) :- closure(potential_zero, _).
variant(potential_zero, n, 1) :- closure(potential_zero, _).

closure(kinetic(R), kinetic_energy) :- seg_parent(R, _), active(energy).
arg(kinetic(R), inertia, inertia(R)) :- closure(kinetic(R), _).
arg(kinetic(R), twist, twist(R)) :- closure(kinetic(R), _).
arg(kinetic(R), out, kinetic_energy) :- closure(kinetic(R), _).

closure(potential(R), potential_energy) :- seg_parent(R, _), active(energy).
arg(potential(R), pose, pose(R)) :- closure(potential(R), _).
arg(potential(R), inertia, inertia(R)) :- closure(potential(R), _).
arg(potential(R), gravity, acc(Rr)) :- closure(potential(R), _), root(Rr), segment_ref(Rr).
arg(potential(R), out, potential_energy) :- closure(potential(R), _).

closure(mechanical, energy_sum) :- active(energy).
arg(mechanical, kinetic, kinetic_energy) :- closure(mechanical, _).
arg(mechanical, potential, potential_energy) :- closure(mechanical, _).
arg(mechanical, out, mechanical_energy) :- closure(mechanical, _).

site(kinetic_zero, R, outward, 0) :- closure(kinetic_zero, _), root(R), segment_ref(R).
site(potential_zero, R, outward, 0) :- closure(potential_zero, _), root(R), segment_ref(R).
site(kinetic(R), R, outward, 10) :- closure(kinetic(R), _).
site(potential(R), R, outward, 10) :- closure(potential(R), _).
site(mechanical, R, inward, 9) :- closure(mechanical, _), root(R), segment_ref(R).

role(kinetic_energy, inertia, in).   role(kinetic_energy, twist, in).  role(kinetic_energy, out, acc).
role(potential_energy, pose, in).    role(potential_energy, inertia, in). role(potential_energy, gravity, in).
role(potential_energy, out, acc).
role(energy_sum, kinetic, in).       role(energy_sum, potential, in). role(energy_sum, out, out).
