"""Floating-base robots (a free-flyer joint between the world and the base) against Pinocchio's
buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()) on solo12 and talos_full_v2: RNEA, ABA, FPK, FVK and
FAK of every link, random states with random unit quaternions, 1e-9 relative. The joint-space layout is
Pinocchio's free flyer: q = [x, y, z, qx, qy, qz, qw, joints...], qd/qdd/tau = [base linear; base
angular; joints...] in the base frame; the joints after the base are in kinlog's order (solver.joints),
mapped to Pinocchio's by name."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, out_name, rng
from kinlog.targets import urdf_path

N = 25
ROBOTS = ["solo12", "talos"]


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    name = request.param
    model = pin.buildModelFromUrdf(str(urdf_path(name)), pin.JointModelFreeFlyer())
    solvers = {q: kinlog.synthesize(urdf_path(name), query=q, robot=name + "_ff", floating_base=True)
               for q in ("fpk", "fvk", "fak", "rnea", "aba")}
    return name, model, solvers


class Layout:
    """Kinlog's joint arrays <-> Pinocchio's q and v, from the solver's IR (each joint's slices)."""

    def __init__(self, model, solver):
        joints = solver.ir["joints"]
        assert joints[0]["kind"] == "free" and joints[0]["name"] == model.names[1], "the base comes first"
        assert sorted(j["name"] for j in joints) == sorted(model.names[1:]), "same joints as Pinocchio"
        self.nq, self.nv = model.nq, model.nv
        assert solver.interface["nv"] == model.nv
        self.pv = np.empty(model.nv, int)      # kinlog index -> Pinocchio's
        self.slices = []                         # (kinlog q index, nq, Pinocchio q index, its nq)
        for j in joints:
            pj = model.joints[model.getJointId(j["name"])]
            assert (pj.nq, pj.nv) == (j["nq"], j["nv"]), f"{j['name']}: the slices' sizes are Pinocchio's"
            self.slices.append((j["idx_q"], j["nq"], pj.idx_q, pj.nq))
            self.pv[j["idx_v"]:j["idx_v"] + j["nv"]] = np.arange(pj.idx_v, pj.idx_v + pj.nv)
        # kinlog's q index of each continuous joint's (cos, sin) pair
        self.continuous = [j["idx_q"] for j in joints if j.get("coords") == "cos_sin"]

    def q_to_pin(self, qk):
        out = np.empty(self.nq)
        for ik, nk, ip, npin in self.slices:
            out[ip:ip + npin] = qk[ik:ik + nk]
        return out

    def v_to_pin(self, vk):
        out = np.empty(self.nv)
        out[self.pv] = vk
        return out

    def v_from_pin(self, vp):
        return vp[self.pv]


def random_state(r, nq, nv, scale_quat=1.0, continuous=()):
    """Kinlog-layout q (base pose with a random unit quaternion, joint angles; at each index of
    `continuous` the (cos, sin) of an angle), qd, qdd, tau."""
    quat = r.normal(size=4)
    quat /= np.linalg.norm(quat)
    q = np.concatenate([r.uniform(-1, 1, 3), scale_quat * quat, r.uniform(-np.pi, np.pi, nq - 7)])
    for i in continuous:
        q[i], q[i + 1] = np.cos(q[i]), np.sin(q[i])
    return q, r.uniform(-2, 2, nv), r.uniform(-5, 5, nv), r.uniform(-20, 20, nv), quat


def test_interface_sizes(robot):
    name, model, solvers = robot
    for s in solvers.values():
        sizes = {i["name"]: i["size"] for i in s.interface["inputs"]}
        assert sizes["q"] == model.nq
        for k in ("qd", "qdd", "tau"):
            if k in sizes:
                assert sizes[k] == model.nv
    header = (solvers["rnea"].directory / f"{solvers['rnea'].name}.h").read_text()
    assert "JointModelFreeFlyer" in header and "normalised" in header and "root_joint (free flyer; C identifier root_joint)" in header


def test_rnea(robot):
    name, model, solvers = robot
    s = solvers["rnea"]
    L = Layout(model, s)
    data = model.createData()
    for i in range(N):
        q, qd, qdd, _tau, _ = random_state(rng(i), s.interface["nq"], model.nv)
        tau = pin.rnea(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(qdd))
        out = s(q=q, qd=qd, qdd=qdd)["tau"]
        assert_close(out, L.v_from_pin(tau), rtol=1e-9, atol=1e-9, what=f"{name} floating-base RNEA")


def test_aba(robot):
    name, model, solvers = robot
    s = solvers["aba"]
    L = Layout(model, s)
    data = model.createData()
    for i in range(N):
        q, qd, _qdd, tau, _ = random_state(rng(100 + i), s.interface["nq"], model.nv)
        qdd = pin.aba(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(tau))
        out = s(q=q, qd=qd, tau=tau)["qdd"]
        assert_close(out, L.v_from_pin(qdd), rtol=1e-9, atol=1e-8, what=f"{name} floating-base ABA")


def test_rnea_aba_roundtrip(robot):
    """ABA inverts RNEA, base included (an identity independent of Pinocchio)."""
    name, model, solvers = robot
    nq = solvers["rnea"].interface["nq"]
    for i in range(5):
        q, qd, qdd, _tau, _ = random_state(rng(200 + i), nq, model.nv)
        tau = solvers["rnea"](q=q, qd=qd, qdd=qdd)["tau"]
        assert_close(solvers["aba"](q=q, qd=qd, tau=tau)["qdd"], qdd, rtol=1e-8, atol=1e-8, what=f"{name} ABA(RNEA)")


def _link_frames(model, out, prefix):
    """(Pinocchio joint id, kinlog output key) of every link a joint moves: key ends in <link>_root."""
    pairs = []
    for j in range(1, model.njoints):
        link = next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
        pairs.append((j, out_name(prefix, link)))
    return pairs


def test_fpk_fvk_fak(robot):
    name, model, solvers = robot
    fpk, fvk, fak = solvers["fpk"], solvers["fvk"], solvers["fak"]
    L = Layout(model, fvk)
    data = model.createData()
    for i in range(N):
        q, qd, qdd, _tau, _ = random_state(rng(300 + i), fvk.interface["nq"], model.nv)
        pin.forwardKinematics(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(qdd))
        p, v, a = fpk(q=q), fvk(q=q, qd=qd), fak(q=q, qd=qd, qdd=qdd)
        for j, key in _link_frames(model, a, "acc"):
            assert_close(a[key], data.a[j].vector, rtol=1e-9, atol=1e-10, what=f"{name} acc {key}")
        for j, key in _link_frames(model, v, "twist"):
            frame = key[len("twist_"):]
            M = data.oMi[j]
            for out in (p, v):
                assert_close(out["pose_" + frame], M.homogeneous, rtol=1e-9, atol=1e-12, what=f"{name} pose {frame}")
            assert_close(v[key], data.v[j].vector, rtol=1e-9, atol=1e-10, what=f"{name} twist {frame}")
        # every frame FPK outputs (by default Pinocchio's named frames: joint frames, fixed links) against
        # Pinocchio's frames of the same name
        pin.updateFramePlacements(model, data)
        poses = {out_name("pose", f.name): k for k, f in enumerate(model.frames)}
        assert set(p) <= set(poses), sorted(set(p) - set(poses))
        for key, val in p.items():
            M = data.oMf[poses[key]]
            assert_close(val, M.homogeneous, rtol=1e-9, atol=1e-12, what=f"{name} frame {key}")


def test_quaternion_is_normalised(robot):
    """A non-unit quaternion is normalised: scaling it changes nothing (documented in the header)."""
    name, model, solvers = robot
    s = solvers["rnea"]
    for i in range(3):
        r = rng(400 + i)
        q, qd, qdd, _tau, _ = random_state(r, s.interface["nq"], model.nv)
        q2 = q.copy()
        q2[3:7] *= 0.37 + 3 * i
        assert_close(s(q=q2, qd=qd, qdd=qdd)["tau"], s(q=q, qd=qd, qdd=qdd)["tau"], rtol=1e-12, atol=1e-12,
                     what=f"{name} scaled quaternion")
        assert_close(solvers["fpk"](q=q2)[next(iter(solvers["fpk"].outputs))],
                     solvers["fpk"](q=q)[next(iter(solvers["fpk"].outputs))], rtol=1e-12, atol=1e-12,
                     what=f"{name} scaled quaternion FPK")


URDF_FLOATING = """<robot name="flyer">
  <link name="world"/>
  <link name="base"><inertial><origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="2.5"/>
    <inertia ixx="0.05" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.06"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="0.7"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="hand"><inertial><origin xyz="0.05 0.01 0"/><mass value="0.3"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <joint name="float" type="floating"><parent link="world"/><child link="base"/>
    <origin xyz="0.3 -0.1 0.5" rpy="0.2 -0.4 0.9"/></joint>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0.1 0.05 0" rpy="0 0.3 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="wrist" type="prismatic"><parent link="arm"/><child link="hand"/><origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
