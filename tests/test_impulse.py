"""The impulse query against Pinocchio's impulseDynamics with RigidConstraintModels (LOCAL, no proximal
damping; dq_after and data.impulse_c), 1e-9 relative: solo12 with a floating base and two and four feet
in 3D contact, solo12 fixed, talos with its soles in 6D contact (fixed and floating), the arms' end
effectors in 6D contact, MJCF models with ball joints (contacts on their bodies: Pinocchio's joint with
the body's placement); the restitution law J dq_after = -r J v; bad contacts refused in the user's terms
(API and CLI)."""
import json
import shutil
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from conftest import ROOT, assert_close, rng, write_tree_urdf
from kinlog.base.errors import KinlogError, QueryError
from kinlog.targets import IMPULSE_CONTACTS, urdf_path
from wb_oracle import Layout, pin_model, synthesize

STATES = 3
FEET = ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")
CASES = {
    "solo12_ff_4": ("solo12_ff", {f: "3d" for f in FEET}),
    "solo12_ff_2": ("solo12_ff", {"FL_FOOT": "3d", "HR_FOOT": "3d"}),
    "solo12": ("solo12", {"HL_FOOT": "3d", "FR_FOOT": "3d"}),
    "talos_ff": ("talos_ff", IMPULSE_CONTACTS["talos"]),
    "talos": ("talos", {"right_sole_link": "6d", "left_sole_link": "3d"}),
    "ur5": ("ur5", IMPULSE_CONTACTS["ur5"]),
    "panda": ("panda", IMPULSE_CONTACTS["panda"]),
    "kinova": ("kinova", IMPULSE_CONTACTS["kinova"]),
    "ball_float": ("ball_float", {"lower": "3d", "tail": "6d"}),
    "ball_chain": ("ball_chain", {"b3": "3d"}),
}
CONTACT = {"3d": pin.ContactType.CONTACT_3D, "6d": pin.ContactType.CONTACT_6D}


def contact_frames(case, path, model, contacts):
    """[(joint id, placement, kind)] of the contacts in Pinocchio's model: a URDF frame's parent joint and
    placement; an MJCF body's joint and the body's origin in it (test_ball_joint._pinocchio's layout)."""
    out = []
    for name, kind in contacts.items():
        if case.startswith("ball"):
            import mujoco
            import test_ball_joint as tb
            m = tb.rigid_body_model(path)
            j = int(m.body_jntadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)])
            out.append((model.getJointId(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)),
                        pin.SE3(np.eye(3), -np.asarray(m.jnt_pos[j], float)), kind))
        else:
            frame = model.frames[model.getFrameId(name)]
            out.append((frame.parentJoint, frame.placement, kind))
    return out


def pinocchio_impulse(model, frames, q, v, r):
    """(dq_after, impulse_c) of pin.impulseDynamics on the contacts, in their order."""
    data = model.createData()
    models = pin.StdVec_RigidConstraintModel([pin.RigidConstraintModel(CONTACT[kind], model, joint, placement)
                                              for joint, placement, kind in frames])
    datas = pin.StdVec_RigidConstraintData([m.createData() for m in models])
    pin.initConstraintDynamics(model, data, models, datas)
    dq = pin.impulseDynamics(model, data, q, v, models, datas, r)
    return dq.copy(), data.impulse_c.copy()


@pytest.fixture(scope="module", params=sorted(CASES))
def robot(request, tmp_path_factory):
    case, contacts = CASES[request.param]
    path, ff, model = pin_model(case, tmp_path_factory)
    s = synthesize(path, ff, "impulse", contacts=contacts)
    return request.param, model, contacts, s, Layout(model, s), contact_frames(case, path, model, contacts)


def test_against_pinocchio(robot):
    case, model, contacts, s, lay, frames = robot
    assert s.inputs == ["q", "qd", "r_coeff"]
    m = sum(3 if k == "3d" else 6 for k in contacts.values())
    assert {n: o["size"] for n, o in s.outputs.items()} == {"dq_after": model.nv, "impulse_c": m}
    r = rng(331)
    for coeff in np.linspace(0.0, 1.0, STATES):
        q, v, _a = lay.state(r)
        dq, imp = pinocchio_impulse(model, frames, lay.q_to_pin(q), lay.v_to_pin(v), coeff)
        out = s(q=q, qd=v, r_coeff=[coeff])
        # 1e-9 relative; entries that vanish (a leg a 6D contact stops, at r = 0) to 1e-10 of the largest of
        # their vector, or of the velocities: both sides' rounding there grows with M's condition (Talos: 5e5)
        assert_close(out["dq_after"], lay.v_from_pin(dq), atol=1e-10 * np.abs(v).max(), what=f"{case} dq_after")
        assert_close(out["impulse_c"], imp, atol=1e-10 * np.abs(imp).max(), what=f"{case} impulse_c")
        assert np.abs(imp).max() > 1e-3


