"""Hybrid dynamics (Vereshchagin): drivers are external wrenches, feed-forward torques and acceleration
constraints on frames, as Pinocchio's contacts: a constraint row d holds d . a = beta for the frame's
true acceleration a (gravity included; the spatial one, or with "3d" the classical acceleration of its
origin), in the frame's axes, [linear; angular]. Oracles: pinocchio.constraintDynamics with 6D and 3D
RigidConstraintModels (zero Baumgarte gains, zero desired acceleration), Pinocchio's aba with fext, and
an independent numpy KKT solve from Pinocchio's crba, rnea, frame Jacobians and frame accelerations.
Vectors pass between kinlog and Pinocchio unchanged."""
import json
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

import kinlog
import kinlog.api
from conftest import QUERIES, assert_close, gen3_files, rng
from pin_oracle import constraint_dynamics
from kinlog.base.errors import KinlogError, QueryError
from kinlog.targets import urdf_path

N = 100
ROB = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/"
TOL = 1e-9


def _query(tmp_path, name, drivers):
    """An HD query for the project Gen3 with the given drivers [(kind, link, direction or None)]:
    directions [linear; angular], in the link frame's axes."""
    ctx = json.loads((QUERIES / "achd.jsonld").read_text())["@context"]
    nodes, ids = [], []
    for k, (kind, link, direction) in enumerate(drivers):
        node = {"@id": f"q:{name}-{k}-{link}", "@type": kind, "acts-on": f"rob:{link}-root"}
        if direction is not None:
            node["direction"] = list(direction)
        nodes.append(node)
        ids.append(node["@id"])
    q = {"@id": f"q:{name}", "@type": "Query", "solver": "HybridDynamics", "root": "rob:world-frame",
         "base-acceleration": "rob:acceleration-twist-coord-link0-wrt-world-body", "driver": ids}
    path = tmp_path / f"{name}.jsonld"
    path.write_text(json.dumps({"@context": ctx, "@graph": [q] + nodes}))
    return path


def _kkt(model, data, q, qd, tau, rows, beta, fext=None):
    """Independent constrained dynamics: M qdd - Jc^T nu = tau - h + sum J_f^T w,  Jc qdd = beta - drift,
    rows = [(frame id, row [linear; angular], classical)], fext = {frame id: [force; torque]}. A classical
    row's drift is its frame's classical acceleration (a + w x v); a spatial row's the spatial one."""
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.rnea(model, data, q, qd, np.zeros(model.nv))
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)
    rhs = tau - h
    for f, w in (fext or {}).items():
        rhs = rhs + pin.getFrameJacobian(model, data, f, pin.LOCAL).T @ w
    Jc, drift = [], []
    for f, row, classical in rows:
        acc = (pin.getFrameClassicalAcceleration if classical else pin.getFrameAcceleration)(model, data, f, pin.LOCAL)
        a = np.r_[acc.linear, pin.getFrameAcceleration(model, data, f, pin.LOCAL).angular]
        Jc.append(np.asarray(row) @ pin.getFrameJacobian(model, data, f, pin.LOCAL))
        drift.append(np.asarray(row) @ a)
    Jc, m = np.array(Jc), len(rows)
    K = np.block([[M, -Jc.T], [Jc, np.zeros((m, m))]])
    sol = np.linalg.solve(K, np.concatenate([rhs, beta - np.array(drift)]))
    return sol[:model.nv], sol[model.nv:], Jc


class Robot:
    """A fixed-base robot of the collection with its Pinocchio model and kinlog's joint order."""

    def __init__(self, name):
        self.name, self.path = name, urdf_path(name)
        self.model = pin.buildModelFromUrdf(str(self.path))
        self.data = self.model.createData()

    def perm(self, solver):
        names = [self.model.names[j] for j in range(1, self.model.njoints)]
        assert solver.joints == names, "Pinocchio's joint order"
        return np.arange(self.model.nv)

    def state(self, seed):
        """q within the joint limits, qd, tau: all from the seed (pin.randomConfiguration draws from a
        generator this process shares, so a failing state would not come back)."""
        r = rng(seed)
        nv, m = self.model.nv, self.model
        q = r.uniform(np.maximum(m.lowerPositionLimit, -np.pi), np.minimum(m.upperPositionLimit, np.pi))
        return q, r.uniform(-1.5, 1.5, nv), r.uniform(-10, 10, nv)


