"""Versions of installed Python distributions, for cache keys (translator/cache.py, translator/validate.py)."""
import os
import re
import sys


def installed_version(dist):
    """An installed distribution's version, from its .dist-info directory's name (PEP 376/427: name and
    version), else importlib.metadata's answer ('?' when not installed).

    Why: importlib.metadata imports the email package and reads each METADATA file, ~40 ms of a
    synthesis whose facts are cached; the directory names say the same version."""
    want = re.sub(r"[-_.]+", "_", dist).lower()
    for entry in sys.path:
        try:
            names = os.listdir(entry or ".")
        except OSError:
            continue
        for name in names:
            if name.endswith(".dist-info"):
                stem = name[:-len(".dist-info")]
                base, _, version = stem.rpartition("-")
                if base and re.sub(r"[-_.]+", "_", base).lower() == want:
                    return version
    from importlib import metadata
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "?"
