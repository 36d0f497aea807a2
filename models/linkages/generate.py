#!/usr/bin/env python3
"""Generate the planar closed-chain models: a four-bar linkage and a five-bar parallel manipulator.

Both lie in the x-y plane of their ground frame with revolute joints about z; gravity acts along -y.
Each link is a bar: a root frame at one joint, a frame at the other joint at (length, 0, 0), and a
uniform-rod inertia about its centre. The loop-closing joint is an ordinary joint in the model: the
traversal cuts the loop at a joint and classifies it as a back or cross edge.

Run `python models/linkages/generate.py`; the output is deterministic.
"""
import json
import os

CTX = "https://w3id.org/kinlog/metamodels/"
POINT = ["3D", "Euclidean", "Point"]
VECTOR = ["3D", "Euclidean", "Vector", "BoundVector", "UnitLength"]
FRAME = ["3D", "Frame", "Orthonormal", "RightHanded"]
GRAVITY = [0.0, 9.81, 0.0]          # base acceleration: gravity along -y

# name: (ground frames {frame: x}, links [(name, length, mass)], joints [(joint, of, wrt)])
MECHANISMS = {
    "fourbar": {
        "ground": {"a": 0.0, "d": 0.8},
        "links": [("crank", 0.3, 0.5), ("coupler", 0.9, 1.2), ("rocker", 0.6, 0.8)],
        # jd walks from the rocker to the ground, closing the loop ground-crank-coupler-rocker-ground
        "joints": [("ja", "crank-root", "ground-a"), ("jb", "coupler-root", "crank-tip"),
                   ("jc", "rocker-root", "coupler-tip"), ("jd", "ground-d", "rocker-tip")],
    },
    "fivebar": {
        "ground": {"a": 0.0, "e": 0.5},
        "links": [("left-proximal", 0.4, 0.6), ("left-distal", 0.6, 0.7),
                  ("right-proximal", 0.4, 0.6), ("right-distal", 0.6, 0.7)],
        "joints": [("ja", "left-proximal-root", "ground-a"), ("jb", "left-distal-root", "left-proximal-tip"),
                   ("je", "right-proximal-root", "ground-e"), ("jd", "right-distal-root", "right-proximal-tip"),
                   ("jc", "right-distal-tip", "left-distal-tip")],
    },
}


