"""URDF <mimic> joints, Pinocchio's two readings, against Pinocchio, random states, 1e-9 relative.

mimic=True (buildModelFromUrdf(..., mimic=True)): a follower moves as k q_leader + o and has no entry of
its own in q, qd, qdd, tau; its torque k S^T f is added to the leader's (rules/mimic.lp). kinlog's joint
vectors are Pinocchio's, unpermuted. Pinocchio 4.1 runs rnea, nle, gravity, crba and kinematics on mimic
joints and refuses aba (and computeMinverse, the derivatives); kinlog runs fpk, fvk, fak, rnea, nle,
gravity, crba, jacobian, com and jacobian_dot (tests/test_jacobian_dot.py), and refuses the rest with a
QueryError naming the followers. mimic=False: independent joints (test_import_fidelity.py has more).
A leader visited after its follower (Pinocchio cannot build that) is checked against Pinocchio's
independent model through the coupling matrix G: qd_ext = G qd, tau = G^T tau_ext, M = G^T M_ext G."""
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, out_name, pose44, rng
from kinlog.base.errors import KinlogWarning, ModelError, QueryError
from kinlog.cli import main
from kinlog.targets import urdf_path

pytestmark = pytest.mark.usefixtures("private_cache")

DATA = Path(__file__).resolve().parent / "data"
CHAIN = DATA / "mimic_chain.urdf"
RULES = Path(__file__).resolve().parent.parent / "rules"


def state(model, i):
    r = rng(i)
    return r.uniform(-1.5, 1.5, model.nq), r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)


def followers(model):
    """{follower name: (leader name, scaling, offset)} of a Pinocchio model built with mimic=True."""
    out = {}
    for f, l in zip(model.mimicking_joints, model.mimicked_joints):
        j = model.joints[f].extract()
        out[model.names[f]] = (model.names[l], j.scaling, j.offset)
    return out


