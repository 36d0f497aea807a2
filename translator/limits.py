"""Input size limits, so that a hostile model cannot exhaust memory or time. Each can be overridden by
an environment variable, read per call (tests and users set them)."""
import os

from kinlog.base.errors import ModelError

MAX_FILE_BYTES = 16 * 1024 * 1024
MAX_JOINTS = 20000


def env_limit(name, default, unit):
    raw = os.environ.get(name)
    if raw is None or not raw.strip():
        return default
    try:
        return int(raw)
    except ValueError:
        raise ModelError(None, None, f"{name}='{raw}' is not an integer number of {unit}") from None


def max_file_bytes():
    return env_limit("KINLOG_MAX_FILE_BYTES", MAX_FILE_BYTES, "bytes")


def max_joints():
    return env_limit("KINLOG_MAX_JOINTS", MAX_JOINTS, "joints")


def check_joint_count(loaded):
    """Refuse a model with too many joints right after loading: before SHACL, whose time grows faster
    than the model, and before flattening, so the check holds with or without validation."""
    from rdflib import RDF   # only a cold load has a graph to count in
    from kinlog.translator.vocab import KC
    joints = sorted(set(loaded.triples.subjects(RDF.type, KC.Joint)), key=str)
    limit = max_joints()
    if len(joints) > limit:
        file, _ = loaded.where(joints[0])
        raise ModelError(file, str(joints[0]), f"model has {len(joints)} joints, over the limit of {limit} "
                                               f"joints (KINLOG_MAX_JOINTS)")
