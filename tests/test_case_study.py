"""The seed paper's case study end to end: a damping controller composed on RNEA as an external
wrench, a logger spliced after it (by SPARQL on the algorithm's RDF model and by extensions/rules/ext_logger.lp:
the same IR), and the robot interface on a simulated Gen3 (ABA plant, 1 kHz, semi-implicit Euler)."""
import json
import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from kinlog.codegen import algorithm_rdf, emit
from conftest import DATA, QUERIES, ROOT, assert_close, gen3_files
from kinlog.datalog import checker, engine
from kinlog.extensions import pipeline as ext
from kinlog.extensions.model import logger_spec, scenario
from kinlog.extensions.sparql_logger import insert_logger
from kinlog import pipeline
from kinlog.api import Solver
from kinlog.translator.facts import flatten
from kinlog.translator.load import load_models

CS = ROOT / "models" / "case-study"
SECONDS = 2.0            # simulated in the tests (the scenario's push starts later; see test_push)


@pytest.fixture(scope="module")
def ruled():
    return ext.case_study(logger=True)


@pytest.fixture(scope="module")
def unlogged():
    return ext.case_study(logger=False)


@pytest.fixture(scope="module")
def spliced(unlogged):
    (lg, after, entries), = logger_spec(load_models([CS / "logger.jsonld"]))
    g = algorithm_rdf.jsonld_to_graph(json.loads(json.dumps(algorithm_rdf.ir_to_jsonld(unlogged.ir))))
    insert_logger(g, lg, after, entries)
    return g


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    from case_study import run
    out = tmp_path_factory.mktemp("case-study")
    exe, ir, sc = run.prepare(out)
    return {"exe": exe, "ir": ir, "sc": sc, "out": out, "csv": run.simulate(exe, out / "log.csv", SECONDS)}


def _rows(csv):
    with open(csv) as f:
        names = f.readline().strip().split(",")
    return names, np.loadtxt(csv, delimiter=",", skiprows=1)


def _params(ir):
    """f_max, v_max, up -- the generated constants (from models/case-study/controller.jsonld)."""
    k = {v["term"].rsplit(",", 1)[-1].rstrip(")"): v["init"] for v in ir["variables"].values()
         if v["term"].startswith("ctrl_param(")}
    return k["f_max"][0], k["v_max"][0], np.array(k["up"])


# ------------------------------------------------------------------------------ logger: SPARQL = rules
def test_logger_by_sparql_equals_logger_by_rules(ruled, spliced):
    ir = algorithm_rdf.graph_to_ir(spliced)
    assert ir == ruled.ir
    assert emit.render(ir) == emit.render(ruled.ir)


def test_logger_runs_right_after_the_controller(ruled):
    s = ruled.ir["schedule"]
    ctrl = next(c for c in s if ruled.ir["closures"][c]["operator"] == "damping_control")
    log = next(c for c in s if ruled.ir["closures"][c]["operator"] == "log_record")
    assert s.index(log) == s.index(ctrl) + 1
    reads = ruled.ir["closures"][log]["reads"]
    assert sorted(ruled.ir["variables"][r]["quantity"] for r in reads) == ["joint_position", "twist", "wrench"]
    assert ruled.ir["variables"]["q_joint2"]["index"] == 1 and "q_joint2" in reads


def test_sparql_splice_refuses_a_missing_controller(unlogged):
    g = algorithm_rdf.jsonld_to_graph(algorithm_rdf.ir_to_jsonld(unlogged.ir))
    with pytest.raises(ValueError, match="exactly one match"):
        insert_logger(g, "urn:x:logger", "urn:x:no-such-controller", [("position", "urn:x:joint")])


def test_ext_logger_derives_nothing_without_log_after():
    # the extension rules loaded (extensions/pipeline.py), but no logger model: no log_after facts
    facts = flatten(load_models(gen3_files() + [QUERIES / "rnea.jsonld"]))
    model = engine.run(facts.text(), files=ext.rule_files())
    assert model.get("role") and any(str(r[0]) == "damping_control" for r in model.get("role"))
    preds = {"logging", "log_closure", "has_log_closure", "log_var", "log_size", "log_offset", "log_width",
             "log_slot", "log_component", "declared"}
    assert not any(model.get(p) for p in preds - {"declared"})
    assert not [r for r in model.get("role") if str(r[0]) == "log_record"]
    assert not [c for c in model.get("closure") if str(c[1]) == "log_record"]
    plain = pipeline.synthesize(gen3_files(), QUERIES / "rnea.jsonld", robot="gen3").ir
    assert all(c["operator"] != "log_record" for c in plain["closures"].values())


