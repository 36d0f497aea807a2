"""datalog: run the synthesis rules (clingo), explain derived facts, and check proofs independently."""
