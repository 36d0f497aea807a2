"""A floating base for any model: a world frame and a free-flyer joint from it to the model's root frame.

    floating_base(root_frame, root_origin, path) -> Path

writes one JSON-LD file (kinlog vocabulary) that, loaded beside the robot's model files, puts a
kl:FreeFlyerJoint between a new world frame and the robot's root frame (the URDF root link's frame):

  <root>/floating-base/world           the world frame (the query's root), on the massless body
  <root>/floating-base/world-body      (a geom:RigidBody), origin <root>/floating-base/world/origin
  <root>/floating-base/root_joint      the free flyer, named as Pinocchio names the joint it adds
                                       (pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()))
  <root>/floating-base/root_joint/offset   its origin offset: the root frame's origin (root_origin)
                                       w.r.t. the world's

At the identity configuration (q = [0, 0, 0, 0, 0, 0, 1]) the root frame coincides with the world frame.
"""
import json
from pathlib import Path

CTX = "https://w3id.org/kinlog/metamodels/"


def world_frame(root_frame):
    return f"{root_frame}/floating-base/world"


def floating_base_doc(root_frame, root_origin):
    base = f"{root_frame}/floating-base"
    world, joint = world_frame(root_frame), f"{base}/root_joint"
    graph = [
        {"@id": world + "/origin", "@type": "Point"},
        {"@id": world, "@type": "Frame", "origin": world + "/origin"},
        {"@id": base + "/world-body", "@type": ["SimplicialComplex", "RigidBody"],
         "simplices": [world, world + "/origin"]},
        {"@id": joint, "@type": ["Joint", "FreeFlyerJoint"], "between-attachments": [world, root_frame],
         "origin-offset": joint + "/offset"},
        {"@id": joint + "/offset", "@type": "Position", "of": root_origin,
         "with-respect-to": world + "/origin"},
    ]
    return {"@context": [CTX + "geometry.jsonld", CTX + "kinematic-chain.jsonld"],
            "@id": base + "/model", "@graph": graph}


def floating_base(root_frame, root_origin, path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(floating_base_doc(root_frame, root_origin), indent=1, sort_keys=True) + "\n")
    return path