def test_extension_rules_are_stratified():
    files = engine.rule_files() + ext.rule_files()[len(engine.rule_files()):]
    rules = checker.parse_rules([(f.name, f.read_text()) for f in files])
    checker.Model(rules, [], [])        # rejects an aggregate inside recursion
    own = [r for r in rules if r["file"] in ("ext_logger.lp", "ext_damping.lp")]
    assert own
    succ = {}
    for r in rules:
        succ.setdefault((r["head"][0], len(r["head"][1])), set()).update(p for p, _k in checker.body_preds(r))
    nodes = set(succ) | {p for s in succ.values() for p in s}
    comp = {p: i for i, c in enumerate(checker.sccs(nodes, succ)) for p in c}
    for r in own:
        hp = (r["head"][0], len(r["head"][1]))
        for bp, kind in checker.body_preds(r):
            assert kind == "pos" or comp[bp] != comp[hp], f"{r['file']}:{r['line']}: {kind} {bp} in recursion"


def test_statistics_of_the_case_study_algorithm(spliced, ruled):
    stats = algorithm_rdf.statistics(spliced)
    ops = stats["closures_per_operator"]
    assert ops["damping_control"] == 1 and ops["log_record"] == 1 and ops["twist_to_root_axes"] == 1
    assert stats["data_bytes"] == 8 * sum(v["size"] for v in ruled.ir["variables"].values())


# ------------------------------------------------------------------------------ controller
def test_controller_parameters_flow_from_the_model(ruled, tmp_path):
    f_max, v_max, up = _params(ruled.ir)
    doc = json.loads((CS / "controller.jsonld").read_text())
    node = doc["@graph"][0]
    assert (f_max, v_max, list(up)) == (node["max-force"], node["max-velocity"], node["up"])
    node["max-force"] = 42.5
    (tmp_path / "controller.jsonld").write_text(json.dumps(doc))
    edited = ext.synthesize(gen3_files(), CS / "query.jsonld", [tmp_path / "controller.jsonld"], robot="gen3",
                            query="case_study")
    c = edited.files["gen3_case_study.c"]
    if "const double t" in c:      # the scalar form (policy specialize): a literal of the statement using it
        assert re.search(r"= 42\.5 [-+*/] t\d+;|[-+*/] 42\.5;", c)
    else:
        assert "K_ctrl_param_damping_f_max[1] = { 42.5 }" in c
    assert "42.5" not in ruled.files["gen3_case_study.c"]


@pytest.fixture(scope="module")
def control(sim):
    return Solver(sim["out"] / "control")


def _ee_world(model, data, q, qd):
    """Pinocchio: the end effector's (link7, joint 7) velocity [linear; angular] in root-aligned axes at its
    origin (Pinocchio's LOCAL_WORLD_ALIGNED); its pose."""
    pin.forwardKinematics(model, data, q, qd)
    R = data.oMi[7].rotation
    v = data.v[7]
    return np.concatenate([R @ v.linear, R @ v.angular]), data.oMi[7]


def _record(control, q, qd, kd):
    out = control(q=q, qd=qd, qdd=-kd * qd)
    return out, out["log_record_logger"]


def test_at_rest_the_force_is_f_max(control, sim):
    f_max, _v, up = _params(sim["ir"])
    q = np.array(sim["sc"]["q0"])
    _out, rec = _record(control, q, np.zeros(7), 0.0)
    assert_close(rec[6:12], np.concatenate([f_max * up, np.zeros(3)]), rtol=0, atol=1e-12, what="wrench at rest")
    names, rows = _rows(sim["csv"])
    assert rows[0, names.index("ctrl_wrench_damping_fz")] == f_max


def test_at_v_max_the_force_is_zero(control, sim, gen3_pin):
    _f, v_max, up = _params(sim["ir"])
    data = gen3_pin.createData()
    q = np.array(sim["sc"]["q0"])
    J = pin.computeJointJacobian(gen3_pin, data, q, 7)           # LOCAL: [linear; angular]
    pin.forwardKinematics(gen3_pin, data, q)
    R = data.oMi[7].rotation
    Jup = up @ R @ J[:3]                                         # upward velocity per joint velocity
    qd = Jup * (v_max / (Jup @ Jup))                             # the least-norm qd moving up at v_max
    _out, rec = _record(control, q, qd, 0.0)
    assert abs(up @ rec[0:3] - v_max) < 1e-12
    assert np.max(np.abs(rec[6:12])) < 1e-9


