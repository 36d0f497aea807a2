"""The logger splice as a semantic manipulation of the algorithm's RDF model (SPARQL 1.1 UPDATE, rdflib).

    g = algorithm_rdf.jsonld_to_graph(algorithm_rdf.ir_to_jsonld(ir))   # ir: controller, no logger
    insert_logger(g, logger_iri, after_iri, entries)                   # entries: [(kind, IRI)]
    ir_logged = algorithm_rdf.graph_to_ir(g)

The update finds the damping controller's operation in the schedule (the scheduled kl:Closure with
operator op:damping_control about the controller entity), the data to log (the velocity twist the
controller reads, the wrench it writes, the joint-position data of the named joint), and
  - adds the record (kl:Data, role output, size = the sum of the entries' sizes),
  - adds the logger closure (operator op:log_record; one argument per record slot, x00, x01, ...,
    an element of a wider datum, a 6-vector in the interface's order [linear; angular], or a scalar
    datum; its order key is the controller's; printed by its operator's macro, the template
    rules/templates.lp derives for it),
  - splices it into the algo:trigger-chain right after the controller's cell.
The result is the IR the Datalog rule file extensions/rules/ext_logger.lp derives (tests/test_case_study.py).
"""
from rdflib import Literal

from kinlog.codegen.algorithm_rdf import ALGO, KL, OP
from kinlog.codegen.names import term_name
from kinlog.datalog.engine import Fn, term_text

PREFIXES = f"""PREFIX algo: <{ALGO}>
PREFIX kl: <{KL}>
PREFIX op: <{OP}>
PREFIX rdf: <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
"""

# How each kind of log entry finds its datum: a graph pattern binding ?v{k} (ctrl: the controller closure).
ENTRY_PATTERNS = {
    "twist": """?ctrl kl:argument ?a{k} . ?a{k} kl:role "twist" ; kl:data ?v{k} .""",
    "wrench": """?ctrl kl:argument ?a{k} . ?a{k} kl:role "wrench" ; kl:data ?v{k} . ?ctrl kl:about <{iri}> .""",
    "position": """?alg kl:joint/rdf:rest*/rdf:first ?j{k} . ?j{k} kl:iri <{iri}> ; kl:name ?jn{k} .
    ?alg kl:data ?v{k} . ?v{k} kl:quantity "joint_position" ; kl:joint ?jn{k} .""",
}


def _where(after, entries):
    """The pattern shared by every operation: the controller's scheduled closure, the entries' data,
    their sizes ?s{k}, terms ?t{k}, offsets ?o{k} and the record width ?width."""
    lines = [f"""?alg a kl:Algorithm ; kl:schedule ?sched ; kl:closure ?ctrl .
    ?sched a algo:Schedule ; algo:trigger-chain/rdf:rest*/rdf:first ?ctrl .
    ?ctrl kl:operator op:damping_control ; kl:about <{after}> ;
          kl:order-sweep ?sweep ; kl:order-level ?level ; kl:order-rank ?rank ."""]
    offset = "0"
    for k, (kind, iri) in enumerate(entries):
        lines.append(ENTRY_PATTERNS[kind].format(k=k, iri=iri))
        lines.append(f"?v{k} kl:size ?s{k} ; kl:term ?t{k} . BIND({offset} AS ?o{k})")
        offset = f"({offset} + ?s{k})"
    lines.append(f"BIND({offset} AS ?width)")
    return "\n    ".join(lines)