</robot>
"""


def test_urdf_floating_joint(tmp_path):
    """A URDF floating joint is a free flyer (with its <origin> before it), as Pinocchio reads it."""
    urdf = tmp_path / "flyer.urdf"
    urdf.write_text(URDF_FLOATING)
    model = pin.buildModelFromUrdf(str(urdf))
    assert model.joints[1].shortname() == "JointModelFreeFlyer"
    data = model.createData()
    rnea = kinlog.synthesize(urdf, query="rnea", robot="flyer", gravity=(0.3, -0.2, -9.81))
    aba = kinlog.synthesize(urdf, query="aba", robot="flyer", gravity=(0.3, -0.2, -9.81))
    model.gravity = pin.Motion(np.array([0.3, -0.2, -9.81, 0, 0, 0]))
    L = Layout(model, rnea)
    for i in range(10):
        q, qd, qdd, tau, _ = random_state(rng(600 + i), model.nq, model.nv)
        assert_close(rnea(q=q, qd=qd, qdd=qdd)["tau"],
                     L.v_from_pin(pin.rnea(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(qdd))),
                     rtol=1e-9, atol=1e-10, what="URDF floating joint RNEA")
        assert_close(aba(q=q, qd=qd, tau=tau)["qdd"],
                     L.v_from_pin(pin.aba(model, data, L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(tau))),
                     rtol=1e-9, atol=1e-9, what="URDF floating joint ABA")


def test_make_targets():
    from kinlog import targets
    for r in ("solo12", "talos"):
        assert {f"ff-{q}" for q in ("fpk", "fvk", "fak", "rnea", "aba")} <= set(targets.robot_queries(r))


def test_cli_proofs(tmp_path):
    """kinlog synth --floating-base --proofs: the bundle verifies with the independent checker."""
    import subprocess
    import sys
    from conftest import ROOT
    out = tmp_path / "solo12-ff-aba"
    cmd = [sys.executable, "-m", "kinlog", "--quiet", "synth", str(urdf_path("solo12")), "--query", "aba",
           "--floating-base", "--robot", "solo12", "--name", "ff_aba", "--proofs", "--out", str(out),
           # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
           "--policy", "specialize=kernels"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    header = (out / "solo12_ff_aba.h").read_text()
    assert "SOLO12_FF_ABA_NQ 19" in header and "SOLO12_FF_ABA_NV 18" in header
    r = subprocess.run([sys.executable, "-m", "kinlog", "check-proofs", str(out / "proofs"), "--rules",
                        str(ROOT / "rules")], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_kernels():
    """dyn2b/free.h against Pinocchio's quaternion and numpy's solve (through libdyn2b.so)."""
    import ctypes
    import subprocess
    from conftest import ROOT
    r = subprocess.run(["make", "-C", str(ROOT / "dyn2b"), "shared"], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    lib = ctypes.CDLL(str(ROOT / "build" / "dyn2b" / "libdyn2b.so"))
    P = ctypes.POINTER(ctypes.c_double)

    def ptr(a):
        return a.ctypes.data_as(P)
    for i in range(20):
        g = rng(700 + i)
        quat = g.normal(size=4)
        scale = g.uniform(0.2, 5.0)
        R = np.empty(9)
        lib.dyn2b_quat_to_rot(ptr(np.ascontiguousarray(scale * quat)), ptr(R))
        x, y, z, w = quat / np.linalg.norm(quat)
        assert_close(R.reshape(3, 3), pin.Quaternion(w, x, y, z).matrix(), rtol=0, atol=1e-14, what="quat_to_rot")
        A = g.normal(size=(6, 6))
        IA = np.ascontiguousarray(A @ A.T + 6 * np.eye(6))
        pA, tau = g.normal(size=6), g.normal(size=6)
        L, u, X = np.zeros(36), np.empty(6), np.empty(12)
        lib.dyn2b_aba_project_free(ptr(IA), ptr(pA), ptr(tau), ptr(L), ptr(u))
        assert_close(u, np.concatenate([tau[3:], tau[:3]]) - pA, rtol=1e-15, atol=1e-15, what="u = tau - pA")
        assert_close(np.tril(L.reshape(6, 6)), np.linalg.cholesky(IA), rtol=1e-12, atol=1e-14, what="chol(IA)")
        sol = np.empty(6)
        lib.dyn2b_chol6_solve(ptr(L), ptr(u), ptr(sol))
        assert_close(sol, np.linalg.solve(IA, u), rtol=1e-10, atol=1e-12, what="IA^-1 u")
        q7 = np.concatenate([g.normal(size=3), quat])
        lib.dyn2b_free_pose(ptr(q7), ptr(X))
        assert_close(X[:9], R, rtol=0, atol=1e-14, what="free_pose R")
        assert_close(X[9:], q7[:3], rtol=0, atol=1e-300, what="free_pose p")


def test_hybrid_dynamics_foot_constraint(tmp_path):
    """Hybrid dynamics on the floating solo12, from a hand-written query: a Cartesian acceleration
    constraint on a lower leg (the linear part of its spatial acceleration along x, y, z, directions
    [linear; angular], gravity included: beta is the leg's true acceleration) against a numpy KKT solve
    built from Pinocchio's free-flyer crba, rnea, joint Jacobian and data.a."""
    import json
    from kinlog.translator.floating_base import floating_base, world_frame
    from kinlog.translator.urdf import import_urdf
    files = import_urdf(urdf_path("solo12"), tmp_path / "solo")
    rob = "https://w3id.org/kinlog/robots/solo/"
    root = rob + "link/base_link/root"
    models = [f for f in files if "queries" not in f.parts]
    models.append(floating_base(root, root + "/origin", tmp_path / "floating-base.jsonld"))
    world, leg = world_frame(root), rob + "link/FL_LOWER_LEG/root"
    G = "https://comp-rob2b.github.io/metamodels/geometry/coordinates#"
    K = "https://w3id.org/kinlog/vocab#"
    acc = {"@id": "urn:q:g", "@type": G + "AccelerationTwistCoordinate", G + "as-seen-by": {"@id": world},
           G + "angular-acceleration": {"@list": [0.0, 0.0, 0.0]}, G + "linear-acceleration": {"@list": [0.0, 0.0, 9.81]}}
    drivers = [{"@id": f"urn:q:c{k}", "@type": K + "AccelerationConstraint", K + "acts-on": {"@id": leg},
                K + "direction": {"@list": [0.0] * k + [1.0] + [0.0] * (5 - k)}} for k in range(3)]
    query = {"@id": "urn:q:hd", "@type": K + "Query", K + "solver": {"@id": K + "HybridDynamics"},
             K + "root": {"@id": world}, K + "base-acceleration": {"@id": "urn:q:g"},
             K + "driver": [{"@id": d["@id"]} for d in drivers]}
    qfile = tmp_path / "ff_hd.jsonld"
    qfile.write_text(json.dumps({"@graph": [query, acc] + drivers}))
    hd = kinlog.synthesize(models, query=qfile, robot="solo12")
    model = pin.buildModelFromUrdf(str(urdf_path("solo12")), pin.JointModelFreeFlyer())
    data = model.createData()
    L = Layout(model, hd)
    j = model.getJointId("FL_KFE")
    A = np.zeros((6, 3))
    A[:3, :] = np.eye(3)                              # rows [linear; angular]: the leg frame's x, y, z
    for i in range(N):
        q, qd, _qdd, tau, _ = random_state(rng(900 + i), hd.interface["nq"], model.nv)
        beta = rng(950 + i).uniform(-3, 3, 3)
        qp, vp, tp = L.q_to_pin(q), L.v_to_pin(qd), L.v_to_pin(tau)
        M = pin.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.rnea(model, data, qp, vp, np.zeros(model.nv))
        pin.computeJointJacobians(model, data, qp)
        J = pin.getJointJacobian(model, data, j, pin.LOCAL)
        Jc = A.T @ J
        pin.forwardKinematics(model, data, qp, vp, np.zeros(model.nv))
        drift = data.a[j].vector
        KKT = np.block([[M, -Jc.T], [Jc, np.zeros((3, 3))]])
        sol = np.linalg.solve(KKT, np.concatenate([tp - h, beta - A.T @ drift]))
        out = hd(q=q, qd=qd, tau=tau, beta=beta)
        assert_close(out["qdd"], L.v_from_pin(sol[:model.nv]), rtol=1e-9, atol=1e-8, what="floating HD qdd vs KKT")
        assert_close(out["nu"], sol[model.nv:], rtol=1e-9, atol=1e-8, what="floating HD constraint forces vs KKT")


def test_free_flyer_with_an_axis_is_an_error(tmp_path):
    """A kl:FreeFlyerJoint has no axis: a kc:common-axis on one is a model error naming the joint."""
    import json
    from kinlog.base.errors import KinlogError
    from kinlog.translator.floating_base import floating_base_doc
    from kinlog.translator.urdf import import_urdf
    files = import_urdf(urdf_path("solo12"), tmp_path / "solo")
    root = "https://w3id.org/kinlog/robots/solo/link/base_link/root"
    doc = floating_base_doc(root, root + "/origin")
    joint = next(n for n in doc["@graph"] if "FreeFlyerJoint" in n["@type"])
    joint["common-axis"] = "https://w3id.org/kinlog/robots/solo/joint/FL_HAA/common-axis"
    bad = tmp_path / "floating-base.jsonld"
    bad.write_text(json.dumps(doc))
    with pytest.raises(KinlogError) as e:
        kinlog.synthesize([f for f in files if "queries" not in f.parts] + [bad],
                          query=next(f for f in files if f.name.endswith("-fpk.jsonld")), robot="bad")
    assert joint["@id"] in str(e.value) and "axis" in str(e.value)


URDF_FLOATING_BELOW = """<robot name="below">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="2"/><origin xyz="0 0.1 0.05"/>
    <inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="0.001" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="float" type="floating"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/></joint>
</robot>
"""


@pytest.mark.parametrize("query, what", [("crba", "crba"), ("minv", "minv"), ("rnea_derivatives", "rnea_derivatives")])
def test_free_flyer_below_a_joint_is_refused_in_the_users_terms(tmp_path, query, what):
    """A free flyer moved by another joint: ABA takes it (against Pinocchio), CRBA and the derivatives seed
    a free flyer's columns at the floating base only, which the rules say as a model error (composite.lp,
    derivatives_world.lp free_flyer_not_base) naming the file, the joint and the query."""
    from kinlog.base.errors import ModelError
    urdf = tmp_path / "below.urdf"
    urdf.write_text(URDF_FLOATING_BELOW)
    with pytest.raises(ModelError) as e:
        kinlog.synthesize(urdf, query=query)
    msg = str(e.value)
    assert str(urdf) in msg and "joint float" in msg and f"derives {what} with a free flyer only" in msg, msg
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    aba = kinlog.synthesize(urdf, query="aba")
    assert aba.joints == list(model.names)[1:] == ["j1", "float"]     # Pinocchio's layout: q passes as it is
    for i in range(5):
        r = rng(700 + i)
        quat = r.normal(size=4)
        q = np.concatenate([r.uniform(-3, 3, 1), r.uniform(-1, 1, 3), quat / np.linalg.norm(quat)])
        qd, tau = r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)
        assert_close(aba(q=q, qd=qd, tau=tau)["qdd"], pin.aba(model, data, q, qd, tau), rtol=1e-9, atol=1e-9,
                     what="ABA with a free flyer below a joint")
