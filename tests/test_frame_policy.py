"""Policy frame: body | root (rules/policy_frame.lp): twists, accelerations and forces accumulated
in the segments' own frames or in the stationary root frame.

FVK twists and FAK accelerations against Pinocchio's LOCAL (body) and WORLD (root) quantities; RNEA and
ABA give the same torques and accelerations under either policy, and Pinocchio's (rnea, aba); random
states, 1e-9 relative against Pinocchio, 1e-10 between the two policies."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, assert_close, pin_config, rng
from kinlog.base.errors import KinlogError
from kinlog.targets import urdf_path

N = 20
ROBOTS = ["gen3", "ur5", "panda", "kinova"]     # kinova: continuous joints (q holds cos, sin)
OUTWARD = {"twist": ("twist_outward", "twist_root"), "acc": ("acc_outward", "acc_root")}


def _urdf(name):
    return DATA / "gen3.urdf" if name == "gen3" else urdf_path(name)


def _joint_outputs(solver, what):
    """{Pinocchio joint name: output name} of the segment twists (what = twist) or accelerations (acc):
    the outward step that reads the joint's qd and writes the segment's screw, which the interface shows
    in Pinocchio's order (a screw_swap into the output, rules/interface.lp)."""
    shown = {c["args"]["in"]: c["args"]["out"] for c in solver.ir["closures"].values()
             if c["operator"] == "screw_swap" and solver.ir["variables"][c["args"]["out"]]["role"] == "output"}
    out = {}
    for c in solver.ir["closures"].values():
        if c["operator"] in OUTWARD[what] and c["args"]["out"] in shown:
            out[solver.ir["variables"][c["args"]["qd"]]["joint"]] = shown[c["args"]["out"]]
    return out


class Robot:
    def __init__(self, name):
        self.model = pin.buildModelFromUrdf(str(_urdf(name)))
        self.data = self.model.createData()
        self.s = {(q, f): kinlog.synthesize(_urdf(name), query=q, robot=name, policies={"frame": f})
                  for q in ("fvk", "fak", "rnea", "aba") for f in ("body", "root")}
        self.nv = self.model.nv

    def state(self, seed):
        """Pinocchio's q (continuous joints: cos, sin), qd, qdd; kinlog takes them unchanged."""
        r = rng(seed)
        return pin_config(self.model, r.uniform(-np.pi, np.pi, self.nv)), r.uniform(-2, 2, self.nv), \
            r.uniform(-20, 20, self.nv)


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return Robot(request.param)


def _pin_screws(robot, q, qd, qdd):
    pin.forwardKinematics(robot.model, robot.data, q, qd, qdd)
    out = {}
    for j in range(1, robot.model.njoints):
        name = robot.model.names[j]
        M = robot.data.oMi[j]
        out[name] = {("twist", "body"): robot.data.v[j].vector, ("twist", "root"): M.act(robot.data.v[j]).vector,
                     ("acc", "body"): robot.data.a[j].vector, ("acc", "root"): M.act(robot.data.a[j]).vector}
    return out


@pytest.mark.parametrize("frame", ["body", "root"])
def test_twists_and_accelerations_match_pinocchio(robot, frame):
    """body: Pinocchio's LOCAL data.v / data.a; root: WORLD (oMi acting on them)."""
    for seed in range(N):
        q, qd, qdd = robot.state(seed)
        ref = _pin_screws(robot, q, qd, qdd)
        fvk = robot.s["fvk", frame](q=q, qd=qd)
        fak = robot.s["fak", frame](q=q, qd=qd, qdd=qdd)
        for what, solver, out in (("twist", robot.s["fvk", frame], fvk), ("acc", robot.s["fak", frame], fak)):
            names = _joint_outputs(solver, what)
            assert sorted(names) == sorted(ref), "every joint's segment is an output"
            for joint, o in names.items():
                exp = ref[joint][what, frame]
                assert_close(out[o], exp, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(exp).max()),
                             what=f"{what} {frame} {joint} seed {seed}")


def test_root_outputs_say_their_frame(robot):
    q = {v["quantity"] for v in robot.s["fvk", "root"].ir["variables"].values() if v["role"] == "output"}
    assert "twist_root" in q and "twist" not in q


