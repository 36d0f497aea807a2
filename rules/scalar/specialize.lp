% scalar/specialize.lp -- what synthesis knows of each scalar a solver computes (policy specialize=scalar).
%
% The solver's dense C, run once on symbolic doubles (dyn2b/tools/trace.hpp), is the program its dyn2b
% kernels compute, one node per operation in the kernels' order (codegen/scalar.py prints it as the
% t_* facts below). This is an abstract interpretation of that program: every node gets one class,
%   zero           0 for every input (x 0 = 0, 0 + 0 = 0, x - x = 0, 0 / x = 0: finite inputs assumed);
%   unit(S)        the constant S = 1 or -1;
%   other          a constant of another value (computed at synthesis, codegen/scalar.py);
%   rep(R, S)      S times node R's value, S = 1 or -1: x 1 = x, x + 0 = x, -(S x) = (-S) x, ...;
%                  R is an input entry or a node that is computed (core, its own rep);
% and a computed node's core is the operation printed for it, on its operands' reps (signs pulled out
% of products and quotients, folded into sums and differences). Only the cores an output needs are live.
% No negation: each class follows from the operands' classes by exactly one rule below.
%
% Input facts (one trace):
%   t_in(N): node N is an entry of an input array.
%   t_lit(N): node N is a literal of the code or a model constant.
%   t_op(N, Op, A, B): N = A Op B, Op one of add, sub, mul, div.
%   t_un(N, Op, A): N = Op(A), Op one of neg, sqrt, sin, cos, pivot (A when A > 0, else NaN: the pivot
%                   test of a Cholesky factorisation, dyn2b_pivot).
%   t_same(N, M): N is the same operation on the same operands as the earlier node M (+ and * commuted).
%   t_kv(N, Class): node N, a constant (s_const), has the value class zero, one, minus_one or other
%                   (its value computed in IEEE doubles as the kernels compute it; a model constant
%                   within the stated tolerance of 0 or +-1 is that number: base/snap.py).
%   t_out(K, N): output entry K (in the order of the output struct) is node N.

% s_const(N): N's operands are all constants, so it is one (evaluated at synthesis).
s_const(N) :- t_lit(N).
s_const(N) :- t_op(N, _, A, B), s_const(A), s_const(B).
s_const(N) :- t_un(N, _, A), s_const(A).
s_const(N) :- t_same(N, M), s_const(M).

% s_dyn(N): N depends on an input (is not a constant).
s_dyn(N) :- t_in(N).
s_dyn(N) :- t_op(N, _, A, _), s_dyn(A).
s_dyn(N) :- t_op(N, _, _, B), s_dyn(B).
s_dyn(N) :- t_un(N, _, A), s_dyn(A).
s_dyn(N) :- t_same(N, M), s_dyn(M).

% an operation on the same operands as an earlier one is in that one's class
s_zero(N) :- t_same(N, M), s_zero(M), s_dyn(N).
s_val(N, C, S) :- t_same(N, M), s_val(M, C, S), s_dyn(N).
s_rep(N, R, S) :- t_same(N, M), s_rep(M, R, S).

