"""Systems of robot instances (translator/system.py, kinlog/systems.py), open chains.

Oracles: Pinocchio's appendModel of the instances' models, names prefixed, at the same mountings
(tests/system_oracle.py): RNEA, ABA, CRBA, frame Jacobians, centre of mass, RNEA and ABA derivatives,
1e-9 relative on random states, for one model composed twice and for two different models (Gen3
JSON-LD + Panda URDF on a base). Then the composition itself: names, the joint order, byte-identical
files, the upstream Gen3 files unchanged as two instances, a kl:System file, the CLI, and bad systems."""
import json
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, GEN3, ROOT, UPSTREAM_CONTEXTS, assert_close, rng, upstream_files
from kinlog.base.errors import KinlogError, ModelError
from kinlog.targets import urdf_path
from system_oracle import PinSystem

GEN3_URDF = DATA / "gen3.urdf"
DUAL = ROOT / "models" / "dual-arm"
PL = [0.1, 0.3, 0.2, 0.1, -0.2, 0.3]           # the two Gen3s' mountings on the world
PR = [0.0, -0.3, 0.0, 0.0, 0.0, 1.2]
N = 10


def _state(seed, nv):
    r = rng(seed)
    return r.uniform(-np.pi, np.pi, nv), r.uniform(-2, 2, nv), r.uniform(-5, 5, nv)


class Twice:
    """The Gen3 URDF twice, on the world at two poses."""
    queries = ("rnea", "aba", "crba", "com", "rnea_derivatives", "aba_derivatives")

    def __init__(self):
        self.spec = kinlog.system({"left": (GEN3_URDF, PL), "right": (GEN3_URDF, PR)})
        gen3 = pin.buildModelFromUrdf(str(GEN3_URDF))
        self.pin = PinSystem([("left", gen3, None, PL, False), ("right", gen3, None, PR, False)])
        self.s = {q: kinlog.synthesize(self.spec, query=q) for q in self.queries}
        self.s["jacobian"] = kinlog.synthesize(self.spec, query="jacobian", frames=["left/link7", "right/link4"])


@pytest.fixture(scope="module")
def twice():
    return Twice()


def test_names_are_prefixed_and_in_the_systems_order(twice):
    s = twice.s["rnea"]
    names = [f"{p}/joint{k}" for p in ("left", "right") for k in range(1, 8)]
    assert s.joints == names
    assert s.c_names == {n: n.replace("/", "_") for n in names}
    assert s.joint_iris[0].endswith("/left/joint/joint1") and s.joint_iris[7].endswith("/right/joint/joint1")


