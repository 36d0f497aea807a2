"""Bounded fuzzing: mutated models never crash kinlog, random trees match Pinocchio.

(a) Mutations of the Gen3 model (drop a node, drop a property, duplicate a node with a changed value,
    retype a value: number->string, IRI->literal, list->scalar, scalar->list): kinlog either synthesizes a
    solver that compiles, or raises KinlogError (not BuildError, which is a kinlog bug) with a one-line
    message -- never another exception, never a hang.
(b) Random kinematic trees of 1-60 joints (revolute, continuous, prismatic, fixed; principal and general
    axes; random inertias, some links massless) written as URDF and imported: the synthesized RNEA and FPK
    match Pinocchio built from the same URDF (1e-9). With extra loop-closing joints added to the imported
    JSON-LD, kinlog either synthesizes (the loop joints become back/cross edges; when the spanning tree is
    the URDF's, the solver must still match Pinocchio) or gives a one-line KinlogError.

Every example runs in a forked child with a timeout (a hang in clingo's C code would not see a Python
alarm), so a hang is a failure and a crash cannot take pytest down. About 30 examples: ~1-2 minutes.
"""
import copy
import json
import os
import pickle
import select
import shutil
import signal
import time
import traceback
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st

import kinlog
from conftest import GEN3, QUERIES, assert_close, pin_config, q_order
from kinlog import pipeline
from kinlog.base.errors import BuildError, KinlogError

# No shrinking: one example costs seconds (SHACL, clingo, gcc), and shrinking a failure took > 5 minutes.
# The failing example is printed as generated (and its mutations / URDF seed are in the message).
SETTINGS = dict(deadline=None, database=None, suppress_health_check=list(HealthCheck), print_blob=True,
                phases=[Phase.explicit, Phase.generate])


pytestmark = pytest.mark.usefixtures("private_cache")


def in_child(fn, *args, timeout=90):
    """Run fn(*args) in a forked child; returns ("ok", value) | ("kinlog", type, message) | ("other", type, tb).
    A child that does not answer within `timeout` seconds is killed and reported as a hang."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:   # child
        os.close(r)
        try:
            try:
                res = ("ok", fn(*args))
            except KinlogError as e:
                res = ("kinlog", type(e).__name__, str(e))
            except BaseException as e:   # noqa: BLE001 -- exactly what we are looking for
                res = ("other", type(e).__name__, traceback.format_exc())
            try:
                data = pickle.dumps(res)
            except Exception:
                data = pickle.dumps(("other", "PickleError", repr(res)))
            with os.fdopen(w, "wb") as f:
                f.write(data)
        finally:
            os._exit(0)
    os.close(w)
    chunks, deadline = [], time.monotonic() + timeout
    try:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                os.kill(pid, signal.SIGKILL)
                raise AssertionError(f"kinlog did not finish within {timeout} s (hang)")
            ready, _, _ = select.select([r], [], [], left)
            if ready:
                b = os.read(r, 1 << 20)
                if not b:
                    break
                chunks.append(b)
    finally:
        os.close(r)
        _, status = os.waitpid(pid, 0)
    if not chunks:
        raise AssertionError(f"the child died without an answer (wait status {status}): a crash in native code")
    return pickle.loads(b"".join(chunks))


def check_outcome(res, what):
    if res[0] == "other":
        raise AssertionError(f"{what}: {res[1]} is not a KinlogError:\n{res[2]}")
    if res[0] == "kinlog":
        _, kind, msg = res
        assert kind != BuildError.__name__, f"{what}: generated C does not compile (a kinlog bug):\n{msg}"
        assert msg.strip() and "\n" not in msg and "Traceback" not in msg, f"{what}: not one clear line: {msg!r}"
        problem = msg.rsplit(">: ", 1)[-1]
        assert " " in problem.strip(), f"{what}: the problem is a bare code, not a message: {msg!r}"
    return res


# -- (a) mutations of the Gen3 model ----------------------------------------------------------------------

MODEL_FILES = sorted(p.name for p in GEN3.glob("*.jsonld"))
KINDS = ["drop_node", "drop_prop", "dup_changed", "retype"]


def _changed(value, ids, k):
    """A different value of the same shape."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, (int, float)):
        return [value + 1.0, -value - 0.5, value * 10.0, 0.0][k % 4]
    if isinstance(value, str):
        others = [i for i in ids if i != value]
        return others[k % len(others)] if others else value + "-x"
    if isinstance(value, list):
        return list(reversed(value)) if k % 2 and len(value) > 1 else value[:-1]
    return value


