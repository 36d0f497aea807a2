"""Whole-body queries against Pinocchio on fixed-base robots: crba (pin.crba), jacobian
(computeFrameJacobian in WORLD, LOCAL and LOCAL_WORLD_ALIGNED), com (centerOfMass,
jacobianCenterOfMass, data.mass[0]), nle (nonLinearEffects) and gravity (computeGeneralizedGravity),
1e-9 relative on random states; and the identities rnea = M qdd + h and J qd = the frame's FVK twist,
between kinlog's own solvers."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, QUERIES, assert_close, gen3_files, out_name, pin_config, q_order, rng
from kinlog.targets import urdf_path

N = 20
# Talos: tests/test_whole_body_floating.py (crba, jacobian, com on its floating base)
ROBOTS = ["gen3", "ur5", "panda", "kinova", "solo12"]
REFERENCES = {"world": pin.ReferenceFrame.WORLD, "local": pin.ReferenceFrame.LOCAL,
              "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED}


def _model(name):
    return gen3_files() if name == "gen3" else urdf_path(name)


def _pin_model(name):
    return pin.buildModelFromUrdf(str(DATA / "gen3.urdf" if name == "gen3" else urdf_path(name)))


def _leaf_links(model):
    """The BODY frames of the joints no other joint hangs from (hands, feet, tool flanges)."""
    parents = {model.parents[j] for j in range(1, model.njoints)}
    leaves = [j for j in range(1, model.njoints) if j not in parents]
    out = []
    for f in model.frames:
        if f.type == pin.FrameType.BODY and f.parentJoint in leaves and f.name not in out:
            if not any(model.frames[model.getFrameId(o)].parentJoint == f.parentJoint for o in out):
                out.append(f.name)
    return out


class Robot:
    def __init__(self, name):
        self.name, self.model = name, _pin_model(name)
        self.frames = _leaf_links(self.model)
        self.solvers = {q: kinlog.synthesize(_model(name), query=q, robot=name)
                        for q in ("crba", "com", "nle", "gravity", "rnea")}
        for ref in REFERENCES:
            self.solvers["jacobian-" + ref] = kinlog.synthesize(_model(name), query="jacobian", robot=name,
                                                                frames=self.frames, reference=ref)
        # FVK of the same frames by name: pose_<frame> and twist_<frame>
        self.solvers["fvk"] = kinlog.synthesize(_model(name), query="fvk", robot=name, frames=self.frames)
        s = self.solvers["crba"]
        names = [self.model.names[j] for j in range(1, self.model.njoints)]
        assert sorted(s.joints) == sorted(names), "same joints as Pinocchio"
        self.perm = np.array([s.joints.index(n) for n in names])   # Pinocchio coordinate -> kinlog index
        self.qperm = q_order(self.model, s)                          # the same for q (continuous: cos, sin)

    def state(self, seed):
        """Pinocchio's q (continuous joints: cos, sin), qd, qdd."""
        r = rng(seed)
        nv = self.model.nv
        return pin_config(self.model, r.uniform(-np.pi, np.pi, nv)), r.uniform(-2, 2, nv), r.uniform(-5, 5, nv)

    def to_kinlog(self, x):
        """A Pinocchio joint vector in kinlog's arrays: q (nq entries) or qd, qdd, tau (nv)."""
        k = np.empty_like(x)
        k[self.qperm if len(x) == self.model.nq else self.perm] = x
        return k

    def jac_outputs(self, solver):
        """{link name: output name} of a Jacobian solver: jac_<frame> as asked for."""
        out = {f: out_name("jac", f) for f in self.frames}
        assert sorted(solver.outputs) == sorted(out.values())
        return out


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return Robot(request.param)


