"""docs/ir.md lists every key the IR has: a synthesis that writes a key the page does not document fails
here (the vocabulary the rules, the emitter and the checker share is written down once)."""
import re
import warnings

import pytest

import kinlog
from conftest import DATA, GEN3, QUERIES, ROOT
from kinlog.targets import urdf_path

ROW = re.compile(r"^\| (`[^|]*`) \| ([^|]*) \|")


def documented():
    """[(pattern segments, covers what is below)] from the tables of docs/ir.md."""
    out = []
    for line in (ROOT / "docs" / "ir.md").read_text().splitlines():
        m = ROW.match(line)
        if not m:
            continue
        below = m.group(2).strip().startswith("term")
        for path in re.findall(r"`([^`]+)`", m.group(1)):
            segs = []
            for part in path.split("."):
                segs.append(part.removesuffix("[]"))
                segs += ["[]"] * part.endswith("[]")
            out.append((segs, below))
    return out


def leaves(x, path=()):
    """(path, empty) for every value that is no map or list, or an empty one, as segments (an item: "[]")."""
    if isinstance(x, dict) and x:
        for k, v in x.items():
            yield from leaves(v, path + (k,))
    elif isinstance(x, list) and x:
        for v in x:
            yield from leaves(v, path + ("[]",))
    else:
        yield path, isinstance(x, (dict, list))


def matches(pattern, path):
    return len(pattern) == len(path) and all(p == "*" and q != "[]" or p == q for p, q in zip(pattern, path))


def covered(path, empty, docs):
    """A value at a documented path, under a term's, or an empty map or list where documented keys go."""
    return any(matches(p, path) or (below and len(path) > len(p) and matches(p, path[:len(p)]))
               or (empty and len(p) > len(path) and matches(p[:len(path)], path)) for p, below in docs)


CASES = {
    "gen3_achd": lambda: kinlog.synthesize(sorted(GEN3.glob("*.jsonld")), query=QUERIES / "achd.jsonld"),
    "ur5_hd": lambda: kinlog.synthesize(urdf_path("ur5"), query="hd", constraints={"tool0": "3d"}),
    "solo12_impulse": lambda: kinlog.synthesize(urdf_path("solo12"), query="impulse", floating_base=True,
                                                contacts={"FL_FOOT": "3d", "HR_FOOT": "3d"}),
    "panda_mimic": lambda: kinlog.synthesize(urdf_path("panda"), query="rnea", mimic=True),
    "panda_cached_runtime": lambda: kinlog.synthesize(urdf_path("panda"), query="aba", policies={
        "articulated_inertia": "cached", "parameters": "runtime"}),
    "continuous_frames": lambda: kinlog.synthesize(DATA / "continuous_arm.urdf", query="jacobian",
                                                   frames=["tool", "l3"], reference="world"),
    "dual_arm": lambda: kinlog.synthesize(ROOT / "models" / "dual-arm" / "dual-arm.system.jsonld", query="aba"),
}


@pytest.fixture(scope="module")
def docs():
    return documented()


def test_the_page_parses(docs):
    assert len(docs) > 80 and (["closures", "*", "calls", "[]", "args", "[]"], True) in docs


@pytest.mark.parametrize("case", sorted(CASES))
def test_every_ir_key_is_documented(case, docs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ir = CASES[case]().ir
    missing = sorted({".".join(p) for p, empty in leaves(ir) if not covered(p, empty, docs)})
    assert not missing, f"{case}: IR keys docs/ir.md does not list: {missing[:20]}"