def test_restitution(robot):
    """Each contact's velocity after the impact is -r times the one before (LOCAL Jacobian rows)."""
    case, model, _contacts, s, lay, frames = robot
    data = model.createData()
    q, v, _a = lay.state(rng(332))
    pin.computeJointJacobians(model, data, lay.q_to_pin(q))
    # a contact frame's LOCAL Jacobian from its joint's: the frame's placement in the joint, inverted
    J = np.vstack([(placement.inverse().action @ pin.getJointJacobian(model, data, joint, pin.LOCAL))
                   [:3 if kind == "3d" else 6] for joint, placement, kind in frames])[:, lay.pv]
    out = s(q=q, qd=v, r_coeff=[0.4])
    assert_close(J @ out["dq_after"], -0.4 * (J @ v), atol=1e-10, what=case)
    assert np.all(np.isnan(s(q=q, qd=v, r_coeff=[1.5])["dq_after"]))      # r outside [0, 1]


@pytest.mark.parametrize("contacts,match", [
    ({}, "needs contacts"),
    ({"FL_FOOT": "4d"}, "'3d'.*'6d'"),
    ({"no_such_link": "3d"}, "no_such_link"),
    ({"base_link": "6d"}, "no joint moves"),
])
def test_bad_contacts_refused(contacts, match):
    with pytest.raises(KinlogError, match=match):
        synthesize(urdf_path("solo12"), False, "impulse", contacts=contacts)


def test_contacts_only_for_impulse():
    with pytest.raises(QueryError, match="contacts= is for the impulse query"):
        synthesize(urdf_path("solo12"), False, "crba", contacts={"FL_FOOT": "3d"})