# Pinocchio's contacts on Panda and UR5: one 6D, one 3D, two 3D (well-conditioned pairs; on the UR5 any two
# point contacts are dependent, so its second case is a point contact and two spatial rows, checked by KKT).
CONTACTS = [("panda", [("panda_hand_tcp", "6d")]), ("panda", [("panda_hand_tcp", "3d")]),
            ("panda", [("panda_leftfinger", "3d"), ("panda_link5", "3d")]),
            ("ur5", [("tool0", "6d")]), ("ur5", [("tool0", "3d")])]


@pytest.fixture(scope="module")
def robots():
    return {n: Robot(n) for n in ("panda", "ur5")}


@pytest.mark.parametrize("name,contacts", CONTACTS, ids=[f"{n}-" + "+".join(f"{f}:{k}" for f, k in c)
                                                          for n, c in CONTACTS])
def test_contacts_equal_pinocchio_constraint_dynamics(robots, name, contacts):
    robot = robots[name]
    s = kinlog.synthesize(robot.path, query="hd", constraints=dict(contacts))
    m = sum(6 if k == "6d" else 3 for _f, k in contacts)
    assert s.inputs == ["q", "qd", "tau", "beta"] and s.interface["outputs"][-1]["size"] == m
    robot.perm(s)
    for i in range(20):
        q, qd, tau = robot.state(2600 + i)
        qdd, lam = constraint_dynamics(robot.model, robot.data, q, qd, tau, contacts)
        out = s(q=q, qd=qd, tau=tau, beta=np.zeros(m))
        scale = max(1.0, np.abs(qdd).max())
        assert_close(out["qdd"], qdd, rtol=TOL, atol=TOL * scale, what=f"{name} qdd vs constraintDynamics")
        assert_close(out["nu"], lam, rtol=TOL, atol=TOL * max(1.0, np.abs(lam).max()), what=f"{name} nu vs lambda_c")


def test_beta_zero_holds_the_frame_still(robots):
    """With beta = 0 and all six directions the frame does not accelerate, gravity included: at rest the
    end effector's acceleration (RNEA of the resulting qdd, through FAK) is zero."""
    robot = robots["ur5"]
    s = kinlog.synthesize(robot.path, query="hd", constraints={"tool0": "6d"})
    fak = kinlog.synthesize(robot.path, query="fak", frames="tool0")
    tool = robot.model.getFrameId("tool0")
    checked = 0
    for i in range(12):
        q, _qd, tau = robot.state(2650 + i)
        # six rows on six joints: qdd = J^-1 (beta - ...), so the residual grows with cond(J); a state
        # near a wrist singularity says nothing at 1e-9
        if np.linalg.cond(pin.computeFrameJacobian(robot.model, robot.data, q, tool, pin.LOCAL)) > 1e4:
            continue
        checked += 1
        qd = np.zeros(robot.model.nv)
        qdd = s(q=q, qd=qd, tau=tau, beta=np.zeros(6))["qdd"]
        a = fak(q=q, qd=qd, qdd=qdd)["acc_tool0"]
        assert np.abs(a).max() < 1e-9, a
        beta = rng(2670 + i).uniform(-1, 1, 6)        # and beta is the frame's acceleration
        a = fak(q=q, qd=qd, qdd=s(q=q, qd=qd, tau=tau, beta=beta)["qdd"])["acc_tool0"]
        assert_close(a, beta, rtol=1e-9, atol=1e-9, what="acceleration = beta")
    assert checked >= 8


def test_rows_on_two_frames_equal_kkt(robots):
    """UR5: a point contact on tool0 and two spatial rows on the wrist (its normal and a rotation), against
    the numpy KKT solve; the rows given in the order the constraints list them."""
    robot = robots["ur5"]
    rows = [[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0]]
    s = kinlog.synthesize(robot.path, query="hd", constraints={"tool0": "3d", "wrist_1_link": rows})
    t, w = robot.model.getFrameId("tool0"), robot.model.getFrameId("wrist_1_link")
    spec = [(t, e, True) for e in np.eye(6)[:3]] + [(w, np.array(r, float), False) for r in rows]
    checked = 0
    for i in range(20):
        q, qd, tau = robot.state(2700 + i)
        beta = rng(2750 + i).uniform(-2, 2, 5)
        qdd, nu, Jc = _kkt(robot.model, robot.data, q, qd, tau, spec, beta)
        if np.linalg.cond(Jc @ Jc.T) > 1e8:
            continue
        out = s(q=q, qd=qd, tau=tau, beta=beta)
        assert_close(out["qdd"], qdd, rtol=TOL, atol=TOL * max(1.0, np.abs(qdd).max()), what="UR5 qdd vs KKT")
        assert_close(out["nu"], nu, rtol=TOL, atol=TOL * max(1.0, np.abs(nu).max()), what="UR5 nu vs KKT")
        checked += 1
    assert checked >= 15


