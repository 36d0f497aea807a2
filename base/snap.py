"""The one tolerance kinlog applies to model constants: an entry within SNAP of 0, 1 or -1 is that number.

rpy multiples of pi/2 leave cos(pi/2) = 6.1e-17 in a rotation; SNAP is 4 ulp of 1 (8.9e-16), far below any
physical constant of a robot model in SI units. The scalar form snaps the dense solver's constants with it
(codegen/scalar.py), and the translator classifies rotations with it (translator/facts.py: signed
permutations, whose products the scalar form then drops), so that the two agree. Never applied to a value
computed from a solver's inputs.
"""
SNAP = 4.0 * 2.0 ** -52


def snap(x):
    for target in (0.0, 1.0, -1.0):
        if abs(x - target) < SNAP:
            return target
    return x