def test_cli(tmp_path):
    """--contact FRAME[:3d|6d]: the solver it writes equals the API's; a bad kind is exit 2, one line."""
    out = tmp_path / "solo"
    r = subprocess.run([sys.executable, "-m", "kinlog", "synth", str(urdf_path("solo12")), "--query", "impulse",
                        "--floating-base", "--contact", "FL_FOOT:3d", "--contact", "HR_FOOT:3d", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    header = next(out.glob("*_impulse.h")).read_text()
    assert "impulse_c" in header and "dq_after" in header and "r_coeff" in header
    bad = subprocess.run([sys.executable, "-m", "kinlog", "synth", str(urdf_path("solo12")), "--query", "impulse",
                          "--contact", "FL_FOOT", "--contact", "FL_FOOT:3d", "--out", str(tmp_path / "bad")],
                         capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and "twice" in bad.stderr and "Traceback" not in bad.stderr
    assert not (tmp_path / "bad").exists()


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    out = tmp_path_factory.mktemp("impulse") / "solo"
    r = subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "synth", str(urdf_path("solo12")), "--query",
                        "impulse", "--floating-base", "--contact", "FL_FOOT:3d", "--contact", "HR_FOOT:3d",
                        "--proofs", "--no-compile", "--policy", "specialize=kernels", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return out / "proofs"


def _check(path):
    return subprocess.run([sys.executable, "-m", "kinlog", "--quiet", "check-proofs", str(path),
                           "--rules", str(ROOT / "rules")], capture_output=True, text=True, cwd=ROOT)


def test_proof_bundle_verifies(bundle):
    """The impulse solver's bundle verifies: its steps unrolled over the DoF tree are printed by proven
    templates from proven statements (rules/impulse_tree.lp), each sum's terms proven too."""
    ir = json.loads((bundle / "ir.json").read_text())
    unrolled = [c for c in ir["closures"].values() if c.get("template") == "tree_statements"]
    assert {c["operator"] for c in unrolled} == {"ltl_factor", "contact_rows", "contact_block", "contact_velocity",
                                                  "contact_back", "contact_after"}
    assert all(c["stmts"] for c in unrolled)
    r = _check(bundle)
    assert r.returncode == 0 and "VERIFIED" in r.stdout, r.stdout + r.stderr


def test_the_unrolled_statements_are_the_c(bundle):
    """Every statement of an unrolled step in the C is one of its proven statements, in their order: the
    lowering prints them through one table from statement form to C text."""
    from kinlog.codegen import tree_solve
    ir = json.loads((bundle / "ir.json").read_text())
    c = ir["closures"]["impulse_factor"]
    forms = [next(iter(st["stmt"])) for st in c["stmts"]]
    assert forms.count("rsqrt") == forms.count("set_d") == 18      # one pivot per DoF of solo12's floating base
    text = tree_solve.statements(c["stmts"], {"in": "M", "out": "L"})
    assert len(text) == len(c["stmts"]) and text[forms.index("rsqrt")].startswith("const double d17_ = 1.0 / sqrt(L[")


def _tampered(bundle, tmp_path, edit):
    b = tmp_path / "bundle"
    shutil.copytree(bundle, b)
    ir = json.loads((b / "ir.json").read_text())
    name = edit(ir)
    (b / "ir.json").write_text(json.dumps(ir))
    return name, _check(b)


def test_an_edited_entry_of_an_unrolled_statement_is_caught(bundle, tmp_path):
    def edit(ir):
        st = ir["closures"]["contact_rows_n0"]["stmts"][0]["stmt"]
        (form, args), = st.items()
        args[0]["e"][1] += 1                # another entry of Y
        return "contact_rows_n0"
    name, r = _tampered(bundle, tmp_path, edit)
    assert r.returncode == 1 and f"closures.{name}: statement 0" in r.stdout, r.stdout


def test_a_dropped_term_of_an_unrolled_sum_is_caught(bundle, tmp_path):
    def edit(ir):
        st = next(s for s in ir["closures"]["impulse_after"]["stmts"] if s["terms"])
        st["terms"].pop()
        return "impulse_after"
    name, r = _tampered(bundle, tmp_path, edit)
    assert r.returncode == 1 and f"closures.{name}: the IR lists" in r.stdout, r.stdout


def test_a_tree_above_128_dof_calls_the_kernels(tmp_path):
    """Above 128 DoF the steps call dyn2b/contact.h's kernels, which walk the DoF tree the rules derive
    (dof_parent/2, the constant dof_tree) at run time: against Pinocchio on a random 140-joint tree."""
    urdf = write_tree_urdf(tmp_path / "tree140.urdf", 140, seed=140)
    model = pin.buildModelFromUrdf(str(urdf))
    def depth(j):
        return 0 if j == 0 else 1 + depth(model.parents[j])
    leaves = sorted(((depth(f.parentJoint), f.name) for f in model.frames if f.type == pin.FrameType.BODY
                     and f.parentJoint > 0 and f.parentJoint not in model.parents[1:]), reverse=True)
    contacts = {leaves[0][1]: "6d", leaves[1][1]: "3d"}       # the deepest leaves: K is positive definite
    s = synthesize(urdf, False, "impulse", contacts=contacts, validate=False)
    ir = s.ir
    assert all("calls" in ir["closures"][n] for n in ("impulse_factor", "impulse_after"))
    parents = [int(x) for x in ir["variables"]["dof_tree"]["init"]]
    lay = Layout(model, s)
    for j in ir["joints"]:          # the DoF tree is Pinocchio's joint tree in kinlog's order
        pj = model.getJointId(j["name"])
        up = model.parents[pj]
        assert parents[j["idx_v"]] == (lay.pv.tolist().index(model.joints[up].idx_v) if up > 0 else -1)
    frames = contact_frames("tree", urdf, model, contacts)
    r = rng(333)
    q, v = r.uniform(-1, 1, model.nv), r.uniform(-1, 1, model.nv)
    dq, imp = pinocchio_impulse(model, frames, lay.q_to_pin(q), lay.v_to_pin(v), 0.5)
    assert np.isfinite(imp).all() and np.abs(imp).max() > 1e-3
    out = s(q=q, qd=v, r_coeff=[0.5])
    assert_close(out["dq_after"], lay.v_from_pin(dq), atol=1e-10 * np.abs(v).max(), what="tree140 dq_after")
    assert_close(out["impulse_c"], imp, atol=1e-10 * np.abs(imp).max(), what="tree140 impulse_c")