def test_quadruped_feet_in_contact():
    """solo12 on a floating base with its four feet in point contact (3D), against constraintDynamics."""
    path = urdf_path("solo12")
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    feet = [f.name for f in model.frames if f.name.endswith("_FOOT")]
    assert len(feet) == 4
    s = kinlog.synthesize(path, query="hd", floating_base=True, constraints={f: "3d" for f in feet})
    assert s.joints == [model.names[j] for j in range(1, model.njoints)]
    r = rng(2800)
    for i in range(20):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        qd, tau = r.uniform(-1.5, 1.5, model.nv), r.uniform(-3, 3, model.nv)
        tau[:6] = 0.0                                  # the base is not actuated
        qdd, lam = constraint_dynamics(model, data, q, qd, tau, [(f, "3d") for f in feet])
        out = s(q=q, qd=qd, tau=tau, beta=np.zeros(12))
        assert_close(out["qdd"], qdd, rtol=TOL, atol=TOL * max(1.0, np.abs(qdd).max()), what="solo12 qdd")
        assert_close(out["nu"], lam, rtol=TOL, atol=TOL * max(1.0, np.abs(lam).max()), what="solo12 contact forces")


@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_external_wrenches_equal_pinocchio_aba_fext(floating):
    """External wrenches on frames ([force; torque] in the frame's axes, about its origin) against pin.aba
    with fext, each wrench placed on its frame's joint (frame.placement.act); on the hand's tool frame (a
    frame off its segment's reference) and a link."""
    path = urdf_path("panda")
    model = pin.buildModelFromUrdf(str(path), *([pin.JointModelFreeFlyer()] if floating else []))
    data = model.createData()
    frames = ["panda_hand_tcp", "panda_link3"]
    s = kinlog.synthesize(path, query="hd", wrenches=frames, floating_base=floating)
    assert s.inputs == ["q", "qd", "tau", "fext_panda_hand_tcp", "fext_panda_link3"]
    assert "nu" not in s.outputs and "beta" not in s.inputs
    r = rng(2900 + floating)
    for i in range(20):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        qd, tau = r.uniform(-1.5, 1.5, model.nv), r.uniform(-10, 10, model.nv)
        w = {f: r.uniform(-10, 10, 6) for f in frames}
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        for f in frames:
            fr = model.frames[model.getFrameId(f)]
            fext[fr.parentJoint] += fr.placement.act(pin.Force(w[f]))
        expected = pin.aba(model, data, q, qd, tau, fext)
        got = s(q=q, qd=qd, tau=tau, **{f"fext_{f}": w[f] for f in frames})["qdd"]
        assert_close(got, expected, rtol=TOL, atol=TOL * max(1.0, np.abs(expected).max()), what="HD fext vs aba")


def test_rnea_external_wrench_on_a_frame():
    """RNEA with wrenches=: tau = rnea(q, qd, qdd) - J^T f, as Pinocchio's rnea with fext."""
    path = urdf_path("ur5")
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    s = kinlog.synthesize(path, query="rnea", wrenches=["tool0"])
    fr = model.frames[model.getFrameId("tool0")]
    for i in range(20):
        r = rng(2950 + i)
        q, qd, qdd, w = r.uniform(-3, 3, 6), r.uniform(-2, 2, 6), r.uniform(-5, 5, 6), r.uniform(-10, 10, 6)
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        fext[fr.parentJoint] = fr.placement.act(pin.Force(w))
        assert_close(s(q=q, qd=qd, qdd=qdd, fext_tool0=w)["tau"], pin.rnea(model, data, q, qd, qdd, fext),
                     rtol=TOL, atol=TOL, what="RNEA with fext")


def test_one_row_compiles_and_holds():
    """A single constraint row is one entry of beta and nu (the constraint-space arrays stay arrays)."""
    robot = Robot("ur5")
    s = kinlog.synthesize(robot.path, query="hd", constraints={"tool0": [[0, 0, 1, 0, 0, 0]]})
    assert {k: s.interface["inputs"][-1][k] for k in ("name", "size")} == {"name": "beta", "size": 1}
    t = robot.model.getFrameId("tool0")
    for i in range(10):
        q, qd, tau = robot.state(3000 + i)
        beta = rng(3050 + i).uniform(-1, 1, 1)
        qdd, nu, _ = _kkt(robot.model, robot.data, q, qd, tau, [(t, np.eye(6)[2], False)], beta)
        out = s(q=q, qd=qd, tau=tau, beta=beta)
        assert_close(out["qdd"], qdd, rtol=TOL, atol=TOL * max(1.0, np.abs(qdd).max()), what="one row qdd")
        assert_close(out["nu"], nu, rtol=TOL, atol=TOL * max(1.0, np.abs(nu).max()), what="one row nu")


