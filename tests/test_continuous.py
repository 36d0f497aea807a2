"""Continuous joints (URDF type continuous, kl:continuous) as Pinocchio has them: JointModelRevoluteUnbounded,
q holds (cos, sin) of the joint's angle (nq = 2, nv = 1), so Pinocchio's q and v pass to kinlog unchanged.

Against Pinocchio at 1e-9 with Pinocchio's q as it is (kinlog's joint order is Pinocchio's; asserted):
the collection's robots with continuous joints (kinova's arm about z, tiago's wheels, the continuous double
pendulum about x) and a generated arm with continuous joints about general axes and -y (Pinocchio's
RevoluteUnboundedUnaligned; a negated axis), fixed and floating base: rnea, aba, crba, fpk (every body
frame), frame Jacobians (WORLD, LOCAL), the rnea and aba derivatives (tangent space: one column per
velocity DoF, also against central differences along the angle). On the kinova: the other queries, the
policies, a tree walked backwards through continuous joints (a query root at the hand), hybrid dynamics
with an external wrench; mimic joints with continuous leaders and followers.

A pair off the unit circle is used as given, as Pinocchio does (no normalisation): the recursive
algorithms then give Pinocchio's numbers, checked here; the mass matrix, its inverse, the derivatives and
LOCAL Jacobians compose transforms differently from Pinocchio's and need a unit pair (header, docs)."""
import json
import warnings

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import DATA, out_name, q_order, rng
from kinlog.base.errors import KinlogError, ModelError
from kinlog.targets import example_robot_data, urdf_path

pytestmark = pytest.mark.filterwarnings("ignore::kinlog.base.errors.KinlogWarning")   # published inertias

N = 8
RTOL = 1e-9
REFERENCES = {"world": pin.ReferenceFrame.WORLD, "local": pin.ReferenceFrame.LOCAL,
              "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED}

def _erd(rel):
    return example_robot_data() / rel


# continuous_arm.urdf: continuous joints about general axes (Pinocchio: RevoluteUnboundedUnaligned) and
# about -y, with a revolute and a prismatic joint, a branch and a fixed joint
PATHS = {"kinova": lambda: urdf_path("kinova"),
         "tiago": lambda: _erd("tiago_description/robots/tiago_no_hand.urdf"),
         "pendulum": lambda: _erd("double_pendulum_description/urdf/double_pendulum_continuous.urdf"),
         "unaligned": lambda: DATA / "continuous_arm.urdf"}


FULL = ("rnea", "aba", "crba", "fpk", "jacobian-world", "jacobian-local", "rnea_derivatives", "aba_derivatives")
CASES = [("kinova", False, q) for q in FULL] + [("kinova", True, q) for q in FULL] \
    + [("tiago", False, q) for q in ("rnea", "aba", "crba", "fpk", "jacobian-world")] \
    + [("tiago", True, q) for q in ("rnea", "aba")] \
    + [("pendulum", False, q) for q in FULL] + [("pendulum", True, q) for q in ("rnea", "aba", "aba_derivatives")] \
    + [("unaligned", False, q) for q in FULL] + [("unaligned", True, q) for q in ("rnea", "crba", "rnea_derivatives")]


class Robot:
    """A robot with continuous joints: Pinocchio's model (with a free flyer when floating) and kinlog's
    solvers, built on first use."""

    def __init__(self, name, floating, path):
        self.name, self.floating, self.path = name, floating, path
        self.model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer()) if floating \
            else pin.buildModelFromUrdf(str(path))
        self.data = self.model.createData()
        assert any(self.model.joints[j].nq == 2 and self.model.joints[j].nv == 1
                   for j in range(1, self.model.njoints)), f"{name} has continuous joints"
        self._solvers = {}

    def solver(self, query, **kw):
        key = (query, json.dumps(kw, sort_keys=True))
        if key not in self._solvers:
            named = query.split("-")[0]
            if named == "jacobian":
                kw = dict(kw, frames=[self.leaf()], reference=query.split("-", 1)[1])
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                self._solvers[key] = kinlog.synthesize(self.path, query=named, robot=self.name + "_ff" * self.floating,
                                                       floating_base=self.floating, **kw)
        return self._solvers[key]

    def leaf(self):
        """The body frame of the last joint (a hand, a wheel, a tool flange)."""
        j = self.model.njoints - 1
        return next(f.name for f in self.model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)

    def state(self, seed, scale=None):
        """Pinocchio's q (random unit quaternion, continuous joints' (cos, sin); with scale the pairs
        off the unit circle), qd, and a third vector."""
        r = rng(seed)
        m = self.model
        q = pin.randomConfiguration(m, -np.pi * np.ones(m.nq), np.pi * np.ones(m.nq))
        for j in range(1, m.njoints):
            jm = m.joints[j]
            if jm.shortname() == "JointModelFreeFlyer":
                q[jm.idx_q:jm.idx_q + 3] = r.uniform(-1, 1, 3)
            elif jm.nq == 2 and scale is not None:
                q[jm.idx_q:jm.idx_q + 2] *= r.uniform(*scale)
        return q, r.uniform(-2, 2, m.nv), r.uniform(-5, 5, m.nv)


