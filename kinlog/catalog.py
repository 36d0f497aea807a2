"""What a user can ask for by name: the named queries, the computational policies and their values
(read from the installed rules, rules/policy_<name>.lp), and the closest valid name to a misspelled
one. Shared by the API's argument checks, `kinlog list` and every subcommand's --help.

Light: no numpy, clingo or rdflib, so that `kinlog --help` stays fast.
"""
from __future__ import annotations

import difflib
import functools
import re
from dataclasses import dataclass
from typing import Iterable

from kinlog.base.paths import RULES

# The named queries (query="rnea", --query rnea), each with what it computes; pipeline.SOLVER_NAMES maps
# the same names to the vocabulary's solvers.
QUERIES = {
    "fpk": "forward position kinematics: the pose of every frame (Pinocchio framesForwardKinematics)",
    "fvk": "forward velocity kinematics: poses and twists",
    "fak": "forward acceleration kinematics: poses, twists and accelerations",
    "rnea": "inverse dynamics tau(q, qd, qdd) (Pinocchio rnea)",
    "aba": "forward dynamics qdd(q, qd, tau) (Pinocchio aba)",
    "hd": "hybrid dynamics: forward dynamics with motion drivers and constraints",
    "rnea_derivatives": "tau and its derivatives dtau/dq, dtau/dqd (Pinocchio computeRNEADerivatives)",
    "aba_derivatives": "qdd, dqdd/dq, dqdd/dqd and M^-1 (Pinocchio computeABADerivatives)",
    "minv": "the inverse joint-space inertia M(q)^-1 (Pinocchio computeMinverse)",
    "crba": "the joint-space inertia M(q) (Pinocchio crba)",
    "jacobian": "frame Jacobians J(q) (Pinocchio getFrameJacobian)",
    "com": "centre of mass, its Jacobian and the total mass (Pinocchio centerOfMass, jacobianCenterOfMass)",
    "nle": "nonlinear effects h(q, qd) = C(q, qd) qd + g(q) (Pinocchio nonLinearEffects)",
    "gravity": "generalized gravity g(q) (Pinocchio computeGeneralizedGravity)",
    "regressor": "joint-torque regressor Y(q, qd, qdd), tau = Y pi (Pinocchio computeJointTorqueRegressor)",
    "centroidal": "centroidal momentum matrix Ag, momentum hg and their rates (Pinocchio ccrba, dccrba)",
    "coriolis": "the Coriolis matrix C(q, qd) (Pinocchio computeCoriolisMatrix)",
    "energy": "kinetic, potential and mechanical energy (Pinocchio computeKineticEnergy, ...)",
    "impulse": "velocity after an impact and the contact impulses (Pinocchio impulseDynamics; contacts=)",
    "jacobian_dot": "frame Jacobians' time derivatives dJ/dt (Pinocchio getFrameJacobianTimeVariation)",
    "frame_velocity_derivatives": "a frame's velocity derivatives (Pinocchio getFrameVelocityDerivatives)",
    "frame_acceleration_derivatives": "a frame's acceleration derivatives (Pinocchio getFrameAccelerationDerivatives)",
}


def query_list(sep: str = " ") -> str:
    """The named queries' names, in the order of QUERIES (for --help texts)."""
    return sep.join(QUERIES)


@dataclass(frozen=True)
class Policy:
    """A computational policy: its values, the default and the first sentence of its rules file (a
    value may take a number, e.g. constraint_solve=damped(1e-6): the rules say which must)."""
    name: str
    values: tuple[str, ...]
    default: str
    summary: str


_VALUE = re.compile(r"^policy_value\((\w+),\s*(\w+)\)\.", re.M)
_DEFAULT = re.compile(r"^policy_default\((\w+),\s*(\w+)\)\.", re.M)
_SUMMARY = re.compile(r"^%\s*policy_\w+\.lp\s+--\s+(.*?)(?:\n%\s*\n|\n[^%])", re.S)


@functools.lru_cache(maxsize=None)
def policies(rules_dir: str | None = None) -> dict[str, Policy]:
    """{name: Policy} from the policy files of the rules (the installed ones by default). The rules
    declare each policy's values and default as facts (policy_value/2, policy_default/2, rules/policy.lp)."""
    from pathlib import Path
    out = {}
    for f in sorted(Path(rules_dir or RULES).glob("policy_*.lp")):
        text = f.read_text()
        values: dict[str, list[str]] = {}
        for name, value in _VALUE.findall(text):
            values.setdefault(name, []).append(value)
        defaults = dict(_DEFAULT.findall(text))
        m = _SUMMARY.search(text)
        summary = " ".join(line.lstrip("% ").strip() for line in m.group(1).splitlines()) if m else ""
        for name, vals in values.items():
            out[name] = Policy(name, tuple(vals), defaults.get(name, vals[0]), summary)
    return out


def quoted(word: str) -> str:
    """A name as a message quotes it: 'word', or Python's escaped form when it holds a newline or another
    character that is not printable (a message stays one line)."""
    word = str(word)
    return f"'{word}'" if word.isprintable() else repr(word)


def suggest(word: str, known: Iterable[str]) -> str:
    """ "; did you mean 'x'?" for the closest known name, or "" when none is close."""
    close = difflib.get_close_matches(str(word), list(known), n=1, cutoff=0.6)
    return f"; did you mean '{close[0]}'?" if close else ""


def unknown(what: str, word: str, known: Iterable[str], hint: str = "") -> str:
    """The message for a name that is not one of `known`: the closest one, then every one."""
    known = list(known)
    return f"unknown {what} {quoted(word)}{suggest(word, known)} (known: {', '.join(known)}{hint})"
