"""Application extensions on top of kinlog's solvers: a damping controller (an RNEA external-wrench
driver's input), a logger spliced into the schedule (by Datalog rules or by a SPARQL UPDATE on the
algorithm's RDF model), and the robot interface of the seed paper's case study (case_study/)."""
