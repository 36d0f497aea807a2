% policy_specialize.lp -- specialize: scalar | kernels (how the solver's C computes its closures).
%
%   scalar (default): every closure's entries as straight-line scalar C, with what synthesis knows of
%           each entry folded: structural zeros and ones, signs, model constants, entries equal to
%           another, and only the entries an output needs (codegen/scalar.py). A schedule longer than
%           the scalar form's bound (codegen/scalar.py SCALAR_UPTO) is emitted as kernels.
%   kernels: each closure as calls of dyn2b's dense kernels (a long schedule as a table).

policy_default(specialize, scalar).
policy_value(specialize, scalar).
policy_value(specialize, kernels).