% s_zero(N), s_unit(N, S), s_other(N): the constant classes (s_zero also of a node that depends on an
% input but is 0 whatever it is).
% s_val(N, C, S): N is S times the constant C (C not 0): C itself, or a structural zero plus C (an
% input's entry times 0, plus a constant), whose value is known although N depends on an input.
s_zero(N) :- s_const(N), t_kv(N, zero).
s_val(N, N, 1) :- s_const(N), t_kv(N, K), K != zero.
s_unit(N, S) :- s_val(N, C, S), t_kv(C, one).
s_unit(N, -S) :- s_val(N, C, S), t_kv(C, minus_one).
s_other(N) :- s_val(N, C, _), t_kv(C, other).
% s_nonzero(N): a constant that is not 0 (a unit or another value).
s_nonzero(N) :- s_val(N, _, _).
% s_var(N): N is not a constant: its value is a sign times a core's or an input's (s_rep).
s_var(N) :- s_rep(N, _, _).

% s_rep(N, R, S): N = S R.  s_core(N, Op, X, Y): N is computed as X Op Y, operands v(R, S) (S R) or
% k(C, S) (S times the constant node C, a literal).
s_rep(N, N, 1) :- t_in(N).

% -- products: N = A B -------------------------------------------------------------------------------
s_zero(N) :- t_op(N, mul, A, _), s_zero(A), s_dyn(N).
s_zero(N) :- t_op(N, mul, _, B), s_zero(B), s_dyn(N).
s_rep(N, R, S * T) :- t_op(N, mul, A, B), s_unit(A, S), s_rep(B, R, T).
s_rep(N, R, S * T) :- t_op(N, mul, A, B), s_rep(A, R, T), s_unit(B, S).
s_core(N, mul, v(RA, 1), v(RB, 1)) :- t_op(N, mul, A, B), s_rep(A, RA, _), s_rep(B, RB, _).
s_rep(N, N, SA * SB) :- t_op(N, mul, A, B), s_rep(A, _, SA), s_rep(B, _, SB).
s_core(N, mul, k(C, S), v(RB, 1)) :- t_op(N, mul, A, B), s_other(A), s_val(A, C, S), s_rep(B, RB, _).
s_rep(N, N, SB) :- t_op(N, mul, A, B), s_other(A), s_rep(B, _, SB).
s_core(N, mul, k(C, S), v(RA, 1)) :- t_op(N, mul, A, B), s_rep(A, RA, _), s_other(B), s_val(B, C, S).
s_rep(N, N, SA) :- t_op(N, mul, A, B), s_rep(A, _, SA), s_other(B).

s_core(N, mul, k(C1, S1), k(C2, S2)) :- t_op(N, mul, A, B), s_dyn(N), s_val(A, C1, S1), s_val(B, C2, S2).
s_rep(N, N, 1) :- t_op(N, mul, A, B), s_dyn(N), s_val(A, _, _), s_val(B, _, _).

% -- quotients: N = A / B ------------------------------------------------------------------------------
s_zero(N) :- t_op(N, div, A, B), s_zero(A), s_var(B).
s_zero(N) :- t_op(N, div, A, B), s_zero(A), s_dyn(A), s_nonzero(B).
s_rep(N, R, S * T) :- t_op(N, div, A, B), s_rep(A, R, T), s_unit(B, S).
s_core(N, div, v(RA, 1), v(RB, 1)) :- t_op(N, div, A, B), s_rep(A, RA, _), s_rep(B, RB, _).
s_rep(N, N, SA * SB) :- t_op(N, div, A, B), s_rep(A, _, SA), s_rep(B, _, SB).
s_core(N, div, v(RA, 1), k(C, S)) :- t_op(N, div, A, B), s_rep(A, RA, _), s_other(B), s_val(B, C, S).
s_rep(N, N, SA) :- t_op(N, div, A, B), s_rep(A, _, SA), s_other(B).
s_core(N, div, k(C, S), v(RB, 1)) :- t_op(N, div, A, B), s_val(A, C, S), s_rep(B, RB, _).
s_rep(N, N, SB) :- t_op(N, div, A, B), s_nonzero(A), s_rep(B, _, SB).
s_core(N, div, k(C1, S1), k(C2, S2)) :- t_op(N, div, A, B), s_dyn(N), s_val(A, C1, S1), s_val(B, C2, S2).
s_rep(N, N, 1) :- t_op(N, div, A, B), s_dyn(N), s_val(A, _, _), s_val(B, _, _).

% -- sums and differences: N = A + B, N = A - B (that is A + (-B)) -------------------------------------
% s_term(N, P, R, S): operand P (1 = A, 2 = B) of the sum N is S R, the sign of a difference's B flipped.
s_term(N, 1, R, S) :- t_op(N, add, A, _), s_rep(A, R, S).
s_term(N, 2, R, S) :- t_op(N, add, _, B), s_rep(B, R, S).
s_term(N, 1, R, S) :- t_op(N, sub, A, _), s_rep(A, R, S).
s_term(N, 2, R, -S) :- t_op(N, sub, _, B), s_rep(B, R, S).
% s_sum(N): N is a sum or a difference.
s_sum(N) :- t_op(N, add, _, _).
s_sum(N) :- t_op(N, sub, _, _).
% s_zero_term(N, P): operand P of the sum N is 0.
s_zero_term(N, 1) :- s_sum(N), t_op(N, _, A, _), s_zero(A).
s_zero_term(N, 2) :- s_sum(N), t_op(N, _, _, B), s_zero(B).
% s_const_term(N, P, C, S): operand P of the sum N is S times the constant C, not 0 (the sign of a
% difference's B not flipped: it is printed with the operation).
s_const_term(N, 1, C, S) :- t_op(N, _, A, _), s_sum(N), s_val(A, C, S).
s_const_term(N, 2, C, S) :- t_op(N, _, _, B), s_sum(N), s_val(B, C, S).
% x + 0, 0 + x, 0 + 0; 0 + C (a structural zero plus a constant) is that constant
s_zero(N) :- s_zero_term(N, 1), s_zero_term(N, 2), s_dyn(N).
s_val(N, C, S) :- s_const_term(N, 1, C, S), s_zero_term(N, 2), s_dyn(N).
s_val(N, C, S) :- s_zero_term(N, 1), s_const_term(N, 2, C, S), s_dyn(N), t_op(N, add, _, _).
s_val(N, C, -S) :- s_zero_term(N, 1), s_const_term(N, 2, C, S), s_dyn(N), t_op(N, sub, _, _).
% C1 + C2 with one of them known only as a structural zero plus a constant: computed from the literals
s_core(N, Op, k(C1, S1), k(C2, S2)) :- t_op(N, Op, _, _), s_sum(N), s_dyn(N),
    s_const_term(N, 1, C1, S1), s_const_term(N, 2, C2, S2).
s_rep(N, N, 1) :- s_sum(N), s_dyn(N), s_const_term(N, 1, _, _), s_const_term(N, 2, _, _).
s_rep(N, R, S) :- s_term(N, 1, R, S), s_zero_term(N, 2).
s_rep(N, R, S) :- s_term(N, 2, R, S), s_zero_term(N, 1).
% S R - S R = 0; otherwise computed, the common sign outside
s_zero(N) :- s_term(N, 1, R, S), s_term(N, 2, R, -S).
s_core(N, add, v(R1, 1), v(R2, 1)) :- s_term(N, 1, R1, S), s_term(N, 2, R2, S).
s_rep(N, N, S) :- s_term(N, 1, _, S), s_term(N, 2, _, S).
s_core(N, sub, v(R1, 1), v(R2, 1)) :- s_term(N, 1, R1, 1), s_term(N, 2, R2, -1), R1 != R2.
s_core(N, sub, v(R2, 1), v(R1, 1)) :- s_term(N, 1, R1, -1), s_term(N, 2, R2, 1), R1 != R2.
s_rep(N, N, 1) :- s_term(N, 1, R1, S), s_term(N, 2, R2, -S), R1 != R2.
% S R + C: computed with the constant as a literal
s_core(N, add, v(R, 1), k(C, S)) :- s_term(N, 1, R, 1), s_const_term(N, 2, C, S), t_op(N, add, _, _).
s_core(N, sub, v(R, 1), k(C, S)) :- s_term(N, 1, R, 1), s_const_term(N, 2, C, S), t_op(N, sub, _, _).
s_core(N, sub, k(C, S), v(R, 1)) :- s_term(N, 1, R, -1), s_const_term(N, 2, C, S), t_op(N, add, _, _).
s_core(N, add, k(C, S), v(R, 1)) :- s_term(N, 1, R, -1), s_const_term(N, 2, C, S), t_op(N, sub, _, _).
s_rep(N, N, 1) :- s_term(N, 1, _, 1), s_const_term(N, 2, _, _).
s_rep(N, N, 1) :- s_term(N, 1, _, -1), s_const_term(N, 2, _, _), t_op(N, add, _, _).
s_rep(N, N, -1) :- s_term(N, 1, _, -1), s_const_term(N, 2, _, _), t_op(N, sub, _, _).
s_core(N, add, k(C, S), v(R, 1)) :- s_const_term(N, 1, C, S), s_term(N, 2, R, 1).
s_core(N, sub, k(C, S), v(R, 1)) :- s_const_term(N, 1, C, S), s_term(N, 2, R, -1).
s_rep(N, N, 1) :- s_const_term(N, 1, _, _), s_term(N, 2, _, _).

% -- functions of one operand -------------------------------------------------------------------------
s_zero(N) :- t_un(N, Op, A), s_zero(A), s_dyn(A), Op != cos, Op != pivot.
s_rep(N, R, -S) :- t_un(N, neg, A), s_rep(A, R, S).
s_val(N, C, -S) :- t_un(N, neg, A), s_dyn(N), s_val(A, C, S).
s_core(N, Op, v(R, S), none) :- t_un(N, Op, A), Op != neg, s_rep(A, R, S).
s_rep(N, N, 1) :- t_un(N, Op, A), Op != neg, s_var(A).

% -- what is printed ----------------------------------------------------------------------------------
% s_live(R): the core or input R is needed by an output.
s_live(R) :- t_out(_, N), s_rep(N, R, _).
s_live(R) :- s_live(N), s_core(N, _, v(R, _), _).
s_live(R) :- s_live(N), s_core(N, _, _, v(R, _)).
