"""Kinematic loops: a planar four-bar and a five-bar (models/fourbar, models/fivebar).

The traversal cuts each loop at a joint (a back or cross edge); FPK reports the loop-closure error of
every cut joint, checked against planar geometry computed here by hand."""
import numpy as np
import pytest

import kinlog
from conftest import ROOT, rng

FOURBAR = ROOT / "models" / "fourbar"
A, B, C, D = 0.3, 0.9, 0.6, 0.8           # crank, coupler, rocker lengths; ground pivot distance


def _files(name):
    return sorted((ROOT / "models" / name).glob("*.jsonld"))


def _circle_intersection(p, r1, q, r2, upper=True):
    d = np.linalg.norm(q - p)
    a = (r1 ** 2 - r2 ** 2 + d ** 2) / (2 * d)
    h = np.sqrt(r1 ** 2 - a ** 2)
    m = p + a * (q - p) / d
    perp = np.array([-(q - p)[1], (q - p)[0]]) / d
    return m + (h if upper else -h) * perp


@pytest.fixture(scope="module")
def fpk():
    return kinlog.synthesize(_files("fourbar"), query=FOURBAR / "queries" / "fpk.jsonld", robot="fourbar")


def test_the_loop_is_cut_at_a_joint(fpk):
    classes = fpk.ir["traversal"]["edge_class"]
    cuts = sorted(e for e, c in classes.items() if c != "tree")
    assert cuts == ["jc"], classes
    assert classes["jc"] in ("back", "cross")
    assert sorted(fpk.joints) == ["ja", "jb", "jd"], "the cut joint is not an input"
    assert "loop_error_jc" in fpk.outputs


def _q(fpk, qa, qb, qd):
    q = np.zeros(3)
    q[fpk.joints.index("ja")], q[fpk.joints.index("jb")], q[fpk.joints.index("jd")] = qa, qb, qd
    return q


def test_loop_error_is_zero_when_consistent(fpk):
    for i in range(50):
        qa = rng(i).uniform(-np.pi, np.pi)
        b = A * np.array([np.cos(qa), np.sin(qa)])
        d = np.array([D, 0.0])
        if not (abs(B - C) < np.linalg.norm(d - b) < B + C):
            continue
        c = _circle_intersection(b, B, d, C)
        qb = np.arctan2(*(c - b)[::-1]) - qa
        qd = -np.arctan2(*(d - c)[::-1])
        err = fpk(q=_q(fpk, qa, qb, qd))["loop_error_jc"]
        assert np.max(np.abs(err)) < 1e-12, err


def test_loop_error_is_the_analytic_gap_otherwise(fpk):
    for i in range(50):
        qa, qb, qd = rng(100 + i).uniform(-np.pi, np.pi, 3)
        tip = A * np.array([np.cos(qa), np.sin(qa)]) + B * np.array([np.cos(qa + qb), np.sin(qa + qb)])
        rocker_root = np.array([D, 0.0]) - C * np.array([np.cos(-qd), np.sin(-qd)])
        gap = rocker_root - tip
        err = fpk(q=_q(fpk, qa, qb, qd))["loop_error_jc"]
        np.testing.assert_allclose(err[:3], 0.0, atol=1e-14)      # parallel axes: no misalignment
        np.testing.assert_allclose(err[3:], [gap[0], gap[1], 0.0], rtol=1e-12, atol=1e-14)


def test_fivebar_has_one_cut_and_two_ground_joints():
    s = kinlog.synthesize(_files("fivebar"), query=ROOT / "models" / "fivebar" / "queries" / "fpk.jsonld",
                          robot="fivebar")
    cuts = [e for e, c in s.ir["traversal"]["edge_class"].items() if c != "tree"]
    assert len(cuts) == 1 and len(s.joints) == 4
    assert f"loop_error_{cuts[0]}" in s.outputs


# -- forward dynamics of the closed chain ------------------------------------------------------------
import pinocchio as pin  # noqa: E402

M_CRANK, M_COUPLER, M_ROCKER = 0.5, 1.2, 0.8
P = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])   # [lin;ang] <-> [ang;lin]


