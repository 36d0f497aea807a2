% ext_logger.lp -- a logger operation spliced right after another operation (application extension).
% Derives nothing unless an extension model states log_after facts (extensions/pipeline.py loads it with the
% other extension rules).
%
% Input facts (extensions/model.py, from a kl:Logger model such as models/case-study/logger.jsonld):
%   log_after(L, E)          logger L runs right after the operation of model entity E
%   log_entry(L, I, Kind, X) entry I of L's record: Kind twist (of frame X: its root-aligned velocity
%                            twist ee_vel(X)), wrench (of controller X: ctrl_wrench(X)), position (of joint X)
%   operation_of(E, C)       from the extension rules that make E's operation, closure C
%
%   log(L): operator log_record; record[slot] = value, one double per slot, entries in order (twists
%           [linear; angular], wrenches [force; torque], as the interface's)
%   log_record(L): the record (an output of the solver; the robot interface pushes it into its ring buffer)

log_closure(L, C) :- log_after(L, E), operation_of(E, C).
has_log_closure(L) :- log_closure(L, _).
error(log_after_unknown, L, E) :- log_after(L, E), not has_log_closure(L).

log_var(L, I, ee_vel(X)) :- log_entry(L, I, twist, X), has_log_closure(L).
log_var(L, I, ctrl_wrench(X)) :- log_entry(L, I, wrench, X), has_log_closure(L).
log_var(L, I, q(X)) :- log_entry(L, I, position, X), has_log_closure(L).
log_size(L, I, 6) :- log_entry(L, I, twist, _), has_log_closure(L).
log_size(L, I, 6) :- log_entry(L, I, wrench, _), has_log_closure(L).
log_size(L, I, N) :- log_entry(L, I, position, X), has_log_closure(L), joint_dof(X, N, _).   % q(X)'s size
log_offset(L, I, O) :- log_size(L, I, _), O = #sum{ S, I2 : log_size(L, I2, S), I2 < I }.
log_width(L, N) :- has_log_closure(L), N = #sum{ S, I : log_size(L, I, S) }.

declared(V) :- var(V, _, _).
error(log_unknown_entry, L, V) :- log_var(L, _, V), not declared(V).
error(log_too_wide, L, N) :- log_width(L, N), N > 32.

var(log_record(L), log_record, N) :- log_width(L, N).
output(log_record(L)) :- log_width(L, _).

closure(log(L), log_record) :- has_log_closure(L).
arg(log(L), record, log_record(L)) :- has_log_closure(L).
arg(log(L), R, V) :- log_var(L, I, V), log_size(L, I, 1), log_offset(L, I, O), log_slot(O, R).
% a 6-vector entry in the interface's order (rules/interface.lp): slot O + E holds element (E + 3) mod 6
% of the internal [angular; linear] screw, so the record is [linear; angular] ([force; torque])
arg(log(L), R, elem(V, (E + 3) \ 6)) :- log_var(L, I, V), log_size(L, I, 6), log_offset(L, I, O),
                                      log_component(E), log_slot(O + E, R).
site(log(L), R, S, K) :- log_closure(L, C), site(C, R, S, K).

role(log_record, record, out) :- logging.
role(log_record, R, in) :- log_slot(_, R).

% logging: some logger is asked for; the tables below exist only then.
logging :- log_after(_, _).
% log_slot(Slot, Role): the argument role of record slot Slot; log_component(E): an entry's element E.
log_slot(0, x00) :- logging.
log_slot(1, x01) :- logging.
log_slot(2, x02) :- logging.
log_slot(3, x03) :- logging.
log_slot(4, x04) :- logging.
log_slot(5, x05) :- logging.
log_slot(6, x06) :- logging.
log_slot(7, x07) :- logging.
log_slot(8, x08) :- logging.
log_slot(9, x09) :- logging.
log_slot(10, x10) :- logging.
log_slot(11, x11) :- logging.
log_slot(12, x12) :- logging.
log_slot(13, x13) :- logging.
log_slot(14, x14) :- logging.
log_slot(15, x15) :- logging.
log_slot(16, x16) :- logging.
log_slot(17, x17) :- logging.
log_slot(18, x18) :- logging.
log_slot(19, x19) :- logging.
log_slot(20, x20) :- logging.
log_slot(21, x21) :- logging.
log_slot(22, x22) :- logging.
log_slot(23, x23) :- logging.
log_slot(24, x24) :- logging.
log_slot(25, x25) :- logging.
log_slot(26, x26) :- logging.
log_slot(27, x27) :- logging.
log_slot(28, x28) :- logging.
log_slot(29, x29) :- logging.
log_slot(30, x30) :- logging.
log_slot(31, x31) :- logging.
log_component(0) :- logging.
log_component(1) :- logging.
log_component(2) :- logging.
log_component(3) :- logging.
log_component(4) :- logging.
log_component(5) :- logging.