def test_control_torques_are_rnea_plus_jt_f(control, sim, gen3_pin):
    """tau = rnea(q, qd, qdd) + J^T [0; f up]: the controller's wrench acts on the end effector."""
    f_max, v_max, up = _params(sim["ir"])
    data = gen3_pin.createData()
    r = np.random.default_rng(99)
    for _ in range(20):
        q, qd = np.array(sim["sc"]["q0"]) + r.uniform(-0.5, 0.5, 7), r.uniform(-0.3, 0.3, 7)
        out, rec = _record(control, q, qd, 3.0)
        vel, M = _ee_world(gen3_pin, data, q, qd)
        assert_close(rec[0:6], vel, rtol=1e-9, atol=1e-12, what="logged end-effector twist vs Pinocchio")
        f = f_max - f_max / v_max * (up @ vel[:3])
        assert_close(rec[6:12], np.concatenate([f * up, np.zeros(3)]), rtol=1e-9, atol=1e-9, what="controller wrench")
        # Pinocchio's f_ext is what the environment exerts: the joints' J^T (f up) is its opposite
        fe = [pin.Force.Zero() for _ in range(gen3_pin.njoints)]
        fe[7] = pin.Force(-(M.rotation.T @ (f * up)), np.zeros(3))     # at link7's origin, in its axes
        expected = pin.rnea(gen3_pin, data, q, qd, -3.0 * qd, fe)
        assert_close(out["tau"], expected, rtol=1e-9, atol=1e-9, what="RNEA + controller wrench")
        assert rec[12] == q[1]


# ------------------------------------------------------------------------------ simulation
def test_logged_values_are_the_solvers_values(control, sim):
    names, rows = _rows(sim["csv"])
    kd = sim["sc"]["joint_damping"]
    nj = 7
    q0 = names.index("state_q_joint1")
    first = names.index("ee_vel_link7_root_vx")         # the record: [linear; angular], then [force; torque]
    assert len(rows) == round(SECONDS / sim["sc"]["period"])
    for k in (0, 1, 17, 500, len(rows) - 1):
        q, qd = rows[k, q0:q0 + nj], rows[k, q0 + nj:q0 + 2 * nj]
        _out, rec = _record(control, q, qd, kd)
        assert_close(rows[k, first:first + 13], rec, rtol=1e-14, atol=1e-15, what=f"logged record at step {k}")


def test_plant_is_aba_with_semi_implicit_euler(control, sim):
    names, rows = _rows(sim["csv"])
    plant = Solver(sim["out"] / "plant")
    kd, dt = sim["sc"]["joint_damping"], sim["sc"]["period"]
    q0 = names.index("state_q_joint1")
    for k in (0, 10, 999):
        q, qd = rows[k, q0:q0 + 7], rows[k, q0 + 7:q0 + 14]
        out, _ = _record(control, q, qd, kd)
        qdd = plant(q=q, qd=qd, tau=out["tau"])["qdd"]
        qd1 = qd + dt * qdd
        assert_close(rows[k + 1, q0 + 7:q0 + 14], qd1, rtol=1e-12, atol=1e-14, what="qd integration")
        assert_close(rows[k + 1, q0:q0 + 7], q + dt * qd1, rtol=1e-12, atol=1e-14, what="q integration")


def test_simulation_is_deterministic(sim):
    from case_study import run
    again = run.simulate(sim["exe"], sim["out"] / "again.csv", SECONDS)
    assert Path(again).read_bytes() == Path(sim["csv"]).read_bytes()


def test_push_then_release(sim):
    """The full scenario's push (run here for its first second after release is enough)."""
    from case_study import run
    sc = sim["sc"]
    csv = run.simulate(sim["exe"], sim["out"] / "push.csv", sc["push_end"] + 1.0)
    names, rows = _rows(csv)
    f_max, v_max, _up = _params(sim["ir"])
    t, v, f = rows[:, 1], rows[:, names.index("ee_vel_link7_root_vz")], rows[:, names.index("ctrl_wrench_damping_fz")]
    push = -sc["push_force"][2]
    during = (t > sc["push_start"] + 0.5) & (t < sc["push_end"])
    after = t > sc["push_end"] + 0.5
    # while pushed the end effector gives way at about v_max (1 - push / f_max), the controller resisting
    assert np.all(v[during] < 0) and np.allclose(f[during], push, rtol=0.05)
    assert np.allclose(v[during], v_max * (1 - push / f_max), rtol=0.05)
    # released, it goes back up at about v_max and the force to about 0
    assert np.allclose(v[after], v_max, rtol=0.05) and np.all(np.abs(f[after]) < 0.05 * f_max)
    assert np.all(np.abs(rows[:, names.index("state_q_joint2")] - sc["q0"][1]) < 0.2)


def test_control_step_has_no_heap_and_no_io(sim):
    c = (sim["out"] / "control" / f"{sim['ir']['function']}.c").read_text()
    for word in ("malloc", "calloc", "free(", "printf", "fopen", "fwrite", "FILE"):
        assert word not in c


def test_scenario_model_is_read(sim):
    sc = scenario(load_models([CS / "scenario.jsonld"]))
    assert sc == sim["sc"] and sc["period"] == 0.001
    h = (sim["out"] / "scenario.h").read_text()
    assert "#define CS_DT 0.001" in h and "CS_RING" in h