def test_rnea_and_aba_are_the_same_under_either_frame(robot):
    for seed in range(N):
        q, qd, qdd = robot.state(100 + seed)
        tau_b = robot.s["rnea", "body"](q=q, qd=qd, qdd=qdd)["tau"]
        tau_r = robot.s["rnea", "root"](q=q, qd=qd, qdd=qdd)["tau"]
        scale = max(1.0, np.abs(tau_b).max())
        assert_close(tau_r, tau_b, rtol=1e-10, atol=1e-10 * scale, what=f"rnea root vs body seed {seed}")
        assert_close(tau_r, pin.rnea(robot.model, robot.data, q, qd, qdd), rtol=1e-9, atol=1e-9 * scale,
                     what="rnea root vs Pinocchio")
        acc_b = robot.s["aba", "body"](q=q, qd=qd, tau=tau_b)["qdd"]
        acc_r = robot.s["aba", "root"](q=q, qd=qd, tau=tau_b)["qdd"]
        scale = max(1.0, np.abs(acc_b).max())
        assert_close(acc_r, acc_b, rtol=1e-10, atol=1e-10 * scale, what=f"aba root vs body seed {seed}")
        assert_close(acc_r, pin.aba(robot.model, robot.data, q, qd, tau_b), rtol=1e-9, atol=1e-9 * scale,
                     what="aba root vs Pinocchio")
        assert_close(acc_r, qdd, rtol=1e-7, atol=1e-7 * scale, what="aba(rnea(qdd)) = qdd")


def test_root_frame_is_a_different_schedule(robot):
    """The policy chooses other closures, not other template branches: no body-frame step is left."""
    ops_b = {c["operator"] for c in robot.s["rnea", "body"].ir["closures"].values()}
    ops_r = {c["operator"] for c in robot.s["rnea", "root"].ir["closures"].values()}
    assert {"twist_outward", "wrench_to_parent", "joint_torque"} <= ops_b
    assert not {"twist_outward", "acc_outward", "wrench_to_parent", "joint_torque"} & ops_r
    assert {"twist_root", "acc_root", "inertia_to_root", "wrench_add", "joint_torque_root"} <= ops_r
    ops_a = {c["operator"] for c in robot.s["aba", "root"].ir["closures"].values()}
    assert {"aba_init_root", "aba_project_root", "aba_to_parent_root", "aba_accel_root"} <= ops_a
    assert not {"aba_init", "aba_project", "aba_to_parent", "aba_accel"} & ops_a


def test_default_is_body():
    plain = kinlog.synthesize(DATA / "gen3.urdf", query="rnea", robot="gen3")
    body = kinlog.synthesize(DATA / "gen3.urdf", query="rnea", robot="gen3", policies={"frame": "body"})
    assert plain.ir["closures"] == body.ir["closures"]


@pytest.mark.parametrize("query, kw", [("hd", {"wrenches": ["tool0"]}), ("crba", {}),
                                       ("rnea", {"floating_base": True})])
def test_root_frame_refuses_what_it_does_not_cover(query, kw):
    with pytest.raises(KinlogError, match="frame: root"):
        kinlog.synthesize(urdf_path("ur5"), query=query, robot="ur5_frame", policies={"frame": "root"}, **kw)


def test_root_frame_with_cached_kinematics():
    """The joint columns and the root inertias depend on q alone: kinematics=cached moves them to the
    update, and the solve at that q gives RNEA's torques."""
    split = kinlog.synthesize(DATA / "gen3.urdf", query="rnea", robot="gen3",
                              policies={"frame": "root", "kinematics": "cached"})
    plain = kinlog.synthesize(DATA / "gen3.urdf", query="rnea", robot="gen3")
    stage = {c["operator"]: c.get("stage") for c in split.ir["closures"].values()}
    assert stage["joint_column"] == stage["inertia_to_root"] == "update"
    assert stage["twist_root"] == stage["joint_torque_root"] == "solve"
    for seed in range(10):
        r = rng(300 + seed)
        q, qd, qdd = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        split.update(q=q)
        tau = plain(q=q, qd=qd, qdd=qdd)["tau"]
        assert_close(split(q=q, qd=qd, qdd=qdd)["tau"], tau, rtol=1e-10, atol=1e-10 * max(1.0, np.abs(tau).max()),
                     what="root frame, cached kinematics")


@pytest.mark.parametrize("query", ["aba", "rnea"])
def test_root_frame_proofs_verify(tmp_path, query):
    from conftest import QUERIES, ROOT, gen3_files
    from kinlog import pipeline
    from kinlog.datalog.checker import check_bundle
    syn = pipeline.synthesize(gen3_files(), QUERIES / f"{query}.jsonld", robot="gen3", validate_models=False,
                              # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
                              policies={"frame": "root", "specialize": "kernels"})
    pipeline.write_outputs(syn, tmp_path / query, compile_lib=False, proofs=True)
    ok, failures, _ = check_bundle(str(tmp_path / query / "proofs"), [str(ROOT / "rules")])
    assert ok, failures[:5]