def test_rnea_aba_crba_equal_pinocchios_append_model(twice):
    P, m, d = twice.pin, twice.pin.model, twice.pin.data
    s = twice.s
    for i in range(N):
        q, qd, qdd = _state(i, m.nv)
        tau = pin.rnea(m, d, q, qd, qdd)
        k = {n: P.v_kinlog(s["rnea"], x) for n, x in (("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau))}
        kq = P.q_kinlog(s["rnea"], q)
        assert_close(s["rnea"](q=kq, qd=k["qd"], qdd=k["qdd"])["tau"], k["tau"], rtol=1e-9, atol=1e-9, what="rnea")
        assert_close(s["aba"](q=kq, qd=k["qd"], tau=k["tau"])["qdd"], k["qdd"], rtol=1e-9, atol=1e-9, what="aba")
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        got = s["crba"](q=kq)["mass_matrix"].reshape(m.nv, m.nv)
        assert_close(got, P.matrix_kinlog(s["crba"], M), rtol=1e-9, atol=1e-10, what="crba")


def test_jacobians_and_com_equal_pinocchios(twice):
    P, m, d = twice.pin, twice.pin.model, twice.pin.data
    jac, com = twice.s["jacobian"], twice.s["com"]
    outs = {v["term"]: n for n, v in jac.ir["variables"].items() if v["role"] == "output"}
    frames = {"left/link7": next(n for t, n in outs.items() if "/left/" in t and "link7" in t),
              "right/link4": next(n for t, n in outs.items() if "/right/" in t and "link4" in t)}
    for i in range(N):
        q, _qd, _qdd = _state(50 + i, m.nv)
        out = jac(q=P.q_kinlog(jac, q))
        for frame, key in frames.items():
            J = pin.computeFrameJacobian(m, d, q, m.getFrameId(frame), pin.WORLD)
            assert_close(out[key].reshape(6, m.nv), J[:, P.v_index(jac)], rtol=1e-9, atol=1e-10, what=frame)
        c = com(q=P.q_kinlog(com, q))
        assert_close(c["com"], pin.centerOfMass(m, d, q), rtol=1e-9, atol=1e-12, what="com")
        Jc = pin.jacobianCenterOfMass(m, d, q)
        assert_close(c["jcom"].reshape(3, m.nv), Jc[:, P.v_index(com)], rtol=1e-9, atol=1e-11, what="Jcom")


def test_derivatives_equal_pinocchios(twice):
    P, m, d = twice.pin, twice.pin.model, twice.pin.data
    rd, ad = twice.s["rnea_derivatives"], twice.s["aba_derivatives"]
    for i in range(5):
        q, qd, qdd = _state(80 + i, m.nv)
        kq, kqd, kqdd = P.q_kinlog(rd, q), P.v_kinlog(rd, qd), P.v_kinlog(rd, qdd)
        dq, dv, _M = pin.computeRNEADerivatives(m, d, q, qd, qdd)
        out = rd(q=kq, qd=kqd, qdd=kqdd)
        assert_close(out["dtau_dq"].reshape(m.nv, m.nv), P.matrix_kinlog(rd, dq), rtol=1e-9, atol=1e-9, what="dtau/dq")
        assert_close(out["dtau_dqd"].reshape(m.nv, m.nv), P.matrix_kinlog(rd, dv), rtol=1e-9, atol=1e-9,
                     what="dtau/dqd")
        tau = pin.rnea(m, d, q, qd, qdd)
        aq, av, minv = pin.computeABADerivatives(m, d, q, qd, tau)
        out = ad(q=kq, qd=kqd, tau=P.v_kinlog(ad, tau))
        assert_close(out["dqdd_dq"].reshape(m.nv, m.nv), P.matrix_kinlog(ad, aq), rtol=1e-9, atol=1e-8, what="dqdd/dq")
        assert_close(out["dqdd_dqd"].reshape(m.nv, m.nv), P.matrix_kinlog(ad, av), rtol=1e-9, atol=1e-9,
                     what="dqdd/dqd")


@pytest.fixture(scope="module")
def mixed():
    """A base with two mounts; the Gen3 from its JSON-LD files on the left, the Panda URDF on the right."""
    spec = kinlog.system({"base": (DUAL / "base.urdf", [0.2, -0.1, 0.0, 0.0, 0.0, 0.4]),
                          "left": (GEN3, [0, 0, 0.02, 0, 0, 0.3], "base/mount_left"),
                          "right": (urdf_path("panda"), [0, 0, 0, 0.2, 0, -0.5], "base/mount_right")})
    P = PinSystem([("base", pin.buildModelFromUrdf(str(DUAL / "base.urdf")), None, [0.2, -0.1, 0.0, 0.0, 0.0, 0.4],
                    False),
                   ("left", pin.buildModelFromUrdf(str(GEN3_URDF)), "base/mount_left", [0, 0, 0.02, 0, 0, 0.3], False),
                   ("right", pin.buildModelFromUrdf(str(urdf_path("panda"))), "base/mount_right",
                    [0, 0, 0, 0.2, 0, -0.5], False)])
    return P, {q: kinlog.synthesize(spec, query=q) for q in ("rnea", "aba")}


def test_two_different_models_equal_pinocchios(mixed):
    P, s = mixed
    m, d = P.model, P.data
    assert s["rnea"].joints[:7] == [f"left/joint{k}" for k in range(1, 8)]
    assert s["rnea"].joints[7:] == ["right/" + m.names[j].split("/", 1)[1] for j in range(8, m.njoints)]
    for i in range(N):
        q, qd, qdd = _state(100 + i, m.nv)
        for j in range(1, m.njoints):          # the Panda's fingers (prismatic) inside their limits
            jm = m.joints[j]
            if np.isfinite(m.upperPositionLimit[jm.idx_q]) and m.upperPositionLimit[jm.idx_q] < 0.1:
                q[jm.idx_q] = 0.02
        tau = pin.rnea(m, d, q, qd, qdd)
        kq = P.q_kinlog(s["rnea"], q)
        assert_close(s["rnea"](q=kq, qd=P.v_kinlog(s["rnea"], qd), qdd=P.v_kinlog(s["rnea"], qdd))["tau"],
                     P.v_kinlog(s["rnea"], tau), rtol=1e-9, atol=1e-9, what="rnea")
        assert_close(s["aba"](q=kq, qd=P.v_kinlog(s["aba"], qd), tau=P.v_kinlog(s["aba"], tau))["qdd"],
                     P.v_kinlog(s["aba"], qdd), rtol=1e-9, atol=1e-8, what="aba")


def test_upstream_gen3_files_unchanged_as_two_instances(twice):
    files = upstream_files()
    spec = kinlog.system({"left": (files, PL), "right": (files, PR)})
    s = kinlog.synthesize(spec, query="rnea", context_map=UPSTREAM_CONTEXTS)
    assert s.joints == [f"{p}/joint{k}" for p in ("left", "right") for k in range(1, 8)]
    P, m, d = twice.pin, twice.pin.model, twice.pin.data
    for i in range(N):
        q, qd, qdd = _state(150 + i, m.nv)
        out = s(q=P.q_kinlog(s, q), qd=P.v_kinlog(s, qd), qdd=P.v_kinlog(s, qdd))["tau"]
        assert_close(out, P.v_kinlog(s, pin.rnea(m, d, q, qd, qdd)), rtol=1e-9, atol=1e-9, what="upstream rnea")


def test_joint_order_is_the_systems(tmp_path):
    """Instances in the order the system lists them, each in its own depth-first order."""
    from kinlog import systems
    spec = kinlog.system({"right": (GEN3_URDF, PR), "left": (GEN3_URDF, PL)})
    s = kinlog.synthesize(spec, query="fpk", outputs=[])
    assert s.joints == [f"{p}/joint{k}" for p in ("right", "left") for k in range(1, 8)]
    files, _ = systems.compose(spec, tmp_path / "a")
    again, _ = systems.compose(spec, tmp_path / "b")
    assert [f.read_bytes() for f in files] == [f.read_bytes() for f in again], "composing is deterministic"
    doc = json.loads(files[0].read_text())
    ids = [n["@id"] for g in doc for n in g.get("@graph", [g])]
    assert all("/right/" in i for i in ids if i.startswith("https://w3id.org/kinlog/robots/")), ids[:5]


def _system_file(tmp_path, instances, grasps=()):
    doc = {"@context": ["https://w3id.org/kinlog/metamodels/system.jsonld", {"sys": "https://example.org/cell/"}],
           "@graph": [{"@id": "sys:cell", "@type": "System", "instances": [i["@id"] for i in instances],
                       **({"grasps": [g["@id"] for g in grasps]} if grasps else {})}] + instances + list(grasps)}
    path = tmp_path / "cell.system.jsonld"
    path.write_text(json.dumps(doc, indent=1))
    return path


def _instance(name, model, **extra):
    return {"@id": f"sys:{name}", "@type": "RobotInstance", "prefix": name, "model": [str(model)], **extra}


def test_a_system_file_is_a_model(tmp_path, twice):
    path = _system_file(tmp_path, [_instance("left", GEN3_URDF, **{"mounting-pose": PL}),
                                   _instance("right", GEN3_URDF, **{"mounting-pose": PR})])
    s = kinlog.synthesize(path, query="rnea")
    P, m, d = twice.pin, twice.pin.model, twice.pin.data
    q, qd, qdd = _state(7, m.nv)
    out = s(q=P.q_kinlog(s, q), qd=P.v_kinlog(s, qd), qdd=P.v_kinlog(s, qdd))["tau"]
    assert_close(out, P.v_kinlog(s, pin.rnea(m, d, q, qd, qdd)), rtol=1e-9, atol=1e-9, what="system file rnea")


@pytest.mark.parametrize("case", ["prefix", "frame", "cycle", "instance", "shape"])
def test_bad_systems_name_the_file_and_the_instance(tmp_path, case):
    pose = {"mounting-pose": [0, 0, 0, 0, 0, 0]}
    if case == "prefix":
        insts = [_instance("left", GEN3_URDF), {**_instance("left", GEN3_URDF), "@id": "sys:other"}]
        where, words = "https://example.org/cell/other", "two instances have the prefix 'left'"
    elif case == "frame":
        insts = [_instance("base", DUAL / "base.urdf"),
                 _instance("left", GEN3_URDF, **{"mounted-on": "base/mount_middle"}, **pose)]
        where = "https://example.org/cell/left"
        words = "'base/mount_middle': instance 'base' has no frame 'mount_middle'"
    elif case == "cycle":
        insts = [_instance("a", GEN3_URDF, **{"mounted-on": "b/link7"}),
                 _instance("b", GEN3_URDF, **{"mounted-on": "a/link7"})]
        where, words = "https://example.org/cell/a", "the mountings form a cycle (a -> b -> a)"
    elif case == "instance":
        insts = [_instance("left", GEN3_URDF, **{"mounted-on": "torso/mount"})]
        where, words = "https://example.org/cell/left", "is mounted on 'torso/mount', which is no frame of an instance"
    else:                   # metamodels/system.shacl.ttl
        insts = [{**_instance("left", GEN3_URDF), "prefix": "left arm"}]
        where, words = "https://example.org/cell/left", "A robot instance has exactly one prefix (kl:prefix)"
    path = _system_file(tmp_path, insts)
    with pytest.raises(ModelError) as e:
        kinlog.synthesize(path, query="fpk")
    assert e.value.file == str(path) and e.value.node_id == where and words in str(e.value), str(e.value)
    r = subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "synth", str(path), "--query", "fpk",
                        "--out", str(tmp_path / "out")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_api_errors_are_in_the_users_words():
    with pytest.raises(KinlogError, match="instance 'left' is mounted on its own frame 'link7'"):
        kinlog.system({"left": (GEN3_URDF, None, "left/link7")})
    with pytest.raises(KinlogError, match="a pose is 6 numbers"):
        kinlog.system({"left": (GEN3_URDF, [0, 0, 0])})
    with pytest.raises(KinlogError, match="not a rotation"):
        kinlog.system({"left": (GEN3_URDF, np.diag([1.0, 2.0, 1.0, 1.0]))})
    with pytest.raises(KinlogError, match="no such file"):
        kinlog.system({"left": ROOT / "no-such.urdf"})
    with pytest.raises(KinlogError, match="grasp end effector 'left/link9': instance 'left' has no frame 'link9'"):
        kinlog.synthesize(kinlog.system({"left": GEN3_URDF, "box": kinlog.Instance(DUAL / "box.urdf", floating=True)},
                                        grasps=[("weld", "left/link9", "box/left_handle")]), query="fpk")


def test_a_4x4_pose_is_the_same_mounting():
    R = np.array(pin.rpy.rpyToMatrix(*PL[3:]))
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, PL[:3]
    a = kinlog.system({"left": (GEN3_URDF, PL)}).instances[0].mounting
    b = kinlog.system({"left": (GEN3_URDF, T)}).instances[0].mounting
    assert np.allclose(a.R, b.R, atol=1e-15) and np.allclose(a.p, b.p)


def test_cli_instances(tmp_path, twice):
    out = tmp_path / "dual"
    r = subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "synth",
                        "--instance", f"left={GEN3_URDF}@{','.join(map(str, PL))}",
                        "--instance", f"right={GEN3_URDF}@{','.join(map(str, PR))}",
                        "--query", "rnea", "--robot", "dual", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    header = (out / "dual_rnea.h").read_text()
    assert "left/joint1 (revolute; C identifier left_joint1)" in header
    iface = json.loads((out / "interface.json").read_text())
    assert iface["joints"] == twice.s["rnea"].joints
    r = subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "synth", "--instance", f"left={GEN3_URDF}",
                        "--instance", f"left={GEN3_URDF}", "--query", "rnea", "--out", str(tmp_path / "bad")],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "two instances have the prefix 'left'" in r.stderr, r.stderr
