"""Operators that live outside the solver core (application extensions: controllers, loggers, robot
interfaces). Each maps to a macro in codegen/templates/extensions.c.j2; lowering sends the step there."""

# operator name -> macro name in extensions.c.j2
OPERATORS = {}
