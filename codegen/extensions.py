"""Operators that live outside the solver core (application extensions: controllers, loggers, robot
interfaces). Each maps to a macro in codegen/templates/extensions.c.j2; lowering sends the step there.

    twist_to_root_axes  (extensions/rules/ext_damping.lp) out = [R w; R v]: a frame's twist in the
                        root's axes, reference point still the frame's origin (pose: R row-major, p)
    damping_control     (extensions/rules/ext_damping.lp) f = f_max - (f_max / v_max) up . v;
                        wrench = [0; f up] (root axes); fext = -[R^T 0; 0 R^T] wrench (the frame's axes)
    log_record          (extensions/rules/ext_logger.lp) record[k] = argument x<k> (one double per slot)
"""

# operator name -> macro name in extensions.c.j2
OPERATORS = {
    "twist_to_root_axes": "twist_to_root_axes",
    "damping_control": "damping_control",
    "log_record": "log_record",
}