def _retyped(value, k):
    if isinstance(value, list):
        return value[0] if value else 0.0                    # list -> scalar
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return str(value) if k % 2 else {"@value": str(value)}   # number -> string
    if isinstance(value, str):
        return {"@value": value} if k % 2 else [value, value]   # IRI -> literal
    return [value]


def mutate(docs, muts):
    """docs: {file: JSON}; muts: [(kind, a, b, c)]; returns a description of what was done."""
    names = sorted(docs)
    ids = sorted({n["@id"] for d in docs.values() for n in d["@graph"] if "@id" in n})
    done = []
    for kind, a, b, c in muts:
        f = names[a % len(names)]
        graph = docs[f]["@graph"]
        if not graph:
            continue
        i = b % len(graph)
        node = graph[i]
        props = sorted(k for k in node if k != "@id")
        if kind == "drop_node":
            del graph[i]
            done.append(f"{f}: drop {node.get('@id')}")
            continue
        if not props:
            continue
        p = props[c % len(props)]
        if kind == "drop_prop":
            node.pop(p)
            done.append(f"{f}: {node['@id']} drop {p}")
        elif kind == "dup_changed":
            dup = {"@id": node["@id"], p: _changed(node[p], ids, c)}
            target = names[(a + c) % len(names)] if c % 3 == 0 else f   # sometimes in another file
            docs[target]["@graph"].append(dup)
            done.append(f"{target}: duplicate {node['@id']} with {p}={dup[p]!r}")
        else:
            node[p] = _retyped(node[p], c)
            done.append(f"{f}: {node['@id']} {p} -> {node[p]!r}")
    return done


def _synthesize_mutated(d, query):
    syn = pipeline.synthesize(sorted(d.glob("*.jsonld")), QUERIES / f"{query}.jsonld")
    out = pipeline.write_outputs(syn, d / "out")   # compile: a solver that does not build is a bug
    return out.name


mutation = st.tuples(st.sampled_from(KINDS), st.integers(0, 10 ** 6), st.integers(0, 10 ** 6), st.integers(0, 10 ** 6))


@settings(max_examples=10, **SETTINGS)
@given(muts=st.lists(mutation, min_size=1, max_size=3), query=st.sampled_from(["fpk", "rnea"]))
@example(muts=[("retype", 3, 1, 0)], query="rnea")
@example(muts=[("dup_changed", 1, 1, 3)], query="rnea")
def test_mutated_models_fail_cleanly(muts, query, tmp_path_factory):
    d = tmp_path_factory.mktemp("mut")
    docs = {f: json.loads((GEN3 / f).read_text()) for f in MODEL_FILES}
    done = mutate(docs, muts)
    for f, doc in docs.items():
        (d / f).write_text(json.dumps(doc, indent=1))
    check_outcome(in_child(_synthesize_mutated, d, query, timeout=90), f"mutations {done}")


# -- (b) random kinematic graphs --------------------------------------------------------------------------

def _f(v):
    return repr(float(v))


def random_urdf(n, seed, name="fuzz"):
    """A random tree of n joints over links l0..ln (l0 the root)."""
    r = np.random.default_rng(seed)

    def vec(v):
        return " ".join(_f(x) for x in v)

    def inertial():
        if r.random() < 0.15:
            return ""   # massless link
        m = r.uniform(0.1, 5.0)
        a = r.uniform(0.01, 0.3, 3)   # principal moments of a mass distribution: triangle inequality holds
        Q, _ = np.linalg.qr(r.normal(size=(3, 3)))
        I = Q @ np.diag([a[1] + a[2], a[0] + a[2], a[0] + a[1]]) * m @ Q.T
        return (f'<inertial><origin xyz="{vec(r.uniform(-0.2, 0.2, 3))}" rpy="{vec(r.uniform(-np.pi, np.pi, 3))}"/>'
                f'<mass value="{_f(m)}"/><inertia ixx="{_f(I[0, 0])}" ixy="{_f(I[0, 1])}" ixz="{_f(I[0, 2])}" '
                f'iyy="{_f(I[1, 1])}" iyz="{_f(I[1, 2])}" izz="{_f(I[2, 2])}"/></inertial>')

    out = [f'<robot name="{name}">']
    out += [f'<link name="l{i}">{inertial()}</link>' for i in range(n + 1)]
    for i in range(1, n + 1):
        parent = int(r.integers(0, i))
        kind = str(r.choice(["revolute", "revolute", "continuous", "prismatic", "fixed"]))
        if r.random() < 0.5:
            axis = np.eye(3)[r.integers(0, 3)] * (1.0 if r.random() < 0.8 else -1.0)
        else:
            axis = r.normal(size=3)
            axis /= np.linalg.norm(axis)
        limit = '<limit lower="-3" upper="3" effort="10" velocity="5"/>' if kind in ("revolute", "prismatic") else ""
        out.append(f'<joint name="j{i}" type="{kind}"><parent link="l{parent}"/><child link="l{i}"/>'
                   f'<origin xyz="{vec(r.uniform(-0.5, 0.5, 3))}" rpy="{vec(r.uniform(-np.pi, np.pi, 3))}"/>'
                   f'<axis xyz="{vec(axis)}"/>{limit}</joint>')
    out.append("</robot>")
    return "\n".join(out) + "\n"



