"""The kernels form prints what the rules derived: across the Gen3's queries (JSON-LD, principal axes), every
closure names its dyn2b calls (rules/calls.lp call/4) except the families calls.lp says the templates print
(scalar assignments, the constraint-space sums and solves, the impulse steps unrolled over a small tree),
and each closure's block of C calls exactly the kernels its calls name, in order. tests/test_kernel_calls.py checks the proofs of the calls."""
import re
import warnings

import pytest

from kinlog import pipeline
from kinlog.targets import model_files

QUERIES = ["fpk", "fak", "rnea", "aba", "crba", "jacobian", "com", "centroidal", "coriolis", "energy", "impulse",
           "jacobian-dot", "frame-acceleration-derivatives", "rnea-derivatives", "aba-derivatives", "minv", "achd"]
# rules/calls.lp: "Without call facts, printed by codegen/lower.py's templates"
TEMPLATED = {"copy_scalar", "add_scalar", "scale_add_scalar", "scale_scalar", "affine_scalar", "affine_angle_cs",
             "constraint_coupling", "constraint_energy", "constraint_energy_root", "constraint_rhs",
             "constraint_solve", "constraint_solve_policy", "zero_system", "spd_solve",
             # a tree of at most 128 DoF: the impulse steps unrolled over it (calls.lp unrolled_tree)
             "ltl_factor", "contact_rows", "contact_velocity", "contact_block", "contact_back", "contact_after"}
_MARKER = re.compile(r"^    /\* (\d+): (\w+) \*/$", re.M)
_CALL = re.compile(r"\b(dyn2b_\w+)\s*\(")

pytestmark = pytest.mark.usefixtures("private_cache")


@pytest.fixture(scope="module")
def gen3(tmp_path_factory):
    return model_files("gen3", tmp_path_factory.mktemp("gen3"))


@pytest.mark.parametrize("query", QUERIES)
def test_every_closure_prints_its_derived_calls(gen3, query):
    models, queries = gen3
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        syn = pipeline.synthesize(models, queries[query], robot="gen3", query=query,
                                  policies={"specialize": "kernels"})
    ir = syn.ir
    c_text = syn.files[f"{ir['function']}.c"]
    marks = list(_MARKER.finditer(c_text))
    end = c_text.index("\n}\n", marks[-1].end())
    blocks = {m.group(2): c_text[m.end():n.start() if n else end] for m, n in zip(marks, marks[1:] + [None])}
    assert set(blocks) == set(ir["schedule"])
    for name in ir["schedule"]:
        c = ir["closures"][name]
        if "calls" not in c:
            assert c["operator"] in TEMPLATED, f"{query}: {name} ({c['operator']}) has no call facts"
            continue
        assert _CALL.findall(blocks[name]) == [k["kernel"] for k in c["calls"]], (query, name)