def model(name, spec):
    base = f"https://w3id.org/kinlog/robots/linkages/{name}/"
    geo, kin, dyn = [], [], []

    def frame(f, body_frames):
        geo.append({"@id": f"rob:{f}-origin", "@type": POINT})
        geo.append({"@id": f"rob:{f}-vector-z", "@type": VECTOR, "start": f"rob:{f}-origin"})
        geo.append({"@id": f"rob:{f}", "@type": FRAME, "origin": f"rob:{f}-origin", "vector-z": f"rob:{f}-vector-z"})
        body_frames += [f"rob:{f}-origin", f"rob:{f}-vector-z", f"rob:{f}"]

    def pose(of, wrt, x):
        geo.append({"@id": f"rob:pose-{of}-wrt-{wrt}", "@type": "Pose", "of": f"rob:{of}", "with-respect-to": f"rob:{wrt}"})
        geo.append({"@id": f"rob:pose-coord-{of}-wrt-{wrt}",
                    "@type": ["PoseReference", "PoseCoordinate", "DirectionCosineXYZ", "VectorXYZ"],
                    "of-pose": f"rob:pose-{of}-wrt-{wrt}", "as-seen-by": f"rob:{wrt}",
                    "direction-cosine-x": [1.0, 0.0, 0.0], "direction-cosine-y": [0.0, 1.0, 0.0],
                    "direction-cosine-z": [0.0, 0.0, 1.0], "x": x, "y": 0.0, "z": 0.0})

    members = []
    frame("ground-root", members)
    for f, x in sorted(spec["ground"].items()):
        frame(f"ground-{f}", members)
        pose(f"ground-{f}", "ground-root", x)
    geo.append({"@id": "rob:ground", "@type": ["SimplicialComplex", "RigidBody"], "simplices": members})
    for link, length, mass in spec["links"]:
        members = []
        frame(f"{link}-root", members)
        frame(f"{link}-tip", members)
        pose(f"{link}-tip", f"{link}-root", length)
        geo.append({"@id": f"rob:{link}-com", "@type": POINT})
        members.append(f"rob:{link}-com")
        geo.append({"@id": f"rob:position-{link}-com", "@type": "Position", "of": f"rob:{link}-com",
                    "with-respect-to": f"rob:{link}-root-origin"})
        geo.append({"@id": f"rob:position-coord-{link}-com", "@type": ["PositionReference", "PositionCoordinate", "VectorXYZ"],
                    "of-position": f"rob:position-{link}-com", "as-seen-by": f"rob:{link}-root",
                    "x": length / 2, "y": 0.0, "z": 0.0})
        geo.append({"@id": f"rob:{link}", "@type": ["SimplicialComplex", "RigidBody"], "simplices": members})
        i_rod = mass * length ** 2 / 12.0          # slender rod about its centre; a small radius for x
        i_axial = mass * 0.02 ** 2 / 2.0
        dyn.append({"@id": f"rob:{link}-rbi", "@type": "RigidBodyInertia", "of-body": f"rob:{link}",
                    "about": f"rob:{link}-com"})
        dyn.append({"@id": f"rob:{link}-rbi-coord",
                    "@type": ["InertiaReference", "RigidBodyInertiaCoordinate", "MassScalar",
                              "FirstMomentOfMassVectorXYZ", "MomentOfInertiaXYZ", "ProductOfInertiaXYZ"],
                    "of-inertia": f"rob:{link}-rbi", "as-seen-by": f"rob:{link}-root", "mass": mass,
                    "first-moment-of-mass": [0.0, 0.0, 0.0], "ixx": i_axial, "iyy": i_rod + i_axial / 2,
                    "izz": i_rod + i_axial / 2, "ixy": 0.0, "ixz": 0.0, "iyz": 0.0})
    for j, of, wrt in spec["joints"]:
        kin.append({"@id": f"rob:{j}", "@type": ["Joint", "RevoluteJoint"], "between-attachments": [f"rob:{wrt}", f"rob:{of}"],
                    "common-axis": f"rob:{j}-common-axis", "origin-offset": f"rob:{j}-offset"})
        kin.append({"@id": f"rob:{j}-offset", "@type": "Position", "of": f"rob:{of}-origin",
                    "with-respect-to": f"rob:{wrt}-origin"})
        kin.append({"@id": f"rob:{j}-common-axis", "@type": "LineCollinearity",
                    "lines": [f"rob:{wrt}-vector-z", f"rob:{of}-vector-z"]})
    geo.append({"@id": "rob:gravity", "@type": ["AccelerationReference", "AccelerationTwistCoordinate",
                                                  "AngularAccelerationVectorXYZ", "LinearAccelerationVectorXYZ"],
                "as-seen-by": "rob:ground-root", "angular-acceleration": [0.0, 0.0, 0.0], "linear-acceleration": GRAVITY})

    def doc(ctx, gid, graph):
        return {"@context": [CTX + c for c in ctx] + [{"rob": base}], "@id": f"rob:{gid}", "@graph": graph}
    qctx = [CTX + "query.jsonld", {"rob": base, "q": f"https://w3id.org/kinlog/queries/{name}/"}]
    queries = {
        "fpk": {"@context": qctx, "@graph": [{"@id": "q:fpk", "@type": "Query", "solver": "FPK", "root": "rob:ground-root"}]},
        "fd": {"@context": qctx, "@graph": [{"@id": "q:fd", "@type": "Query", "solver": "ABA", "root": "rob:ground-root",
                                              "base-acceleration": "rob:gravity"}]},
    }
    return {"geometry.jsonld": doc(["geometry.jsonld"], "geometry", geo),
            "kin-chain.jsonld": doc(["geometry.jsonld", "kinematic-chain.jsonld"], "kin-chain", kin),
            "dynamics.jsonld": doc(["dynamics.jsonld"], "dynamics", dyn),
            **{f"queries/{k}.jsonld": v for k, v in queries.items()}}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for name, spec in MECHANISMS.items():
        for rel, d in model(name, spec).items():
            path = os.path.join(here, "..", name, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                json.dump(d, f, indent=1)
                f.write("\n")


if __name__ == "__main__":
    main()