def test_header_states_the_contact_convention():
    s = kinlog.synthesize(urdf_path("ur5"), query="hd", constraints={"tool0": "3d"}, wrenches="wrist_1_link")
    h = (s.directory / f"{s.name}.h").read_text()
    assert "[linear; angular] for motions, [force; torque] for forces" in h
    assert "CONTACT_3D" in h and "gravity included" in h
    assert "beta[2]: desired acceleration of constraint" in h and "frame tool0 <" in h
    assert "fext_wrist_1_link: external wrench" in h and "[force; torque] on the robot" in h
    assert s.interface["conventions"]["six_vectors"].startswith("Pinocchio's")


def test_hd_without_drivers_is_an_error(tmp_path):
    with pytest.raises(QueryError, match=r"constraints= .*wrenches= .*aba"):
        kinlog.synthesize(urdf_path("ur5"), query="hd")
    with pytest.raises(KinlogError, match="no driver"):
        kinlog.synthesize(gen3_files(), query=_query(tmp_path, "hd-none", []))
    r = subprocess.run([sys.executable, "-m", "kinlog", "synth", str(urdf_path("ur5")), "--query", "hd", "--out",
                        str(tmp_path / "out")], capture_output=True, text=True)
    assert r.returncode == 2 and "--constraint" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()