def _perm(model, solver):
    names = [model.names[j] for j in range(1, model.njoints)]
    assert sorted(solver.joints) == sorted(names), f"joints {solver.joints} != Pinocchio's {names}"
    return np.array([solver.joints.index(n) for n in names], dtype=int)


def _frame_iri(term):
    return term.split('"')[1] if '"' in term else term


def compare_with_pinocchio(urdf, rnea, fpk, samples=5, seed=0):
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    for s in (rnea, fpk):
        if model.nv:
            perm, qperm = _perm(model, s), q_order(model, s)
        else:
            assert s.joints == []
    r = np.random.default_rng(seed)
    poses = {}
    for name, o in fpk.outputs.items():
        term = fpk.ir["variables"][name]["term"]
        iri = _frame_iri(term)
        if o["quantity"] == "pose" and iri.endswith("/root"):
            poses[name] = iri.rsplit("/", 2)[-2]   # .../link/<L>/root -> L
    for _ in range(samples):
        # Pinocchio's q (continuous joints: cos, sin), in kinlog's arrays by joint name
        q = pin_config(model, r.uniform(-np.pi, np.pi, model.nv)) if model.nv else np.zeros(0)
        qd, qdd = r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)
        k = [np.empty_like(x) for x in (q, qd, qdd)]
        if model.nv:
            for dst, src, p in zip(k, (q, qd, qdd), (qperm, perm, perm)):
                dst[p] = src
        tau = pin.rnea(model, data, q, qd, qdd) if model.nv else np.zeros(0)
        out = rnea(q=k[0], qd=k[1], qdd=k[2])["tau"] if model.nv else np.zeros(0)
        assert_close(out[perm] if model.nv else out, tau, rtol=1e-9, atol=1e-9, what="RNEA vs Pinocchio")
        pin.framesForwardKinematics(model, data, q)
        res = fpk(q=k[0]) if fpk.inputs else fpk()
        for name, link in poses.items():
            M = data.oMf[model.getFrameId(link, pin.FrameType.BODY)]
            assert_close(res[name], M.homogeneous, rtol=1e-9, atol=1e-9, what=f"FPK pose of {link}")
    return len(poses)


def synthesize_both(models, rnea_query, fpk_query):
    """RNEA here and FPK in a forked sibling at the same time (two cores; SHACL and gcc dominate). The
    sibling only fills the solver cache: the second call here loads it, or raises the sibling's error."""
    pid = os.fork()
    if pid == 0:
        try:
            kinlog.synthesize(models, query=fpk_query, robot="fuzz")
        finally:
            os._exit(0)
    try:
        rnea = kinlog.synthesize(models, query=rnea_query, robot="fuzz")
    finally:
        os.waitpid(pid, 0)
    return rnea, kinlog.synthesize(models, query=fpk_query, robot="fuzz")


def _tree_case(urdf, tmp):
    rnea, fpk = synthesize_both(urdf, "rnea", "fpk")
    return compare_with_pinocchio(urdf, rnea, fpk)


@settings(max_examples=4, **SETTINGS)
@given(n=st.integers(1, 60), seed=st.integers(0, 2 ** 32 - 1))
@example(n=1, seed=0)
@example(n=60, seed=1)
def test_random_tree_matches_pinocchio(n, seed, tmp_path_factory):
    d = tmp_path_factory.mktemp("tree")
    urdf = d / "fuzz.urdf"
    urdf.write_text(random_urdf(n, seed))
    res = in_child(_tree_case, urdf, d, timeout=180)
    if res[0] != "ok":
        raise AssertionError(f"random tree n={n} seed={seed} ({urdf}): {res[1]}: {res[2]}")
    # every link but the root has its pose in the FPK output (n links below the root)
    assert res[1] == n, f"FPK gives {res[1]} link poses, the tree has {n} non-root links"