@pytest.mark.parametrize("urdf", [CHAIN, "panda"])
def test_layout_is_pinocchios(urdf):
    path = urdf_path(urdf) if isinstance(urdf, str) else urdf
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    s = kinlog.synthesize(path, query="rnea", mimic=True)
    assert s.joints == [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    assert s.interface["nq"] == model.nq and s.interface["nv"] == model.nv
    assert {f: (m["leader"], m["multiplier"], m["offset"]) for f, m in s.mimic_joints.items()} == followers(model)
    assert followers(model)          # the robot has mimic joints


@pytest.mark.parametrize("query", ["rnea", "nle", "gravity"])
@pytest.mark.parametrize("urdf", [CHAIN, "panda"])
def test_torques_match_pinocchio(urdf, query):
    path = urdf_path(urdf) if isinstance(urdf, str) else urdf
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    data = model.createData()
    s = kinlog.synthesize(path, query=query, mimic=True)
    for i in range(10):
        q, qd, qdd = state(model, i)
        if query == "rnea":
            out, ref = s(q=q, qd=qd, qdd=qdd), pin.rnea(model, data, q, qd, qdd)
        elif query == "nle":
            out, ref = s(q=q, qd=qd), pin.nonLinearEffects(model, data, q, qd)
        else:
            out, ref = s(q=q), pin.computeGeneralizedGravity(model, data, q)
        assert_close(out["tau"], ref, what=f"{path.name} {query} state {i}")


@pytest.mark.parametrize("urdf", [CHAIN, "panda"])
def test_every_link_pose_matches_pinocchio(urdf):
    path = urdf_path(urdf) if isinstance(urdf, str) else urdf
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    data = model.createData()
    probe = kinlog.synthesize(path, query="rnea", mimic=True)
    base = probe.joint_iris[0].rsplit("joint/", 1)[0]
    links = {j: next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
             for j in range(1, model.njoints)}
    s = kinlog.synthesize(path, query="fpk", mimic=True,
                          outputs=[("pose", f"{base}link/{n}/root") for n in links.values()])
    for i in range(10):
        q, _qd, _qdd = state(model, i)
        out = s(q=q)
        pin.forwardKinematics(model, data, q)
        for j, n in links.items():
            assert_close(out[out_name("pose", n)], pose44(data.oMi[j]), rtol=0, atol=1e-12,
                         what=f"{path.name} {n} state {i}")


def test_twists_and_accelerations_match_pinocchio():
    """FAK (pose, twist, acceleration of every moving link) on the mimic chain: followers' qd, qdd."""
    model = pin.buildModelFromUrdf(str(CHAIN), mimic=True)
    data = model.createData()
    s = kinlog.synthesize(CHAIN, query="fak", mimic=True)
    for i in range(10):
        q, qd, qdd = state(model, i)
        out = s(q=q, qd=qd, qdd=qdd)
        pin.forwardKinematics(model, data, q, qd, qdd)
        for j in range(1, model.njoints):
            link = next(f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY)
            assert_close(out[out_name("twist", link)], data.v[j].vector, atol=1e-10, what=f"twist {link} state {i}")
            assert_close(out[out_name("acc", link)], data.a[j].vector, atol=1e-10, what=f"acc {link} state {i}")


def test_floating_base_with_mimic_joints():
    """floating_base=True and mimic=True: Pinocchio's free flyer (root_joint) first, then the joints with
    coordinates; RNEA against buildModelFromUrdf(path, JointModelFreeFlyer(), mimic=True). CRBA with a
    floating base is refused (a free flyer's six-wide entries are not coupled)."""
    model = pin.buildModelFromUrdf(str(CHAIN), pin.JointModelFreeFlyer(), mimic=True)
    data = model.createData()
    s = kinlog.synthesize(CHAIN, query="rnea", mimic=True, floating_base=True)
    assert s.joints == [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    r = np.random.default_rng(3)
    for i in range(10):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        qd, qdd = r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)
        assert_close(s(q=q, qd=qd, qdd=qdd)["tau"], pin.rnea(model, data, q, qd, qdd), what=f"state {i}")
    with pytest.raises(QueryError, match="crba with a free flyer"):
        kinlog.synthesize(CHAIN, query="crba", mimic=True, floating_base=True)


def test_leader_after_its_follower(tmp_path):
    """A follower visited before its leader (Pinocchio's reader refuses it): kinlog couples them all the
    same; checked against Pinocchio's independent model, tau = G^T rnea_ext(q_ext, G qd, G qdd)."""
    p = tmp_path / "late_leader.urdf"
    p.write_text(CHAIN.read_text().replace('name="z_side"', 'name="Aside"'))
    with pytest.raises(ValueError, match="not in the kinematic tree"):
        pin.buildModelFromUrdf(str(p), mimic=True)
    ext = pin.buildModelFromUrdf(str(p))
    data = ext.createData()
    s = kinlog.synthesize(p, query="rnea", mimic=True)
    crba = kinlog.synthesize(p, query="crba", mimic=True)
    assert crba.joints == s.joints
    names = [ext.names[j] for j in range(1, ext.njoints)]
    col = {n: s.joints.index(n) for n in s.joints}
    G, o = np.zeros((ext.nv, len(s.joints))), np.zeros(ext.nv)
    for i, n in enumerate(names):
        m = s.mimic_joints.get(n)
        if m:
            G[i, col[m["leader"]]], o[i] = m["multiplier"], m["offset"]
        else:
            G[i, col[n]] = 1.0
    assert set(s.mimic_joints) == {"Aside", "c", "d"}
    for i in range(10):
        r = rng(i)
        q, qd, qdd = r.uniform(-1.5, 1.5, 3), r.uniform(-2, 2, 3), r.uniform(-5, 5, 3)
        ref = G.T @ pin.rnea(ext, data, G @ q + o, G @ qd, G @ qdd)
        assert_close(s(q=q, qd=qd, qdd=qdd)["tau"], ref, what=f"state {i}")
        Me = pin.crba(ext, data, G @ q + o)
        Me = np.triu(Me) + np.triu(Me, 1).T
        assert_close(crba(q=q)["mass_matrix"], G.T @ Me @ G, what=f"M state {i}")


def test_default_reading_is_independent():
    """mimic=False (the default): every joint has its own coordinate, as Pinocchio's default reading."""
    model = pin.buildModelFromUrdf(str(CHAIN))
    data = model.createData()
    s = kinlog.synthesize(CHAIN, query="rnea")
    assert s.joints == [model.names[j] for j in range(1, model.njoints)] and not s.mimic_joints
    for i in range(5):
        q, qd, qdd = state(model, i)
        assert_close(s(q=q, qd=qd, qdd=qdd)["tau"], pin.rnea(model, data, q, qd, qdd), what=f"state {i}")


@pytest.mark.parametrize("urdf", [CHAIN, "panda"])
def test_mass_matrix_matches_pinocchio(urdf):
    """M = G^T M_ext G. Pinocchio 4.1's crba on mimic joints is right only on fresh Data (a reused Data
    gives wrong entries from the second call on), so each state gets its own."""
    path = urdf_path(urdf) if isinstance(urdf, str) else urdf
    model = pin.buildModelFromUrdf(str(path), mimic=True)
    s = kinlog.synthesize(path, query="crba", mimic=True)
    for i in range(10):
        q, _qd, _qdd = state(model, i)
        M = pin.crba(model, model.createData(), q)
        M = np.triu(M) + np.triu(M, 1).T
        assert_close(s(q=q)["mass_matrix"], M, what=f"{path.name} state {i}")


@pytest.mark.parametrize("query", ["aba", "hd", "minv", "rnea_derivatives", "frame_velocity_derivatives"])
def test_unsupported_queries_are_refused(query):
    with pytest.raises(QueryError) as e:      # hybrid dynamics with a driver (without one it is refused anyway)
        kinlog.synthesize(CHAIN, query=query, mimic=True, **({"wrenches": ["universe"]} if query == "hd" else {}))
    assert "c, d, z_side" in str(e.value) and query in str(e.value)
    # the queries it does run, as rules/mimic.lp's mimic_solver names them
    assert "kinlog runs com, crba, fak, fpk, fvk, gravity, jacobian, jacobian_dot, nle, rnea (" in str(e.value)


def test_pinocchio_refuses_aba_on_mimic_joints():
    """What kinlog's refusal mirrors (if a later Pinocchio runs aba on mimic joints, this fails)."""
    model = pin.buildModelFromUrdf(str(CHAIN), mimic=True)
    with pytest.raises(Exception, match="does not support Joint Mimic"):
        pin.aba(model, model.createData(), *state(model, 0))


def test_dangling_mimic_is_an_error_under_mimic(tmp_path, capsys):
    p = tmp_path / "dangling.urdf"
    p.write_text(CHAIN.read_text().replace('<mimic joint="b"', '<mimic joint="no_such_joint"'))
    with pytest.raises(ModelError) as e:
        kinlog.synthesize(p, query="rnea", mimic=True)
    assert e.value.file == str(p) and e.value.node_id.endswith("/joint/c"), (e.value.file, e.value.node_id)
    assert "no_such_joint" in e.value.message
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(p), "--query", "rnea", "--mimic", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no_such_joint" in err and str(p) in err and not out.exists()
    with pytest.warns(KinlogWarning, match="no_such_joint"):      # the default reading: a warning
        kinlog.synthesize(p, query="rnea")


def test_mimic_of_a_mimic_is_an_error(tmp_path):
    p = tmp_path / "chained.urdf"
    p.write_text(CHAIN.read_text().replace('<mimic joint="g"', '<mimic joint="c"'))
    with pytest.raises(ModelError, match="mimic joint itself"):
        kinlog.synthesize(p, query="rnea", mimic=True)


@pytest.mark.parametrize("query", ["rnea", "crba"])
def test_proofs_verify(tmp_path, query):
    out = tmp_path / "out"
    assert main(["--quiet", "synth", str(CHAIN), "--query", query, "--mimic", "--proofs", "--no-compile",
                 "--out", str(out)]) == 0
    assert main(["--quiet", "check-proofs", str(out / "proofs"), "--rules", str(RULES)]) == 0


def test_jsonld_mimic_coupled_without_leader_is_refused(tmp_path):
    """The JSON-LD says the coupling itself (kl:mimic-coupled, kl:mimics, kl:mimic-multiplier); SHACL
    refuses a coupled joint that names no leader, naming the file and the joint's @id."""
    import json
    assert main(["--quiet", "import-urdf", str(CHAIN), "--out", str(tmp_path / "m"), "--mimic"]) == 0
    model = tmp_path / "m" / "mimic_chain.jsonld"
    doc = json.loads(model.read_text())
    joint = next(n for n in doc["@graph"] if n["@id"] == "rob:joint/c")
    assert joint["mimic-coupled"] is True and joint["mimics"] == "rob:joint/b"
    del joint["mimics"]
    model.write_text(json.dumps(doc))
    with pytest.raises(ModelError, match="mimic-coupled") as e:
        kinlog.synthesize([model], query=str(tmp_path / "m" / "queries" / "mimic_chain-rnea.jsonld"))
    assert e.value.file == str(model) and e.value.node_id.endswith("/joint/c")


def test_torque_of_a_follower_is_refused():
    probe = kinlog.synthesize(CHAIN, query="rnea", mimic=True)
    base = probe.joint_iris[0].rsplit("joint/", 1)[0]
    with pytest.raises(ModelError, match="torque of a mimic joint") as e:
        kinlog.synthesize(CHAIN, query="rnea", mimic=True, outputs=[("torque", f"{base}joint/c")])
    assert e.value.node_id.endswith("/joint/c") and "joint b's" in e.value.message
    assert str(e.value).startswith(f"{CHAIN}: joint c: ")        # the URDF and its joint, not their IRIs
    s = kinlog.synthesize(CHAIN, query="rnea", mimic=True, outputs=[("torque", f"{base}joint/b")])
    assert s.outputs["tau"]["joints"] == ["b"]
    model = pin.buildModelFromUrdf(str(CHAIN), mimic=True)      # b's torque includes its follower c's
    q, qd, qdd = state(model, 7)
    assert_close(s(q=q, qd=qd, qdd=qdd)["tau"], pin.rnea(model, model.createData(), q, qd, qdd)[1:2])
