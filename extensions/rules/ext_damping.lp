% ext_damping.lp -- a damping controller composed on RNEA as an external wrench (application extension;
% loaded by extensions.pipeline on top of rules/*.lp, derives nothing without ext_controller facts).
%
%   vel(F)  = [R w; R v]                       F's twist in root-aligned axes (reference point F's origin)
%   v       = up . lin(vel(F))                  the measured upward velocity
%   f_cmd   = f_max - (f_max / v_max) v         the commanded force along up
%   cmd(C)  = [0; f_cmd up]                     the controller's wrench (root-aligned axes, at F's origin)
%   fext(K) = -swap([R^T 0; 0 R^T] cmd(C))      the RNEA external-wrench driver K's input (F's axes, the
%                                               interface's [force; torque], rules/external.lp): the
%                                               joints then exert J^T f_cmd up on top of RNEA's torques
%
% Input facts (extensions/model.py, from models/case-study/controller.jsonld):
%   ext_controller(C, damping, F, K)   controller C measures frame F and writes driver K
%   ext_param(C, P, Size)              its parameter P (f_max, v_max, up), numbers kept by the translator
% ctrl_param(C, P) variables are folded into generated constants (extensions.pipeline, ext_constant).

ctrl(C, F, K) :- ext_controller(C, damping, F, K), driver(_, K, external_wrench, F), segment_ref(F),
                 seg_parent(F, _), active(force).
has_ctrl(C) :- ctrl(C, _, _).
error(controller_driver, C, K) :- ext_controller(C, _, _, K), not has_ctrl(C).

var(ee_vel(F), twist, 6) :- ctrl(_, F, _).
var(ctrl_wrench(C), wrench, 6) :- ctrl(C, _, _).
var(ctrl_param(C, P), parameter, S) :- ctrl(C, _, _), ext_param(C, P, S).
ext_constant(ctrl_param(C, P), C, P) :- ctrl(C, _, _), ext_param(C, P, _).

role(twist_to_root_axes, pose, in).    role(twist_to_root_axes, twist, in).  role(twist_to_root_axes, out, out).
role(damping_control, pose, in).       role(damping_control, twist, in).     role(damping_control, f_max, in).
role(damping_control, v_max, in).      role(damping_control, up, in).        role(damping_control, wrench, out).
role(damping_control, fext, out).

closure(ee_velocity(F), twist_to_root_axes) :- ctrl(_, F, _).
arg(ee_velocity(F), pose, pose(F)) :- ctrl(_, F, _).
arg(ee_velocity(F), twist, twist(F)) :- ctrl(_, F, _).
arg(ee_velocity(F), out, ee_vel(F)) :- ctrl(_, F, _).

closure(damping(C), damping_control) :- ctrl(C, _, _).
arg(damping(C), pose, pose(F)) :- ctrl(C, F, _).
arg(damping(C), twist, ee_vel(F)) :- ctrl(C, F, _).
arg(damping(C), f_max, ctrl_param(C, f_max)) :- ctrl(C, _, _).
arg(damping(C), v_max, ctrl_param(C, v_max)) :- ctrl(C, _, _).
arg(damping(C), up, ctrl_param(C, up)) :- ctrl(C, _, _).
arg(damping(C), wrench, ctrl_wrench(C)) :- ctrl(C, _, _).
arg(damping(C), fext, fext(K)) :- ctrl(C, _, K).

% After F's pose (rank 2) and twist (rank 3), before the wrench input is converted (external.lp, rank 6)
% and subtracted (force.lp, rank 7).
site(ee_velocity(F), F, outward, 4) :- ctrl(_, F, _).
site(damping(C), F, outward, 5) :- ctrl(C, F, _).

% operation_of(E, X): closure X is the operation of model entity E (what a logger may run after).
operation_of(C, damping(C)) :- ctrl(C, _, _).