_ROBOTS = {}


def robot(name, floating):
    if (name, floating) not in _ROBOTS:
        path = PATHS[name]()
        if not path.exists():
            pytest.skip(f"{path} is not in this example-robot-data")
        _ROBOTS[name, floating] = Robot(name, floating, path)
    return _ROBOTS[name, floating]


def close(actual, expected, what, rtol=RTOL):
    """Relative to the largest entry of `expected` (entries near zero at that scale)."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    scale = max(1.0, float(np.max(np.abs(expected)))) if expected.size else 1.0
    err = float(np.max(np.abs(actual - expected))) / scale if expected.size else 0.0
    assert actual.shape == expected.shape and err <= rtol, f"{what}: max error {err:.3g} (scale {scale:.3g})"


def _sym(M):
    return np.triu(M) + np.triu(M, 1).T


def _jacobian_output(s):
    (name,) = [n for n, o in s.outputs.items() if o["quantity"] == "jacobian"]
    return name


def _body_poses(r, s):
    """{Pinocchio frame id: kinlog pose output} of every BODY frame (kinlog's link frames, by IRI)."""
    terms = {v["term"]: n for n, v in s.ir["variables"].items() if v["role"] == "output" and v["quantity"] == "pose"}
    base = next(j["iri"] for j in s.ir["joints"] if j["kind"] != "free").rsplit("joint/", 1)[0]
    out = {}
    for i, f in enumerate(r.model.frames):
        if f.type == pin.FrameType.BODY and f'pose("{base}link/{f.name}/root")' in terms:
            out[i] = terms[f'pose("{base}link/{f.name}/root")']
    assert len(out) >= r.model.njoints - 1, "a pose of every moving body"
    return out


def check(r, query, q, qd, x, what):
    """kinlog's `query` at Pinocchio's (q, qd, x) (x: qdd or tau) against Pinocchio's."""
    m, d, n = r.model, r.data, r.model.nv
    s = r.solver(query)
    if query == "rnea":
        close(s(q=q, qd=qd, qdd=x)["tau"], pin.rnea(m, d, q, qd, x), f"{what} tau")
    elif query == "aba":
        close(s(q=q, qd=qd, tau=10 * x)["qdd"], pin.aba(m, d, q, qd, 10 * x), f"{what} qdd")
    elif query == "crba":
        M = s(q=q)["mass_matrix"]
        close(M, _sym(pin.crba(m, d, q)), f"{what} M")
    elif query == "fpk":
        out = s(q=q)
        pin.framesForwardKinematics(m, d, q)
        for fid, name in _body_poses(r, s).items():
            M = d.oMf[fid]
            close(out[name], M.homogeneous, f"{what} pose of {m.frames[fid].name}")
    elif query.startswith("jacobian"):
        J = s(q=q)[_jacobian_output(s)]
        ref = REFERENCES[query.split("-", 1)[1]]
        close(J, pin.computeFrameJacobian(m, d, q, m.getFrameId(r.leaf(), pin.FrameType.BODY), ref), f"{what} J")
    elif query == "rnea_derivatives":
        out = s(q=q, qd=qd, qdd=x)
        dq, dv, _ = pin.computeRNEADerivatives(m, d, q, qd, x)
        close(out["tau"], d.tau, f"{what} tau")
        close(out["dtau_dq"], dq, f"{what} dtau/dq")
        close(out["dtau_dqd"], dv, f"{what} dtau/dqd")
    elif query == "aba_derivatives":
        out = s(q=q, qd=qd, tau=10 * x)
        pin.computeABADerivatives(m, d, q, qd, 10 * x)
        close(out["qdd"], d.ddq, f"{what} qdd")
        close(out["dqdd_dq"], d.ddq_dq, f"{what} dqdd/dq")
        close(out["dqdd_dqd"], d.ddq_dv, f"{what} dqdd/dqd")
        close(out["minv"], _sym(d.Minv), f"{what} Minv")
    else:
        raise AssertionError(query)


def test_layout_is_pinocchios():
    """nq, nv, the joints, their order and every joint's slices of q and v are Pinocchio's; the header
    and interface.json say so."""
    for name in PATHS:
        for floating in (False, True):
            r = robot(name, floating)
            s = r.solver("rnea")
            m = r.model
            assert s.interface["nq"] == m.nq and s.interface["nv"] == m.nv
            assert s.joints == [m.names[j] for j in range(1, m.njoints)]
            assert [i["size"] for i in s.interface["inputs"]] == [m.nq, m.nv, m.nv]
            for j, lay in zip(range(1, m.njoints), s.interface["layout"]):
                jm = m.joints[j]
                assert (lay["joint"], lay["idx_q"], lay["nq"], lay["idx_v"], lay["nv"]) == \
                    (m.names[j], jm.idx_q, jm.nq, jm.idx_v, jm.nv), lay
                assert (lay["kind"] == "continuous") == (jm.nq == 2 and jm.nv == 1), lay
            assert list(q_order(m, s)) == list(range(m.nq))
            header = (s.directory / f"{s.name}.h").read_text()
            assert "JointModelRevoluteUnbounded" in header and "not normalised" in header
            cont = next(lay for lay in s.interface["layout"] if lay["kind"] == "continuous")
            assert f"q[{cont['idx_q']}..{cont['idx_q'] + 1}] (cos, sin), qd/qdd/tau[{cont['idx_v']}]: " \
                   f"{cont['joint']} (continuous;" in header
            assert f"_NQ {m.nq}" in header and f"_NV {m.nv}" in header


@pytest.mark.parametrize("name, floating, query", CASES)
def test_matches_pinocchio(name, floating, query):
    r = robot(name, floating)
    for i in range(N):
        q, qd, x = r.state(100 * len(query) + i)
        check(r, query, q, qd, x, f"{name}{' floating' * floating} {query} state {i}")


# The algorithms whose composition of transforms is Pinocchio's (parent to child, child to parent), so that
# a pair off the unit circle (a joint transform that is not rigid) gives Pinocchio's numbers too.
AS_GIVEN = ("rnea", "aba", "fpk", "jacobian-world")


@pytest.mark.parametrize("floating", [False, True])
@pytest.mark.parametrize("query", AS_GIVEN)
def test_pairs_off_the_unit_circle_are_used_as_pinocchio_uses_them(query, floating):
    r = robot("kinova", floating)
    for i in range(N):
        q, qd, x = r.state(900 + i, scale=(0.5, 1.5))
        check(r, query, q, qd, x, f"kinova{' floating' * floating} {query}, (cos, sin) scaled, state {i}")


def test_kinematics_off_the_unit_circle():
    """fvk, fak, com, nle and gravity with pairs off the unit circle: Pinocchio's numbers."""
    r = robot("kinova", False)
    m, d = r.model, r.data
    fvk, fak, com, nle, grav = (r.solver(k) for k in ("fvk", "fak", "com", "nle", "gravity"))
    leaf = m.getFrameId(r.leaf(), pin.FrameType.BODY)
    for i in range(N):
        q, qd, qdd = r.state(1000 + i, scale=(0.5, 1.5))
        pin.forwardKinematics(m, d, q, qd, qdd)
        close(fvk(q=q, qd=qd)[out_name("twist", r.leaf())], pin.getFrameVelocity(m, d, leaf).vector, "twist")
        close(fak(q=q, qd=qd, qdd=qdd)[out_name("acc", r.leaf())], pin.getFrameAcceleration(m, d, leaf).vector,
              "acceleration")
        out = com(q=q)
        close(out["com"], pin.centerOfMass(m, d, q), "com")
        close(out["jcom"], pin.jacobianCenterOfMass(m, d, q), "Jcom")
        close(nle(q=q, qd=qd)["tau"], pin.nonLinearEffects(m, d, q, qd), "nle")
        close(grav(q=q)["tau"], pin.computeGeneralizedGravity(m, d, q), "gravity")


def test_other_queries():
    """fvk, fak, com, nle, gravity, minv and the regressor on the kinova, Pinocchio's q unchanged."""
    r = robot("kinova", False)
    m, d, n = r.model, r.data, r.model.nv
    s = {k: r.solver(k) for k in ("fvk", "fak", "com", "nle", "gravity", "minv", "regressor")}
    for i in range(N):
        q, qd, qdd = r.state(1100 + i)
        pin.forwardKinematics(m, d, q, qd, qdd)
        v, a = s["fvk"](q=q, qd=qd), s["fak"](q=q, qd=qd, qdd=qdd)
        for j in range(1, m.njoints):
            link = next(f.name for f in m.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
            close(v[out_name("twist", link)], d.v[j].vector, f"twist {link}")
            close(a[out_name("acc", link)], d.a[j].vector, f"acceleration {link}")
        out = s["com"](q=q)
        close(out["com"], pin.centerOfMass(m, d, q), "com")
        close(out["jcom"], pin.jacobianCenterOfMass(m, d, q), "Jcom")
        close(s["nle"](q=q, qd=qd)["tau"], pin.nonLinearEffects(m, d, q, qd), "nle")
        close(s["gravity"](q=q)["tau"], pin.computeGeneralizedGravity(m, d, q), "gravity")
        pin.computeMinverse(m, d, q)
        close(s["minv"](q=q)["minv"], _sym(d.Minv), "minv")
        close(s["regressor"](q=q, qd=qd, qdd=qdd)["regressor"],
              pin.computeJointTorqueRegressor(m, d, q, qd, qdd), "regressor")


@pytest.mark.parametrize("query, policies", [
    ("aba", {"articulated_inertia": "cached"}),
    ("rnea", {"kinematics": "cached"}),
    ("aba", {"kinematics": "cached"}),
    ("rnea", {"parameters": "runtime"}),
    ("aba", {"frame": "root"}),
])
def test_policies(query, policies):
    """Each policy's solver against Pinocchio, q unchanged."""
    r = robot("kinova", False)
    m, d = r.model, r.data
    s, plain = r.solver(query, policies=policies), r.solver(query)
    extra = {"params": s.default_params()} if "params" in s.inputs else {}
    for i in range(N):
        q, qd, x = r.state(1200 + i)
        inputs = {"q": q, "qd": qd, {"rnea": "qdd", "aba": "tau"}[query]: x}
        if "update" in s.interface:            # a split solver: its q-only part first
            s.update(q=q, **extra)
        got = s(**inputs, **extra)
        what = f"{query} {policies} state {i}"
        if query == "rnea":
            close(got["tau"], pin.rnea(m, d, q, qd, x), what)
        else:
            close(got["qdd"], pin.aba(m, d, q, qd, x), what)
        assert sorted(got) == sorted(plain(**inputs))


def _tangent_step(model, q, j, h):
    """q moved by h along velocity DoF j (one-DoF joints only): an angle h along a continuous joint's
    tangent, the (cos, sin) pair rotated by h, its norm kept; h added to any other coordinate."""
    out = q.copy()
    for k in range(1, model.njoints):
        jm = model.joints[k]
        if jm.idx_v == j:
            if jm.nq == 2:
                c, s = q[jm.idx_q], q[jm.idx_q + 1]
                out[jm.idx_q], out[jm.idx_q + 1] = c * np.cos(h) - s * np.sin(h), s * np.cos(h) + c * np.sin(h)
            else:
                out[jm.idx_q] += h
            return out
    raise AssertionError(j)


def test_derivatives_are_along_the_tangent():
    """dtau/dq and dqdd/dq against central differences of kinlog's own RNEA and ABA with each continuous
    joint's (cos, sin) rotated by +-h (no Pinocchio): one column per velocity DoF."""
    r = robot("unaligned", False)
    m, n, h = r.model, r.model.nv, 1e-6
    rnea, aba, rd, ad = (r.solver(k) for k in ("rnea", "aba", "rnea_derivatives", "aba_derivatives"))
    for i in range(3):
        q, qd, x = r.state(1300 + i)
        Dt = np.array([(rnea(q=_tangent_step(m, q, j, h), qd=qd, qdd=x)["tau"]
                        - rnea(q=_tangent_step(m, q, j, -h), qd=qd, qdd=x)["tau"]) / (2 * h) for j in range(n)]).T
        Da = np.array([(aba(q=_tangent_step(m, q, j, h), qd=qd, tau=x)["qdd"]
                        - aba(q=_tangent_step(m, q, j, -h), qd=qd, tau=x)["qdd"]) / (2 * h) for j in range(n)]).T
        close(rd(q=q, qd=qd, qdd=x)["dtau_dq"], Dt, "dtau/dq vs central differences", 1e-5)
        close(ad(q=q, qd=qd, tau=x)["dqdd_dq"], Da, "dqdd/dq vs central differences", 1e-5)


def test_cos_sin_are_read_not_computed():
    """The generated C computes the sine and cosine of every revolute joint's angle and of no entry of a
    continuous joint's pair, which its steps read from q."""
    import re
    r = robot("kinova", False)
    for query in ("fpk", "rnea", "aba"):
        s = r.solver(query)
        c = (s.directory / f"{s.name}.c").read_text()
        trig = {int(k) + d for k in re.findall(r"dyn2b_sincos2\(q \+ (\d+)", c) for d in (0, 1)}
        trig |= {int(k) for k in re.findall(r"dyn2b_sincos\(q\[(\d+)\]", c)}
        for lay in s.interface["layout"]:
            i = lay["idx_q"]
            if lay["kind"] == "continuous":
                assert not {i, i + 1} & trig, (query, lay)
                if "const double t" in c:       # the scalar form (policy specialize): both read in place
                    assert re.search(rf"= .*\bq\[{i}\]", c) and re.search(rf"= .*\bq\[{i + 1}\]", c), (query, lay)
                else:
                    assert re.search(rf"q\[{i}\], (s = )?-?q\[{i + 1}\]", c), (query, lay)
            else:
                assert i in trig, (query, lay)


def test_a_tree_walked_backwards():
    """A query root at the hand: the continuous joints are walked from child to parent (the angle
    negated: (c, -s)). Each link's pose w.r.t. the hand is Pinocchio's oMhand^-1 oMlink; q in the
    solver's own joint order (by name, interface.json's layout)."""
    r = robot("kinova", False)
    m, d = r.model, r.data
    fpk = r.solver("fpk")
    base = fpk.ir["joints"][0]["iri"].rsplit("joint/", 1)[0]
    hand = r.leaf()
    s = kinlog.synthesize(r.path, query="fpk", robot="kinova_hand", root=f"{base}link/{hand}/root")
    assert s.joints != fpk.joints, "another joint order (depth first from the hand)"
    assert any(c["variant"].get("coords") == "cos_sin" and c["variant"].get("sign") == -1
               for c in s.ir["closures"].values())
    terms = {v["term"]: n for n, v in s.ir["variables"].items() if v["role"] == "output"}
    order = q_order(m, s)
    for i in range(N):
        q, _qd, _x = r.state(1400 + i)
        k = np.empty(m.nq)
        k[order] = q
        out = s(q=k)
        pin.framesForwardKinematics(m, d, q)
        T = d.oMf[m.getFrameId(hand, pin.FrameType.BODY)]
        for j in range(1, m.njoints):
            link = next(f.name for f in m.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
            if link == hand:                    # the root: the identity, no output
                continue
            X = T.actInv(d.oMf[m.getFrameId(link, pin.FrameType.BODY)])
            close(out[terms[f'pose("{base}link/{link}/root")']], X.homogeneous,
                  f"pose of {link} w.r.t. {hand}, state {i}")


def test_hybrid_dynamics_with_an_external_wrench(tmp_path):
    """kinlog's hd (an external wrench on the hand) against Pinocchio's aba with that f_ext."""
    from kinlog.translator.urdf import import_urdf
    files = import_urdf(urdf_path("kinova"), tmp_path / "kinova")
    models = [f for f in files if "queries" not in f.parts]
    aba = json.loads(next(f for f in files if f.name.endswith("-aba.jsonld")).read_text())
    (node,) = aba["@graph"]
    hand = "j2s6s200_link_6"
    query = dict(node, **{"@id": "rob:query/hd", "solver": "HybridDynamics", "driver": ["rob:query/hd-wrench"]})
    wrench = {"@id": "rob:query/hd-wrench", "@type": "ExternalWrench", "acts-on": f"rob:link/{hand}/root"}
    qfile = tmp_path / "hd.jsonld"
    ctx = aba["@context"] + [{"driver": {"@id": "kl:driver", "@type": "@id", "@container": "@set"},
                              "acts-on": {"@id": "kl:acts-on", "@type": "@id"}, "ExternalWrench": "kl:ExternalWrench"}]
    qfile.write_text(json.dumps({"@context": ctx, "@graph": [query, wrench]}))
    hd = kinlog.synthesize(models, query=qfile, robot="kinova")
    (fext,) = [n for n in hd.inputs if n.startswith("fext")]
    m = pin.buildModelFromUrdf(str(urdf_path("kinova")))
    d = m.createData()
    fid = m.getFrameId(hand, pin.FrameType.BODY)
    assert m.frames[fid].placement.isIdentity(), "the link frame is its joint's frame"
    assert hd.interface["nq"] == m.nq
    for i in range(N):
        r = rng(1500 + i)
        q = pin.randomConfiguration(m)
        qd, tau, w = r.uniform(-2, 2, m.nv), r.uniform(-10, 10, m.nv), r.uniform(-5, 5, 6)
        f = [pin.Force.Zero() for _ in range(m.njoints)]
        f[m.frames[fid].parentJoint] = pin.Force(w[:3], w[3:])     # the interface's wrench: [force; torque]
        close(hd(q=q, qd=qd, tau=tau, **{fext: w})["qdd"], pin.aba(m, d, q, qd, tau, f), f"hd, state {i}")


# -- mimic joints (Pinocchio's mimic=True) ------------------------------------------------------------------

@pytest.mark.parametrize("lead, follow, k", [("continuous", "continuous", -2.0), ("continuous", "revolute", 1.0),
                                             ("revolute", "continuous", 0.7)])
def test_mimic(lead, follow, k):
    """A follower has no coordinates; a continuous leader's angle is atan2(sin, cos), so the follower
    turns by k atan2(s, c) + o, as Pinocchio's mimic of an unbounded joint. Pinocchio couples only joints
    of equal nq: for a revolute-continuous pair its oracle is the same robot with the follower's type
    taken from the leader (the follower's own type does not matter, it has no coordinates)."""
    urdf = DATA / f"mimic_{lead}_{follow}_{k:g}.urdf"
    oracle = DATA / f"mimic_{lead}_{lead}_{k:g}.urdf"
    m = pin.buildModelFromUrdf(str(oracle), mimic=True)
    d = m.createData()
    solvers = {x: kinlog.synthesize(urdf, query=x, mimic=True) for x in ("fpk", "rnea", "crba")}
    s = solvers["rnea"]
    assert s.interface["nq"] == m.nq and s.joints == ["lead", "mid"] and list(s.mimic_joints) == ["follow"]
    for i in range(N):
        q, qd, qdd = pin.randomConfiguration(m), rng(1600 + i).uniform(-2, 2, m.nv), rng(1700 + i).uniform(-3, 3, m.nv)
        close(s(q=q, qd=qd, qdd=qdd)["tau"], pin.rnea(m, d, q, qd, qdd), f"{lead}/{follow} rnea")
        close(solvers["crba"](q=q)["mass_matrix"], _sym(pin.crba(m, m.createData(), q)),
              f"{lead}/{follow} crba")
        out = solvers["fpk"](q=q)
        pin.framesForwardKinematics(m, d, q)
        M = d.oMf[m.getFrameId("l3", pin.FrameType.BODY)]
        close(out[out_name("pose", "l3")], M.homogeneous, f"{lead}/{follow} pose of l3")


# -- bad input ---------------------------------------------------------------------------------------------

def test_continuous_on_a_prismatic_joint_is_refused(tmp_path):
    from kinlog.translator.urdf import import_urdf
    files = import_urdf(DATA / "continuous_arm.urdf", tmp_path / "m")
    model = next(f for f in files if "queries" not in f.parts)
    doc = json.loads(model.read_text())
    node = next(x for x in doc["@graph"] if x.get("@id") == "rob:joint/p4")
    node["continuous"] = True
    model.write_text(json.dumps(doc))
    qfile = next(f for f in files if f.name.endswith("-rnea.jsonld"))
    for validate in (True, False):      # SHACL, and the rules' own check
        with pytest.raises(ModelError, match="continuous") as e:
            kinlog.synthesize([model], query=qfile, robot="bad", validate=validate)
        assert "p4" in str(e.value) and "revolute" in str(e.value).lower()


def test_q_of_the_wrong_size_is_refused():
    """One angle per joint (the old layout) is an error naming the sizes, not a silent misreading."""
    r = robot("kinova", False)
    s = r.solver("rnea")
    with pytest.raises(KinlogError, match=r"\(9,\)"):
        s(q=np.zeros(6), qd=np.zeros(6), qdd=np.zeros(6))


def test_proof_bundle_verifies(tmp_path):
    """The rules deriving the layout (joints.lp's continuous_joint, joint_dof) are in the independent
    checker's subset: a Kinova bundle verifies."""
    import subprocess
    import sys
    from conftest import ROOT
    kl = [sys.executable, "-m", "kinlog", "--quiet"]
    out = tmp_path / "kinova"
    r = subprocess.run([*kl, "synth", str(urdf_path("kinova")), "--query", "aba", "--out", str(out), "--proofs",
                        # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
                        "--no-compile", "--policy", "specialize=kernels"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([*kl, "check-proofs", str(out / "proofs"), "--rules", str(ROOT / "rules")],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and "VERIFIED" in r.stdout, r.stdout + r.stderr
