"""The inertia policy: a translator stage of its own, on the fact base (after SHACL, before the rules).

Two classes of problem, checked with numpy on each rigid-body inertia coordinate (a passed check is
remembered, see _entry):

  impossible   (always a ModelError naming the file, the coordinate's @id and the problem)
               a non-finite entry, principal moments beyond a double, a negative mass, a first moment
               of mass without mass.
  non-physical or degenerate
               a negative principal moment (an eigenvalue of the rotational inertia below -tol),
               principal moments violating the triangle inequality, a semi-definite rotational
               inertia (a zero principal moment: point masses, rods, placeholders), and rotational
               inertia without mass. Accepted by default, as Pinocchio accepts them and published
               robot descriptions contain them, with ONE KinlogWarning per inertia naming the file,
               the @id, the problems and the principal moments; strict mode (API strict_inertia=True,
               CLI --strict-inertia) refuses them as a ModelError.

An all-zero inertia (mass 0, no rotational inertia) contributes nothing and is not reported.
Tolerances are relative to the largest principal moment (TOL): rounding in a published URDF (a
leading minor of -3e-15) counts as semi-definite, not as indefinite.
"""
import hashlib
import json
import math
import warnings
from pathlib import Path

from kinlog.base.errors import KinlogWarning, ModelError
from kinlog.translator.tables import Fact

TOL = 1e-12          # relative to the largest |principal moment|


def _problems(n):
    """(impossible problems, non-physical problems, principal moments) of one coordinate's numbers."""
    keys = ("mass", "ixx", "iyy", "izz", "ixy", "ixz", "iyz")
    bad = [k for k in keys if not math.isfinite(n[k])] + [f"h[{i}]" for i, x in enumerate(n["h"])
                                                           if not math.isfinite(x)]
    if bad:
        return [f"non-finite entries ({', '.join(bad)})"], [], None
    impossible, odd = [], []
    m = n["mass"]
    if m < 0:
        impossible.append(f"mass {m!r} kg is negative")
    if m == 0 and any(n["h"]):
        impossible.append(f"first moment of mass {n['h']} without mass")
    import numpy as np            # not imported by a synthesis whose check is remembered (see check)
    I = np.array([[n["ixx"], n["ixy"], n["ixz"]], [n["ixy"], n["iyy"], n["iyz"]], [n["ixz"], n["iyz"], n["izz"]]])
    with np.errstate(all="ignore"):
        lam = np.linalg.eigvalsh(I)              # ascending
    if not np.all(np.isfinite(lam)):             # finite entries whose principal moments are beyond a double
        return [f"principal moments overflow a double ({', '.join(repr(float(x)) for x in lam)}): the entries "
                "are too large to fold into the solver's constants"], [], None
    scale = float(np.max(np.abs(lam)))
    if impossible or (m == 0 and scale == 0.0):
        return impossible, [], lam
    tol = TOL * scale
    if scale == 0.0:
        odd.append("point mass (zero rotational inertia: positive semi-definite)")
    elif lam[0] < -tol:
        odd.append(f"rotational inertia not positive semi-definite (principal moment {lam[0]:.6g}, "
                   f"{abs(lam[0]) / scale:.2%} of the largest)")
    elif lam[0] <= tol:
        odd.append("rotational inertia only positive semi-definite (a zero principal moment)")
    if scale > 0.0 and lam[2] > lam[0] + lam[1] + tol:
        odd.append(f"principal moments violate the triangle inequality ({lam[2]:.6g} > {lam[0]:.6g} + {lam[1]:.6g})")
    if m == 0 and scale > 0.0:
        odd.append("rotational inertia without mass (mass 0)")
    return impossible, odd, lam


def _moments(lam):
    return "principal moments [" + ", ".join(f"{x:.6g}" for x in lam) + "] kg m^2"


def check(facts, strict=False, origins=None):
    """Apply the policy to every inertia coordinate of the fact base. Raises ModelError for the
    impossible class (and, when strict, the non-physical class); issues one KinlogWarning per accepted
    non-physical inertia and returns their messages (sorted by @id), for interface.json and proofs.
    origins: {JSON-LD file: the file it was imported from} so that messages name the user's file."""
    rows = []
    for c, i, seen in facts.table("inertia_coord"):
        n = facts.numbers.get(c)
        if n is None:
            continue
        src = facts.facts.get(Fact("inertia_coord", (c, i, seen)))
        file = src.file if src is not None else None
        if file is not None and origins and file in origins:
            file = origins[file]        # the user's description, not the imported JSON-LD
        rows.append((c, file, n))
    entry = _entry(rows, strict)
    from kinlog.base import seal
    try:
        accepted = json.loads(seal.read(entry) or b"null")
        if not (isinstance(accepted, list) and all(isinstance(a, str) for a in accepted)):
            raise ValueError
    except ValueError:
        accepted = _check(rows, strict)
        seal.write(entry, json.dumps(accepted))
    for message in accepted:
        warnings.warn(KinlogWarning(message), stacklevel=3)
    return accepted


def _entry(rows, strict):
    """Where a passed check of these inertias is remembered: the policy is a function of their numbers,
    files and @ids, strictness and this module, and a repeated synthesis (a second query on a robot)
    then needs neither the eigenvalues nor numpy's import (0.1-0.2 s). Only checks that passed are
    stored, as the JSON list of the warnings they give."""
    from kinlog.base.paths import cache_dir
    h = hashlib.sha256(b"kinlog-inertia-1\0" + Path(__file__).read_bytes() + f"\0strict={bool(strict)}\0".encode())
    h.update(json.dumps([[c, str(file), n] for c, file, n in rows], sort_keys=True).encode())
    return cache_dir("inertia") / h.hexdigest()


def _check(rows, strict):
    accepted = []
    for c, file, n in rows:
        impossible, odd, lam = _problems(n)
        if impossible:
            raise ModelError(file, c, "impossible inertia: " + "; ".join(impossible))
        if not odd:
            continue
        what = "; ".join(odd) + f"; {_moments(lam)}"
        if strict:
            raise ModelError(file, c, f"non-physical inertia refused (strict inertia): {what}")
        accepted.append(str(ModelError(file, c, f"non-physical inertia accepted: {what} "
                                                 "(strict_inertia=True / --strict-inertia refuses it)")))
    return accepted