def add_loop_joints(doc, links, loops, seed):
    """Append `loops` loop-closing revolute joints between random pairs of different links."""
    r = np.random.default_rng(seed)
    graph = doc["@graph"]
    bodies = {n["@id"]: n for n in graph if "RigidBody" in (n["@type"] if isinstance(n["@type"], list) else [n["@type"]])}
    added = []
    for k in range(loops):
        a, b = (int(x) for x in r.choice(len(links), 2, replace=False))
        ends = []
        for side, link in (("a", links[a]), ("b", links[b])):
            f = f"rob:loop/{k}/{side}"
            graph += [
                {"@id": f + "/origin", "@type": "Point"},
                {"@id": f + "/vector-z", "@type": ["Vector", "BoundVector", "UnitLength"], "start": f + "/origin"},
                {"@id": f, "@type": "Frame", "origin": f + "/origin", "vector-z": f + "/vector-z"},
                {"@id": f + "/pose", "@type": "Pose", "of": f, "with-respect-to": f"rob:link/{link}/root"},
                {"@id": f + "/pose-coord", "@type": ["PoseCoordinate", "DirectionCosineXYZ", "VectorXYZ"],
                 "of-pose": f + "/pose", "as-seen-by": f"rob:link/{link}/root",
                 "direction-cosine-x": [1.0, 0.0, 0.0], "direction-cosine-y": [0.0, 1.0, 0.0],
                 "direction-cosine-z": [0.0, 0.0, 1.0],
                 "x": float(r.uniform(-0.3, 0.3)), "y": float(r.uniform(-0.3, 0.3)), "z": float(r.uniform(-0.3, 0.3))},
            ]
            bodies[f"rob:link/{link}"]["simplices"] += [f, f + "/origin", f + "/vector-z"]
            ends.append(f)
        j = f"rob:loop/{k}"
        graph += [
            {"@id": j, "@type": ["Joint", "RevoluteJoint"], "between-attachments": ends,
             "common-axis": j + "/axis", "origin-offset": j + "/offset"},
            {"@id": j + "/axis", "@type": "LineCollinearity", "lines": [ends[0] + "/vector-z", ends[1] + "/vector-z"]},
            {"@id": j + "/offset", "@type": "Position", "of": ends[1] + "/origin", "with-respect-to": ends[0] + "/origin"},
        ]
        added.append((links[a], links[b]))
    return added


def _loop_case(urdf, d, loops, seed):
    from kinlog.translator.urdf import import_urdf
    files = import_urdf(urdf, d / "model")
    robot = next(f for f in files if "queries" not in f.parts)
    doc = json.loads(robot.read_text())
    links = sorted({n["@id"].split("/")[1] for n in doc["@graph"] if n["@id"].startswith("rob:link/")})
    added = add_loop_joints(doc, links, loops, seed)
    robot.write_text(json.dumps(doc, indent=1))
    qdir = d / "model" / "queries"
    rnea, fpk = synthesize_both([robot], next(qdir.glob("*-rnea.jsonld")), next(qdir.glob("*-fpk.jsonld")))
    loop_iris = {f"loop/{k}" for k in range(loops)}
    in_tree = [j for j in rnea.joint_iris if any(j.endswith(x) for x in loop_iris)]
    model = pin.buildModelFromUrdf(str(urdf))
    urdf_joints = sorted(model.names[j] for j in range(1, model.njoints))
    if not in_tree and sorted(rnea.joints) == urdf_joints:
        compare_with_pinocchio(urdf, rnea, fpk)   # the loops were left out of the URDF's own tree
        return ("matched", added)
    # another spanning tree: the solver must at least be sane
    r = np.random.default_rng(seed)
    nj = len(rnea.joints)
    tau = rnea(q=r.uniform(-1, 1, nj), qd=r.uniform(-1, 1, nj), qdd=r.uniform(-1, 1, nj))["tau"]
    assert np.all(np.isfinite(tau)) and nj <= len(urdf_joints) + loops
    return ("other-tree", added)


@settings(max_examples=3, **SETTINGS)
@given(n=st.integers(2, 40), loops=st.integers(1, 3), seed=st.integers(0, 2 ** 32 - 1))
@example(n=3, loops=1, seed=7)
@example(n=12, loops=3, seed=2)   # FPK: K_axis_loop_check_j10 defined twice and unused -> BuildError (codegen)
def test_random_graph_with_loops(n, loops, seed, tmp_path_factory):
    d = tmp_path_factory.mktemp("loop")
    urdf = d / "fuzz.urdf"
    urdf.write_text(random_urdf(n, seed))
    res = check_outcome(in_child(_loop_case, urdf, d, loops, seed, timeout=180),
                        f"random graph n={n} loops={loops} seed={seed}")
    assert res[0] in ("ok", "kinlog")