def _rod(mass, length, com_x):
    i_axial = mass * 0.02 ** 2 / 2
    i_rod = mass * length ** 2 / 12
    return pin.Inertia(mass, np.array([com_x, 0.0, 0.0]), np.diag([i_axial, i_rod + i_axial / 2, i_rod + i_axial / 2]))


def _pin_fourbar():
    """Pinocchio's model of kinlog's spanning tree of the four-bar, written from the geometry by hand:
    ground -ja- crank -jb- coupler, and ground -jd- rocker (kinlog walks jd backwards: q_pin = -q)."""
    m = pin.Model()
    m.gravity = pin.Motion(np.array([0.0, -9.81, 0.0]), np.zeros(3))
    ja = m.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "ja")
    m.appendBodyToJoint(ja, _rod(M_CRANK, A, A / 2), pin.SE3.Identity())
    jb = m.addJoint(ja, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([A, 0, 0])), "jb")
    m.appendBodyToJoint(jb, _rod(M_COUPLER, B, B / 2), pin.SE3.Identity())
    jd = m.addJoint(0, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([D, 0, 0])), "jd")
    m.appendBodyToJoint(jd, _rod(M_ROCKER, C, -C / 2), pin.SE3.Identity())
    fo = m.addFrame(pin.Frame("rocker_root", jd, pin.SE3(np.eye(3), np.array([-C, 0, 0])), pin.FrameType.OP_FRAME))
    fw = m.addFrame(pin.Frame("coupler_tip", jb, pin.SE3(np.eye(3), np.array([B, 0, 0])), pin.FrameType.OP_FRAME))
    return m, fo, fw


def _constraint(m, d, q, v, fo, fw):
    """Rows of the cut's 5 constraints (O = rocker root, W = coupler tip, revolute about z): Jc, gamma."""
    Dm = np.zeros((6, 5))
    for k, row in enumerate([0, 1, 3, 4, 5]):      # torque x, y; force x, y, z  ([ang; lin])
        Dm[row, k] = 1.0
    pin.forwardKinematics(m, d, q, v, np.zeros(m.nv))
    pin.updateFramePlacements(m, d)
    pin.computeJointJacobians(m, d, q)
    JO = P @ pin.getFrameJacobian(m, d, fo, pin.LOCAL)
    JW = P @ pin.getFrameJacobian(m, d, fw, pin.LOCAL)
    M_WO = d.oMf[fw].inverse() * d.oMf[fo]                        # pose of O w.r.t. W
    X_OW = P @ M_WO.inverse().action @ P                          # motion: W coords -> O coords
    vO = P @ pin.getFrameVelocity(m, d, fo, pin.LOCAL).vector
    vW = P @ pin.getFrameVelocity(m, d, fw, pin.LOCAL).vector
    aO = P @ pin.getFrameAcceleration(m, d, fo, pin.LOCAL).vector
    aW = P @ pin.getFrameAcceleration(m, d, fw, pin.LOCAL).vector
    rel = vO - X_OW @ vW
    cross = np.block([[_skew(vO[:3]), np.zeros((3, 3))], [_skew(vO[3:]), _skew(vO[:3])]])
    Jc = Dm.T @ (JO - X_OW @ JW)
    gamma = Dm.T @ (cross @ rel) - Dm.T @ (aO - X_OW @ aW)
    return Jc, gamma


def _skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def _consistent_state(i):
    """A closed four-bar (q) moving along the loop (qd), in Pinocchio's coordinates [ja, jb, jd]."""
    r = rng(200 + i)
    while True:
        qa = r.uniform(-np.pi, np.pi)
        b = A * np.array([np.cos(qa), np.sin(qa)])
        dd = np.array([D, 0.0])
        if abs(B - C) + 1e-3 < np.linalg.norm(dd - b) < B + C - 1e-3:
            break
    c = _circle_intersection(b, B, dd, C)
    q_pin = np.array([qa, np.arctan2(*(c - b)[::-1]) - qa, np.arctan2(*(dd - c)[::-1])])  # jd_pin = rocker angle
    return q_pin, r


