#!/usr/bin/env python3
"""Generate the kinlog Kinova Gen3 7-DoF model (robot.geom/kin-chain/dyn + mounting-upright).

The physical parameters are those of the comp-rob2b Kinova Gen3 model
(github.com/comp-rob2b/robot-models, kinova/gen3/7dof), restated here as a table.
The entity names follow upstream's (link0-root, link0-joint1, joint1, ...), under
the project's own IRI base.  Differences to upstream, all deliberate:
  * every frame that carries a joint axis has `vector-z` on the frame (upstream puts
    it on the vector itself for link5-root and link6-root);
  * every body lists its vectors in `simplices` too;
  * inertias name their body with `of-body` (upstream's `of` is dropped by JSON-LD);
  * the base acceleration is an `AccelerationTwist` relation (upstream's `Acceleration`
    type is undefined) and joint-state placeholders (q, qd, qdd, tau) are left out.

Run `python models/kinova-gen3/generate.py` to rewrite the .jsonld files next to it;
the output is deterministic.
"""
import json
import os
import sys

BASE = "https://w3id.org/kinlog/robots/kinova/gen3/7dof/"
CTX = "https://w3id.org/kinlog/metamodels/"

# Per link i: (pose of link{i}-joint{i+1} w.r.t. link{i}-root: direction cosines
#              x, y, z (columns of R) and the origin [x, y, z]  -- None for the last link,
#              COM position w.r.t. link{i}-root-origin as seen by link{i}-root [x, y, z],
#              [mass, ixx, iyy, izz, ixy, ixz, iyz] about the COM, axes of link{i}-root)
LINKS = [
    (([1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [0.0, 0.0, 0.1564]),
     [-0.000648, -0.000166, 0.084487],
     [1.697, 0.004622, 0.004495, 0.002079, 0.000009, 0.000060, 0.000009]),
    (([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [0.0, 0.0054, -0.1284]),
     [-0.000023, -0.010364, -0.073360],
     [1.377, 0.004570, 0.004831, 0.001409, 0.000001, 0.000002, 0.000448]),
    (([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [0.0, -0.2104, -0.0064]),
     [-0.000044, -0.099580, -0.013278],
     [1.1636, 0.011088, 0.001072, 0.011255, 0.000005, 0.000000, -0.000691]),
    (([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [0.0, 0.0064, -0.2104]),
     [-0.000044, -0.006641, -0.117892],
     [1.1636, 0.010932, 0.011127, 0.001043, 0.000000, -0.000007, 0.000606]),
    (([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [0.0, -0.2084, -0.0064]),
     [-0.000018, -0.075478, -0.015006],
     [0.930, 0.008147, 0.000631, 0.008316, -0.000001, 0.000000, -0.000500]),
    (([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [0.0, 0.0, -0.1059]),
     [0.000001, -0.009432, -0.063883],
     [0.678, 0.001596, 0.001607, 0.000399, 0.000000, 0.000000, 0.000256]),
    (([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [0.0, -0.1059, 0.0]),
     [0.000001, -0.045483, -0.009650],
     [0.678, 0.001641, 0.000410, 0.001641, 0.000000, 0.000000, -0.000278]),
    (None,
     [-0.000281, -0.011402, -0.029798],
     [0.500, 0.000587, 0.000369, 0.000609, 0.000003, 0.000003, 0.000118]),
]
GRAVITY = [0.0, 0.0, 9.81]  # base acceleration (gravity compensation: gravity along -z)

POINT = ["3D", "Euclidean", "Point"]
VECTOR = ["3D", "Euclidean", "Vector", "BoundVector", "UnitLength"]
FRAME = ["3D", "Frame", "Orthonormal", "RightHanded"]


def rob(name):
    return "rob:" + name


def context(*files):
    return [CTX + f for f in files] + [{"rob": BASE}]


def frame(name, axis=None):
    """Nodes of a frame `name` with origin `name-origin` and optionally its z axis."""
    nodes = [{"@id": rob(name + "-origin"), "@type": POINT}]
    f = {"@id": rob(name), "@type": FRAME, "origin": rob(name + "-origin")}
    if axis:
        nodes.append({"@id": rob(f"{name}-vector-{axis}"), "@type": VECTOR,
                      "start": rob(name + "-origin")})
        f[f"vector-{axis}"] = rob(f"{name}-vector-{axis}")
    nodes.append(f)
    return nodes


def pose(of, wrt, cosines, xyz):
    p = f"pose-{of}-wrt-{wrt}"
    return [
        {"@id": rob(p), "@type": "Pose", "of": rob(of), "with-respect-to": rob(wrt),
         "quantity-kind": ["Angle", "Length"]},
        {"@id": rob("pose-coord-" + p[len("pose-"):]),
         "@type": ["PoseReference", "PoseCoordinate", "DirectionCosineXYZ", "VectorXYZ"],
         "of-pose": rob(p), "as-seen-by": rob(wrt), "unit": ["UNITLESS", "M"],
         "direction-cosine-x": list(cosines[0]), "direction-cosine-y": list(cosines[1]),
         "direction-cosine-z": list(cosines[2]), "x": xyz[0], "y": xyz[1], "z": xyz[2]},
    ]


def geometry():
    graph = []
    for i, (jpose, com, _) in enumerate(LINKS):
        link = f"link{i}"
        simplices = []
        nodes = frame(link + "-root", "z" if i > 0 else None)
        nodes.append({"@id": rob(link + "-com"), "@type": POINT})
        if jpose is not None:
            nodes += frame(f"{link}-joint{i + 1}", "z")
        graph += nodes
        simplices = [n["@id"] for n in nodes]
        # COM position
        pos = f"position-{link}-com-wrt-{link}-root-origin"
        graph += [
            {"@id": rob(pos), "@type": "Position", "of": rob(link + "-com"),
             "with-respect-to": rob(link + "-root-origin"), "quantity-kind": "Length"},
            {"@id": rob("position-coord-" + pos[len("position-"):]),
             "@type": ["PositionReference", "PositionCoordinate", "VectorXYZ"],
             "of-position": rob(pos), "as-seen-by": rob(link + "-root"), "unit": "M",
             "x": com[0], "y": com[1], "z": com[2]},
        ]
        if jpose is not None:
            graph += pose(f"{link}-joint{i + 1}", link + "-root", jpose[:3], jpose[3])
        graph.append({"@id": rob(link), "@type": ["SimplicialComplex", "RigidBody"],
                      "simplices": simplices})
    return {"@context": context("geometry.jsonld", "qudt.jsonld"), "@id": rob("geometry"),
            "@graph": graph}


def kin_chain():
    graph = []
    for j in range(1, len(LINKS)):
        parent, child = f"link{j - 1}-joint{j}", f"link{j}-root"
        graph += [
            {"@id": rob(f"joint{j}"), "@type": ["Joint", "RevoluteJoint"],
             "between-attachments": [rob(parent), rob(child)],
             "common-axis": rob(f"joint{j}-common-axis"),
             "origin-offset": rob(f"joint{j}-offset")},
            {"@id": rob(f"joint{j}-offset"), "@type": "Position",
             "of": rob(child + "-origin"), "with-respect-to": rob(parent + "-origin"),
             "quantity-kind": "Length"},
            {"@id": rob(f"joint{j}-common-axis"), "@type": "LineCollinearity",
             "lines": [rob(parent + "-vector-z"), rob(child + "-vector-z")]},
        ]
    chain = {"@id": rob("chain"), "@type": "KinematicChain",
             "joints": [rob(f"joint{j}") for j in range(1, len(LINKS))]}
    return {"@context": context("geometry.jsonld", "kinematic-chain.jsonld", "qudt.jsonld"),
            "@id": rob("kin-chain"), "@graph": [chain] + graph}


def dynamics():
    graph = []
    for i, (_, _, m) in enumerate(LINKS):
        link = f"link{i}"
        graph += [
            {"@id": rob(link + "-rbi-com"), "@type": "RigidBodyInertia",
             "of-body": rob(link), "about": rob(link + "-com"),
             "quantity-kind": ["Mass", "LengthMass", "MomentOfInertia"]},
            {"@id": rob(link + "-rbi-com-coord"),
             "@type": ["InertiaReference", "RigidBodyInertiaCoordinate", "MassScalar",
                       "FirstMomentOfMassVectorXYZ", "MomentOfInertiaXYZ", "ProductOfInertiaXYZ"],
             "of-inertia": rob(link + "-rbi-com"), "as-seen-by": rob(link + "-root"),
             "unit": ["KiloGM", "M-KiloGM", "KiloGM-M2"],
             "mass": m[0], "first-moment-of-mass": [0.0, 0.0, 0.0],
             "ixx": m[1], "iyy": m[2], "izz": m[3], "ixy": m[4], "ixz": m[5], "iyz": m[6]},
        ]
    return {"@context": context("dynamics.jsonld", "qudt.jsonld"), "@id": rob("dynamics"),
            "@graph": graph}


def mounting():
    graph = [
        {"@id": rob("world-origin"), "@type": POINT},
        {"@id": rob("world-frame"), "@type": FRAME, "origin": rob("world-origin")},
        {"@id": rob("world-body"), "@type": ["SimplicialComplex", "RigidBody"],
         "simplices": [rob("world-origin"), rob("world-frame")]},
    ]
    graph += pose("link0-root", "world-frame",
                  ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]), [0.0, 0.0, 0.0])
    graph += [
        {"@id": rob("acceleration-link0-wrt-world-body"), "@type": "AccelerationTwist",
         "of": rob("link0"), "with-respect-to": rob("world-body"),
         "reference-point": rob("link0-root-origin"),
         "quantity-kind": ["AngularAcceleration", "LinearAcceleration"]},
        {"@id": rob("acceleration-twist-coord-link0-wrt-world-body"),
         "@type": ["AccelerationReference", "AccelerationTwistCoordinate",
                   "AngularAccelerationVectorXYZ", "LinearAccelerationVectorXYZ"],
         "of-acceleration": rob("acceleration-link0-wrt-world-body"),
         "as-seen-by": rob("link0-root"), "unit": ["RAD-PER-SEC2", "M-PER-SEC2"],
         "angular-acceleration": [0.0, 0.0, 0.0], "linear-acceleration": list(GRAVITY)},
    ]
    return {"@context": context("geometry.jsonld", "qudt.jsonld"), "@id": rob("mounting"),
            "@graph": graph}


QBASE = "https://w3id.org/kinlog/queries/kinova-gen3/"
ACC = "acceleration-twist-coord-link0-wrt-world-body"


def queries(base=BASE, qbase=QBASE):
    """The gen3 query set; `base` is the robot IRI base (upstream's for tests/data)."""
    def q(name, solver, **extra):
        node = {"@id": "q:" + name, "@type": "Query", "solver": solver, "root": "rob:world-frame"}
        node.update(extra)
        return {"@context": [CTX + "query.jsonld", {"rob": base, "q": qbase}], "@graph": [node]}
    return {
        "fpk": q("fpk", "FPK"),
        "fvk": q("fvk", "FVK"),
        "fak": q("fak", "FAK"),
        "rnea": q("rnea", "RNEA", **{"base-acceleration": "rob:" + ACC}),
        "aba": q("aba", "ABA", **{"base-acceleration": "rob:" + ACC}),
        "fpk-ee": q("fpk-ee", "FPK", **{"pose-of": ["rob:link7-root"]}),
        "crba": q("crba", "CRBA"),
        "jacobian": q("jacobian", "Jacobian", **{"jacobian-of": ["rob:link7-root"], "reference": "World"}),
        "com": q("com", "CenterOfMass"),
        "nle": q("nle", "NonLinearEffects", **{"base-acceleration": "rob:" + ACC}),
        "gravity": q("gravity", "GeneralizedGravity", **{"base-acceleration": "rob:" + ACC}),
    }


def dumps(doc):
    """JSON with one key per line, short scalar lists inline; stable (no reordering)."""
    def enc(v, ind):
        pad, pad1 = " " * ind, " " * (ind + 4)
        if isinstance(v, dict):
            items = [f"{pad1}{json.dumps(k)}: {enc(x, ind + 4)}" for k, x in v.items()]
            return "{\n" + ",\n".join(items) + "\n" + pad + "}"
        if isinstance(v, list):
            if all(not isinstance(x, (dict, list)) for x in v) and len(json.dumps(v)) < 80:
                return "[ " + ", ".join(json.dumps(x) for x in v) + " ]" if v else "[]"
            return "[\n" + ",\n".join(pad1 + enc(x, ind + 4) for x in v) + "\n" + pad + "]"
        return json.dumps(v)
    return enc(doc, 0) + "\n"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    files = {
        "robot.geom.jsonld": geometry(),
        "robot.kin-chain.jsonld": kin_chain(),
        "robot.dyn.jsonld": dynamics(),
        "mounting-upright.geom.jsonld": mounting(),
    }
    for name, doc in files.items():
        with open(os.path.join(here, name), "w") as f:
            f.write(dumps(doc))
    qdir = os.path.join(here, "..", "queries")
    os.makedirs(qdir, exist_ok=True)
    for name, doc in queries().items():
        with open(os.path.join(qdir, name + ".jsonld"), "w") as f:
            f.write(dumps(doc))
    if len(sys.argv) > 1:  # optional: directory for the upstream-IRI query set (tests/data)
        up = "https://comp-rob2b.github.io/robots/kinova/gen3/7dof/"
        for name, doc in queries(up, "https://w3id.org/kinlog/queries/upstream-gen3/").items():
            with open(os.path.join(sys.argv[1], f"upstream-gen3-{name}.jsonld"), "w") as f:
                f.write(dumps(doc))


if __name__ == "__main__":
    main()