def test_crba(robot):
    m, p = robot.model, robot.perm
    data = m.createData()
    for i in range(N):
        q, _qd, _qdd = robot.state(i)
        M = pin.crba(m, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        out = robot.solvers["crba"](q=robot.to_kinlog(q))["mass_matrix"]
        assert np.array_equal(out, out.T), f"{robot.name} M symmetric"
        assert_close(out[np.ix_(p, p)], M, rtol=1e-9, atol=1e-10, what=f"{robot.name} CRBA")


def test_crba_sparsity_is_the_support(robot):
    """Entries of joints on different branches are zero, and no pair is computed for them."""
    m, p = robot.model, robot.perm
    s = robot.solvers["crba"]
    entries = sum(1 for c in s.ir["closures"].values() if c["operator"] == "mass_entry")
    support = 0
    for j in range(1, m.njoints):
        a = j
        while a > 0:
            support += 1
            a = m.parents[a]
    assert entries == support, "one entry per supporting pair"
    out = s(q=robot.to_kinlog(robot.state(7)[0]))["mass_matrix"][np.ix_(p, p)]
    for i in range(1, m.njoints):
        for j in range(1, m.njoints):
            related = _supports(m, i, j) or _supports(m, j, i)
            if not related:
                assert out[i - 1, j - 1] == 0.0


def _supports(m, i, j):
    while i > 0:
        if i == j:
            return True
        i = m.parents[i]
    return False


@pytest.mark.parametrize("ref", sorted(REFERENCES))
def test_frame_jacobian(robot, ref):
    m, p = robot.model, robot.perm
    s = robot.solvers["jacobian-" + ref]
    outs = robot.jac_outputs(s)
    data = m.createData()
    for i in range(N):
        q, _qd, _qdd = robot.state(100 + i)
        out = s(q=robot.to_kinlog(q))
        for link, key in outs.items():
            J = pin.computeFrameJacobian(m, data, q, m.getFrameId(link), REFERENCES[ref])
            got = out[key][:, p]
            assert_close(got, J, rtol=1e-9, atol=1e-10, what=f"{robot.name} J({link}) {ref}")


def test_jacobian_computes_only_the_chain(robot):
    """One frame's Jacobian has one column step per joint supporting it, and no pose of another branch."""
    m = robot.model
    link = robot.frames[0]
    s = kinlog.synthesize(_model(robot.name), query="jacobian", robot=robot.name, frames=[link])
    cols = [c for c in s.ir["closures"].values() if c["operator"] == "jacobian_column"]
    chain, j = 0, m.frames[m.getFrameId(link)].parentJoint
    while j > 0:
        chain += 1
        j = m.parents[j]
    assert len(cols) == chain
    assert sum(1 for c in s.ir["closures"].values() if c["operator"] == "joint_column") == chain


def test_com(robot):
    m, p = robot.model, robot.perm
    s = robot.solvers["com"]
    data = m.createData()
    for i in range(N):
        q, _qd, _qdd = robot.state(200 + i)
        com = pin.centerOfMass(m, data, q)
        Jc = pin.jacobianCenterOfMass(m, data, q)
        out = s(q=robot.to_kinlog(q))
        assert_close(out["com"], com, rtol=1e-9, atol=1e-12, what=f"{robot.name} com")
        assert isinstance(out["mass"], float) and out["jcom"].shape == (3, m.nv)
        assert_close(out["mass"], data.mass[0], rtol=1e-12, what=f"{robot.name} mass")
        assert_close(out["jcom"][:, p], Jc, rtol=1e-9, atol=1e-11, what=f"{robot.name} Jcom")


def test_nle_and_gravity(robot):
    m = robot.model
    data = m.createData()
    for i in range(N):
        q, qd, _qdd = robot.state(300 + i)
        h = pin.nonLinearEffects(m, data, q, qd)
        g = pin.computeGeneralizedGravity(m, data, q)
        nle = robot.solvers["nle"](q=robot.to_kinlog(q), qd=robot.to_kinlog(qd))["tau"][robot.perm]
        grav = robot.solvers["gravity"](q=robot.to_kinlog(q))["tau"][robot.perm]
        assert_close(nle, h, rtol=1e-9, atol=1e-9, what=f"{robot.name} nle")
        assert_close(grav, g, rtol=1e-9, atol=1e-9, what=f"{robot.name} gravity")


def test_identities(robot):
    """rnea(q, qd, qdd) = M qdd + h; J qd (local) is the frame's twist from FVK; no Pinocchio here."""
    m = robot.model
    s = robot.solvers
    jl = robot.jac_outputs(s["jacobian-local"])
    for i in range(N):
        q, qd, qdd = (robot.to_kinlog(x) for x in robot.state(400 + i))
        M = s["crba"](q=q)["mass_matrix"]
        h = s["nle"](q=q, qd=qd)["tau"]
        tau = s["rnea"](q=q, qd=qd, qdd=qdd)["tau"]
        assert_close(tau, M @ qdd + h, rtol=1e-9, atol=1e-9, what=f"{robot.name} rnea = M qdd + h")
        twists = s["fvk"](q=q, qd=qd)
        jac = s["jacobian-local"](q=q)
        for link, key in jl.items():
            Jqd = jac[key] @ qd
            assert_close(Jqd, twists[out_name("twist", link)], rtol=1e-9, atol=1e-10,
                         what=f"{robot.name} J qd = twist({link})")


def test_query_files():
    """The gen3 query files name the same solvers as the API's named queries."""
    gen3 = gen3_files()
    for q in ("crba", "com", "nle", "gravity", "jacobian"):
        a = kinlog.synthesize(gen3, query=str(QUERIES / f"{q}.jsonld"), robot="gen3")
        assert a.ir["solver"] == q
    m = _pin_model("gen3")
    data = m.createData()
    q = rng(9).uniform(-np.pi, np.pi, m.nv)
    J = kinlog.synthesize(gen3, query=str(QUERIES / "jacobian.jsonld"), robot="gen3")(q=q)
    (key,) = J
    assert_close(J[key], pin.computeFrameJacobian(m, data, q, m.getFrameId("link7"),
                                                                    pin.ReferenceFrame.WORLD), rtol=1e-9, atol=1e-10)


def test_bad_frame_name():
    from kinlog.base.errors import QueryError
    with pytest.raises(QueryError, match="no-such-link"):
        kinlog.synthesize(urdf_path("ur5"), query="jacobian", frames=["no-such-link"])
    with pytest.raises(QueryError, match="reference"):
        kinlog.synthesize(urdf_path("ur5"), query="jacobian", reference="body")


@pytest.mark.parametrize("query", ["crba", "jacobian", "com", "nle", "gravity"])
def test_proofs_verify_and_tampering_is_rejected(tmp_path, query):
    import json
    import subprocess
    import sys
    from conftest import ROOT
    kl = [sys.executable, "-m", "kinlog"]
    out = tmp_path / query
    r = subprocess.run(kl + ["synth", *map(str, gen3_files()), "--query", str(QUERIES / f"{query}.jsonld"),
                             "--robot", "gen3", "--proofs", "--no-compile", "--out", str(out),
                             # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
                             "--policy", "specialize=kernels"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    check = kl + ["check-proofs", str(out / "proofs"), "--rules", str(ROOT / "rules")]
    r = subprocess.run(check, capture_output=True, text=True)
    assert r.returncode == 0 and "VERIFIED" in r.stdout, r.stdout + r.stderr
    # an element moved to another place of its matrix (the IR's array offset) is rejected
    ir_path = out / "proofs" / "ir.json"
    original = ir_path.read_text()
    ir = json.loads(original)
    moved = False
    for c in ir["closures"].values():
        for a in c["args"].values():
            if isinstance(a, dict) and "offset" in a and not moved:
                a["offset"] += 1
                moved = True
    if moved:
        ir_path.write_text(json.dumps(ir))
        r = subprocess.run(check, capture_output=True, text=True)
        assert r.returncode != 0 and "is at offset" in r.stdout, r.stdout
        ir_path.write_text(original)
    # a rule file of the query edited after synthesis is rejected
    rules = {"crba": "composite.lp", "jacobian": "jacobian.lp", "com": "com.lp", "nle": "solver_nle.lp",
             "gravity": "solver_gravity.lp"}[query]
    p = out / "proofs" / "rules" / rules
    p.write_text(p.read_text().replace(":- ", ":- dummy_premise, ", 1))
    r = subprocess.run(check, capture_output=True, text=True)
    assert r.returncode != 0 and f"rule file {rules}" in r.stdout, r.stdout