def test_fourbar_forward_dynamics_equals_kkt():
    s = kinlog.synthesize(_files("fourbar"), query=FOURBAR / "queries" / "fd.jsonld", robot="fourbar")
    m, fo, fw = _pin_fourbar()
    d = m.createData()
    # kinlog joint j <-> Pinocchio velocity index and sign (jd is walked backwards)
    pin_index = {"ja": (0, 1.0), "jb": (1, 1.0), "jd": (2, -1.0)}
    to_kl = lambda x: np.array([pin_index[j][1] * x[pin_index[j][0]] for j in s.joints])   # noqa: E731
    for i in range(100):
        q, r = _consistent_state(i)
        Jc0, _ = _constraint(m, d, q, np.zeros(3), fo, fw)
        null = np.linalg.svd(Jc0)[2][-1]                     # the one-DoF motion of the closed loop
        v = null * r.uniform(-3, 3)
        tau = r.uniform(-5, 5, 3)
        Jc, gamma = _constraint(m, d, q, v, fo, fw)
        assert np.max(np.abs(Jc @ v)) < 1e-9                # a consistent velocity
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.rnea(m, d, q, v, np.zeros(3))
        K = np.block([[M, -Jc.T], [Jc, np.zeros((5, 5))]])
        sol = np.linalg.lstsq(K, np.concatenate([tau - h, gamma]), rcond=None)[0]
        qdd_kkt = sol[:3]
        out = s(q=to_kl(q), qd=to_kl(v), tau=to_kl(tau))
        qdd = np.array([pin_index[j][1] * out["qdd"][s.joints.index(j)] for j in ("ja", "jb", "jd")])
        np.testing.assert_allclose(qdd, qdd_kkt, rtol=1e-9, atol=1e-9)
        residual = Jc @ qdd - gamma
        assert np.max(np.abs(residual)) < 1e-9, residual


# -- bad topologies -------------------------------------------------------------------------------------
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402


def _fourbar_copy(tmp_path, edit):
    out = tmp_path / "fourbar"
    (out / "queries").mkdir(parents=True)
    for f in _files("fourbar") + sorted((FOURBAR / "queries").glob("*.jsonld")):
        rel = f.relative_to(FOURBAR)
        (out / rel).write_text(f.read_text())
    edit(out)
    return out


def _synth(folder, query):
    r = subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "synth", *sorted(map(str, folder.glob("*.jsonld"))),
                        "--query", str(query), "--out", str(folder / "out"), "--no-compile"],
                       capture_output=True, text=True, cwd=ROOT)
    return r


def test_disconnected_model_is_an_error(tmp_path):
    def cut_joint_d(folder):      # drop jd and jc: the rocker hangs on nothing
        p = folder / "kin-chain.jsonld"
        doc = json.loads(p.read_text())
        doc["@graph"] = [n for n in doc["@graph"] if not n["@id"].startswith(("rob:jd", "rob:jc"))]
        p.write_text(json.dumps(doc))
    folder = _fourbar_copy(tmp_path, cut_joint_d)
    r = _synth(folder, folder / "queries" / "fpk.jsonld")
    assert r.returncode == 2, r.stderr
    assert "not connected to the root" in r.stderr and "rocker" in r.stderr and "geometry.jsonld" in r.stderr
    assert "Traceback" not in r.stderr and not (folder / "out").exists()


def test_two_roots_is_an_error(tmp_path):
    def drop_jd_and_root(folder):
        p = folder / "kin-chain.jsonld"
        doc = json.loads(p.read_text())
        doc["@graph"] = [n for n in doc["@graph"] if not n["@id"].startswith(("rob:jd", "rob:jc"))]
        p.write_text(json.dumps(doc))
        # a query without a root: the rules look for frames no edge leads to
        q = folder / "queries" / "fpk.jsonld"
        qd = json.loads(q.read_text())
        del qd["@graph"][0]["root"]
        q.write_text(json.dumps(qd))
    folder = _fourbar_copy(tmp_path, drop_jd_and_root)
    r = kinlog_error(folder)
    assert "root frames" in r and "exactly one" in r, r


def kinlog_error(folder):
    from kinlog import pipeline
    from kinlog.base.errors import KinlogError
    try:
        pipeline.synthesize(sorted(folder.glob("*.jsonld")), folder / "queries" / "fpk.jsonld",
                            validate_models=False)   # the query shape requires a root; the rules must also say why
    except KinlogError as e:
        return str(e)
    raise AssertionError("no error for a model with two roots")