def update_text(logger, after, entries):
    """The SPARQL UPDATE request (several operations) that splices logger `logger` after `after`."""
    log_term = term_text(Fn("log", (logger,)))
    rec_term = term_text(Fn("log_record", (logger,)))
    log_name = term_name(Fn("log", (logger,)))
    rec_name = term_name(Fn("log_record", (logger,)))
    lit = lambda s: Literal(s).n3()          # noqa: E731 -- a SPARQL string literal
    where = _where(after, entries)
    iris = f"""BIND(IRI(CONCAT(STR(?alg), "/closure/", {lit(log_name)})) AS ?log)
    BIND(IRI(CONCAT(STR(?alg), "/data/", {lit(rec_name)})) AS ?rec)"""
    ops = []
    # 1. the record and the logger closure (without its slot arguments)
    ops.append(f"""INSERT {{
    ?alg kl:data ?rec ; kl:closure ?log .
    ?rec a kl:Data ; kl:name {lit(rec_name)} ; kl:quantity "log_record" ; kl:size ?width ; kl:role "output" ;
         kl:term {lit(rec_term)} ; kl:derived-from ?recfrom ; kl:about <{logger}> .
    ?log a kl:Closure ; kl:name {lit(log_name)} ; kl:operator op:log_record ; kl:term {lit(log_term)} ;
         kl:about <{logger}> ; kl:writes ?rec ;
         kl:order-sweep ?sweep ; kl:order-level ?level ; kl:order-rank ?rank ;
         kl:argument ?recarg ; kl:template "log_record" ; kl:derivation ?d0 , ?d1 , ?dn , ?dt .
    ?recarg a kl:Argument ; kl:role "record" ; kl:data ?rec .
    ?d0 kl:position 0 ; kl:text ?closurefrom .
    ?d1 kl:position 1 ; kl:text ?recargfrom .
    ?dn kl:position ?last ; kl:text ?orderfrom .
    ?dt kl:position ?tpos ; kl:text ?templatefrom .
}} WHERE {{
    {where}
    {iris}
    BIND(IRI(CONCAT(STR(?log), "/arg/record")) AS ?recarg)
    BIND(IRI(CONCAT(STR(?log), "/derivation/0")) AS ?d0)
    BIND(IRI(CONCAT(STR(?log), "/derivation/1")) AS ?d1)
    BIND(IRI(CONCAT(STR(?log), "/derivation/last")) AS ?dn)
    BIND(IRI(CONCAT(STR(?log), "/derivation/template")) AS ?dt)
    BIND(?width + 2 AS ?last)
    BIND(?width + 3 AS ?tpos)
    BIND(CONCAT("var(", {lit(rec_term)}, ",log_record,", STR(?width), ")") AS ?recfrom)
    BIND(CONCAT("closure(", {lit(log_term)}, ",log_record)") AS ?closurefrom)
    BIND(CONCAT("arg(", {lit(log_term)}, ",record,", {lit(rec_term)}, ")") AS ?recargfrom)
    BIND(CONCAT("order(", {lit(log_term)}, ",", STR(?sweep), ",", STR(?level), ",", STR(?rank), ")") AS ?orderfrom)
    BIND(CONCAT("template(", {lit(log_term)}, ",log_record)") AS ?templatefrom)
}}""")
    # 2. one argument per record slot, entry by entry
    for k in range(len(entries)):
        ops.append(f"""INSERT {{
    ?log kl:argument ?arg ; kl:reads ?v{k} ; kl:derivation ?der .
    ?arg a kl:Argument ; kl:role ?role ; kl:data ?v{k} ; kl:element ?element .
    ?der kl:position ?pos ; kl:text ?argfrom .
}} WHERE {{
    {where}
    {iris}
    VALUES ?e {{ 0 1 2 3 4 5 6 7 8 9 10 11 }}
    FILTER(?e < ?s{k})
    BIND(?o{k} + ?e AS ?slot)
    BIND(CONCAT("x", IF(?slot < 10, "0", ""), STR(?slot)) AS ?role)
    BIND(IF(?e < 3, ?e + 3, ?e - 3) AS ?swapped)
    BIND(IF(?s{k} > 1, ?swapped, ?unbound) AS ?element)
    BIND(IF(?s{k} > 1, CONCAT("elem(", ?t{k}, ",", STR(?swapped), ")"), ?t{k}) AS ?value)
    BIND(IRI(CONCAT(STR(?log), "/arg/", ?role)) AS ?arg)
    BIND(IRI(CONCAT(STR(?log), "/derivation/", ?role)) AS ?der)
    BIND(?slot + 2 AS ?pos)
    BIND(CONCAT("arg(", {lit(log_term)}, ",", ?role, ",", ?value, ")") AS ?argfrom)
}}""")
    # 3. the splice: the controller's cell of the trigger chain now continues with the logger
    ops.append(f"""DELETE {{ ?cell rdf:rest ?rest }}
INSERT {{ ?cell rdf:rest _:logcell . _:logcell rdf:first ?log ; rdf:rest ?rest }}
WHERE {{
    {where}
    {iris}
    ?sched algo:trigger-chain ?head . ?head rdf:rest* ?cell . ?cell rdf:first ?ctrl ; rdf:rest ?rest .
}}""")
    return PREFIXES + " ;\n".join(ops)


def insert_logger(g, logger, after, entries):
    """Apply the splice to graph g in place; returns g. Raises if the controller's operation or an
    entry's datum is not found (nothing is changed then)."""
    probe = PREFIXES + f"SELECT (COUNT(*) AS ?n) WHERE {{\n    {_where(after, entries)}\n}}"
    n = int(next(iter(g.query(probe)))[0])
    if n != 1:
        raise ValueError(f"logger {logger}: expected exactly one match for the controller's operation and "
                         f"the logged data, found {n}")
    g.update(update_text(logger, after, entries))
    return g
