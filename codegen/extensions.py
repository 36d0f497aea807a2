"""Operators that live outside the solver core (application extensions: controllers, loggers, robot
interfaces). Each is printed by the macro of its name in codegen/templates/extensions.c.j2 (its
template, rules/templates.lp); lowering sends the step there.

    twist_to_root_axes  (extensions/rules/ext_damping.lp) out = [R w; R v]: a frame's twist in the
                        root's axes, reference point still the frame's origin (pose: R row-major, p)
    damping_control     (extensions/rules/ext_damping.lp) f = f_max - (f_max / v_max) up . v;
                        wrench = [0; f up] (root axes); fext = -[R^T 0; 0 R^T] wrench (the frame's axes)
    log_record          (extensions/rules/ext_logger.lp) record[k] = argument x<k> (one double per slot)
"""

# the operators whose macros are extensions.c.j2's
OPERATORS = ("twist_to_root_axes", "damping_control", "log_record")