def _pin_fivebar():
    """Pinocchio's model of kinlog's spanning tree of the five-bar: two serial arms from the ground
    (ja-jb on the left, je-jd on the right); the cut jc joins the two distal tips."""
    m = pin.Model()
    m.gravity = pin.Motion(np.array([0.0, -9.81, 0.0]), np.zeros(3))
    ja = m.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "ja")
    m.appendBodyToJoint(ja, _rod(0.6, 0.4, 0.2), pin.SE3.Identity())
    jb = m.addJoint(ja, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([0.4, 0, 0])), "jb")
    m.appendBodyToJoint(jb, _rod(0.7, 0.6, 0.3), pin.SE3.Identity())
    je = m.addJoint(0, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([0.5, 0, 0])), "je")
    m.appendBodyToJoint(je, _rod(0.6, 0.4, 0.2), pin.SE3.Identity())
    jd = m.addJoint(je, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([0.4, 0, 0])), "jd")
    m.appendBodyToJoint(jd, _rod(0.7, 0.6, 0.3), pin.SE3.Identity())
    tip = pin.SE3(np.eye(3), np.array([0.6, 0, 0]))
    fo = m.addFrame(pin.Frame("right_distal_tip", jd, tip, pin.FrameType.OP_FRAME))   # jc's "of" frame
    fw = m.addFrame(pin.Frame("left_distal_tip", jb, tip, pin.FrameType.OP_FRAME))    # jc's "wrt" frame
    return m, fo, fw


def test_fivebar_forward_dynamics_equals_kkt():
    folder = ROOT / "models" / "fivebar"
    s = kinlog.synthesize(_files("fivebar"), query=folder / "queries" / "fd.jsonld", robot="fivebar")
    assert sorted(s.joints) == ["ja", "jb", "jd", "je"]
    m, fo, fw = _pin_fivebar()
    d = m.createData()
    order = ["ja", "jb", "je", "jd"]                        # Pinocchio's velocity order
    to_kl = lambda x: np.array([x[order.index(j)] for j in s.joints])   # noqa: E731
    done = 0
    for i in range(200):
        r = rng(300 + i)
        qa, qe = r.uniform(0.5, 2.5), r.uniform(0.5, 2.5)
        bl = 0.4 * np.array([np.cos(qa), np.sin(qa)])
        br = np.array([0.5, 0.0]) + 0.4 * np.array([np.cos(qe), np.sin(qe)])
        if not 0.05 < np.linalg.norm(br - bl) < 1.15:
            continue
        c = _circle_intersection(bl, 0.6, br, 0.6, upper=False)
        q = np.array([qa, np.arctan2(*(c - bl)[::-1]) - qa, qe, np.arctan2(*(c - br)[::-1]) - qe])
        Jc0, _ = _constraint(m, d, q, np.zeros(4), fo, fw)
        null = np.linalg.svd(Jc0)[2][-2:]                   # the loop's two degrees of freedom
        v = null.T @ r.uniform(-2, 2, 2)
        tau = r.uniform(-3, 3, 4)
        Jc, gamma = _constraint(m, d, q, v, fo, fw)
        assert np.max(np.abs(Jc @ v)) < 1e-9
        if np.linalg.svd(Jc, compute_uv=False)[1] < 1e-3:
            continue                                          # near a singular configuration
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.rnea(m, d, q, v, np.zeros(4))
        K = np.block([[M, -Jc.T], [Jc, np.zeros((5, 5))]])
        qdd_kkt = np.linalg.lstsq(K, np.concatenate([tau - h, gamma]), rcond=None)[0][:4]
        out = s(q=to_kl(q), qd=to_kl(v), tau=to_kl(tau))
        qdd = np.array([out["qdd"][s.joints.index(j)] for j in order])
        np.testing.assert_allclose(qdd, qdd_kkt, rtol=1e-9, atol=1e-9)
        assert np.max(np.abs(Jc @ qdd - gamma)) < 1e-9
        done += 1
    assert done >= 50, done
