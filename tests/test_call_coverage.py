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


@pytest.mark.parametrize("query", ["rnea", "aba", "crba", "jacobian", "rnea_derivatives"])
def test_a_general_axis_is_a_derived_constant_of_its_calls(tmp_path, query):
    """tests/data/continuous_arm.urdf's joints turn about general axes: their kernels are the general ones,
    each taking the unit axis the rules declare (call_axis, a constant axis(dir(D)) of the model's direction),
    in the kernel's own parameter place (axis_param, kernels.lp); the lowering makes no constant of its own."""
    from conftest import ROOT
    import kinlog
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = kinlog.synthesize(ROOT / "tests" / "data" / "continuous_arm.urdf", query=query, validate=False,
                              policies={"specialize": "kernels"})
    ir, c_text = s.ir, (s.directory / f"{s.name}.c").read_text()
    axes = {n: v for n, v in ir["variables"].items() if v["quantity"] == "unit_axis"}
    assert axes and all(v["role"] == "constant" and v["term"].startswith("axis(dir(") for v in axes.values())
    for v in axes.values():
        assert abs(sum(x * x for x in v["init"]) - 1) < 1e-12
    general = [k for c in ir["closures"].values() for k in c.get("calls", ())
               if any(a.get("v") in axes for a in k["args"])]
    assert general and all(not re.search(r"_[xyz]$", k["kernel"]) for k in general)
    for c in ir["closures"].values():
        assert "calls" in c or c["operator"] in TEMPLATED, c["operator"]
    assert "K_axis_" not in c_text.replace("K_axis_dir_", "")