def test_constraint_arguments():
    from kinlog.pipeline import contact_directions, parse_constraints
    assert parse_constraints(["tool0", "ee_link:3d", "wrist_1_link:0,0,1,0,0,0;1,0,0,0,0,0",
                              "https://w3id.org/x/f"]) == {
        "tool0": "6d", "ee_link": "3d", "wrist_1_link": "0,0,1,0,0,0;1,0,0,0,0,0", "https://w3id.org/x/f": "6d"}
    assert [c for _r, c in contact_directions("f", "3d")] == [True] * 3
    assert [r for r, _c in contact_directions("f", "0,0,1,0,0,0")] == [[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]
    for bad in ("7d", [[0, 0, 1]], [[0] * 6], "1,2,x,4,5,6", []):
        with pytest.raises(QueryError, match="constraint on 'f'"):
            contact_directions("f", bad)
    with pytest.raises(QueryError, match="no frame of the model"):
        kinlog.synthesize(urdf_path("ur5"), query="hd", constraints={"no_such_frame": "6d"})
    with pytest.raises(QueryError, match="constraints= is for the hd query"):
        kinlog.synthesize(urdf_path("ur5"), query="aba", constraints={"tool0": "6d"})


def test_cli_constraint_and_wrench(tmp_path):
    out = tmp_path / "hd"
    r = subprocess.run([sys.executable, "-m", "kinlog", "synth", str(urdf_path("ur5")), "--query", "hd",
                        "--constraint", "tool0:3d", "--wrench", "wrist_1_link", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    cli = kinlog.api.Solver(out)
    assert cli.inputs == ["q", "qd", "tau", "beta", "fext_wrist_1_link"]
    api = kinlog.synthesize(urdf_path("ur5"), query="hd", constraints={"tool0": "3d"}, wrenches=["wrist_1_link"])
    kw = dict(q=rng(3100).uniform(-2, 2, 6), qd=rng(3101).uniform(-2, 2, 6), tau=rng(3102).uniform(-5, 5, 6),
              beta=rng(3103).uniform(-1, 1, 3), fext_wrist_1_link=rng(3104).uniform(-5, 5, 6))
    assert_close(cli(**kw)["qdd"], api(**kw)["qdd"], rtol=0, atol=0, what="CLI = API")


# -- the project Gen3 (JSON-LD) and its hand-written query models/queries/achd.jsonld -------------------

def test_external_wrenches_on_gen3_links(gen3_pin, tmp_path):
    hd = kinlog.synthesize(gen3_files(), query=_query(
        tmp_path, "hd-ext", [("ExternalWrench", "link3", None), ("ExternalWrench", "link5", None)]))
    data = gen3_pin.createData()
    assert [n for n in hd.inputs if n.startswith("fext_")] == ["fext_link3_root", "fext_link5_root"]
    for i in range(N):
        r = rng(7000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        w3, w5 = r.uniform(-10, 10, 6), r.uniform(-10, 10, 6)
        f = [pin.Force.Zero() for _ in range(gen3_pin.njoints)]
        f[3], f[5] = pin.Force(w3), pin.Force(w5)          # link k's frame is joint k's
        expected = pin.aba(gen3_pin, data, q, qd, tau, f)
        got = hd(q=q, qd=qd, tau=tau, fext_link3_root=w3, fext_link5_root=w5)["qdd"]
        assert_close(got, expected, rtol=1e-9, atol=1e-9, what="HD with external wrenches")


def test_achd_constraints_equal_numpy_kkt(gen3_pin):
    hd = kinlog.synthesize(gen3_files(), query=QUERIES / "achd.jsonld")
    data = gen3_pin.createData()
    # achd.jsonld: rows ee-x, ee-z (in the order of their IRIs) on link7's spatial acceleration; a push on link4
    f7, f4 = gen3_pin.getFrameId("link7"), gen3_pin.getFrameId("link4")
    rows = [(f7, np.eye(6)[0], False), (f7, np.eye(6)[2], False)]
    fname = next(n for n in hd.inputs if n.startswith("fext_"))
    for i in range(N):
        r = rng(8000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        beta, w = r.uniform(-3, 3, 2), r.uniform(-10, 10, 6)
        qdd_k, nu_k, Jc = _kkt(gen3_pin, data, q, qd, tau, rows, beta, {f4: w})
        if np.linalg.cond(Jc @ Jc.T) > 1e8:
            continue                                  # near a singular configuration
        out = hd(q=q, qd=qd, tau=tau, beta=beta, **{fname: w})
        assert_close(out["qdd"], qdd_k, rtol=1e-9, atol=1e-8, what="HD qdd vs KKT")
        assert_close(out["nu"], nu_k, rtol=1e-9, atol=1e-8, what="HD constraint forces vs KKT")


def test_drivers_are_decomposed_in_the_ir(gen3_pin, tmp_path):
    """One propagated force per driver instance and segment on its path; recomposition = the sum."""
    two = kinlog.synthesize(gen3_files(), query=_query(
        tmp_path, "hd-two", [("ExternalWrench", "link6", None), ("ExternalWrench", "link6", None)]))
    one = kinlog.synthesize(gen3_files(), query=_query(tmp_path, "hd-one", [("ExternalWrench", "link6", None)]))
    props = [t for t in (v["term"] for v in two.ir["variables"].values()) if t.startswith("d(")]
    # each of the 2 drivers on link6 is carried separately to link5 ... link1 (5 each); the fixed root
    # segment needs no force, so demand leaves it out
    assert len(props) == 10, props
    drivers = {t.split(",")[0] for t in props}
    assert len(drivers) == 2
    # each is a slice of its segment's preallocated list: link1..link5 hold 2 wrenches each
    var = {v["term"]: v for v in two.ir["variables"].values()}
    slices = {}
    for t in props:
        slices.setdefault(var[t]["list"], []).append(var[t]["offset"])
    assert sorted(len(o) for o in slices.values()) == [2] * 5 and all(sorted(o) == [0, 6] for o in slices.values())
    assert all(two.ir["variables"][lst]["size"] == 12 for lst in slices)
    names = sorted(n for n in two.inputs if n.startswith("fext_"))      # two on one frame: by their drivers
    assert len(names) == 2 and "fext_link6_root" not in names
    for i in range(20):
        r = rng(9000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        w1, w2 = r.uniform(-10, 10, 6), r.uniform(-10, 10, 6)
        got = two(q=q, qd=qd, tau=tau, **{names[0]: w1, names[1]: w2})["qdd"]
        summed = one(q=q, qd=qd, tau=tau, fext_link6_root=w1 + w2)["qdd"]
        assert_close(got, summed, rtol=1e-10, atol=1e-10, what="recomposed drivers = summed driver")


def test_rnea_with_external_wrench(gen3_pin, tmp_path):
    """RNEA with an external wrench driver of a query file: as Pinocchio's rnea with f_ext."""
    path = _query(tmp_path, "rnea-ext", [("ExternalWrench", "link7", None)])
    doc = json.loads(path.read_text())
    doc["@graph"][0]["solver"] = "RNEA"
    path.write_text(json.dumps(doc))
    s = kinlog.synthesize(gen3_files(), query=path)
    data = gen3_pin.createData()
    for i in range(N):
        r = rng(9500 + i)
        q, qd, qdd, w = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-5, 5, 7), r.uniform(-10, 10, 6)
        f = [pin.Force.Zero() for _ in range(gen3_pin.njoints)]
        f[7] = pin.Force(w)
        assert_close(s(q=q, qd=qd, qdd=qdd, fext_link7_root=w)["tau"], pin.rnea(gen3_pin, data, q, qd, qdd, f),
                     rtol=1e-9, atol=1e-9, what="RNEA with f_ext")
