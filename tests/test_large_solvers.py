"""A solver whose schedule is longer than codegen/table_form.py's TABLE_ABOVE is emitted as a table of its
closures that one loop runs ("any model size compiles"; one straight-line function of 10^4
statements took gcc minutes). A random 100-joint tree (bench/gentree.py) passes the limit with RNEA
and ABA; both are checked against Pinocchio on random states, with a fixed and a floating base, and
the C is checked to be tabulated as intended (a row per closure, in schedule order; a switch case per
distinct statement, a number that does not grow with the model)."""
import os
import re
import shutil
import subprocess
import warnings

import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import assert_close, rng
from kinlog.codegen.table_form import TABLE_ABOVE
from test_floating_base import Layout, random_state

N = 100
STATES = 3


@pytest.fixture(scope="module")
def tree(tmp_path_factory, private_cache):
    from conftest import write_tree_urdf
    return write_tree_urdf(tmp_path_factory.mktemp("tree") / "tree.urdf", N, seed=18)


def _solver(urdf, query, floating):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # the table is the kernels' form (policy specialize=kernels); a schedule of this length would
        # otherwise be specialized to scalar C (tests/test_specialize.py)
        return kinlog.synthesize(urdf, query=query, floating_base=floating, validate=False,
                                 policies={"specialize": "kernels"})


def _pinocchio(tree, s, floating):
    """Pinocchio's model of the tree (with its free flyer when floating), its data, and the maps of
    q, v-sized vectors to Pinocchio's joint order and of v-sized vectors back to the solver's."""
    model = pin.buildModelFromUrdf(str(tree), pin.JointModelFreeFlyer()) if floating \
        else pin.buildModelFromUrdf(str(tree))
    if floating:
        L = Layout(model, s)
        return model, model.createData(), L.q_to_pin, L.v_to_pin, L.v_from_pin
    idx = np.array([model.joints[model.getJointId(j)].idx_v for j in s.joints])
    order = (lambda x: np.asarray(x)[np.argsort(idx)])
    return model, model.createData(), order, order, (lambda x: np.asarray(x)[idx])


def _state(r, s, model, floating):
    """Random q, qd, qdd, tau in the solver's layout (a unit quaternion for a free flyer)."""
    if floating:
        return random_state(r, s.interface["nq"], model.nv)[:4]
    return tuple(r.uniform(-a, a, model.nv) for a in (np.pi, 2, 5, 20))


def _table(solver):
    """(the closure number and name of each row of <fn>_rows, the number of cases of the switch)."""
    text = (solver.directory / f"{solver.name}.c").read_text()
    rows = [(int(m.group(1)), m.group(2)) for m in re.finditer(r"^    [-\w, ]+, /\* (\d+): (\w+) \*/$", text, re.M)]
    cases = re.findall(r"^        case \d+: /\* ", text, re.M)
    return rows, len(cases)


@pytest.mark.parametrize("query", ["rnea", "aba"])
@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_tabulated_solver_against_pinocchio(tree, query, floating):
    s = _solver(tree, query, floating)
    closures = len(s.ir["schedule"])
    assert closures > TABLE_ABOVE, "the tree is too small to test a tabulated solver"
    rows, cases = _table(s)
    assert [k for k, _ in rows] == list(range(closures)), "every closure once, in schedule order"
    assert [n for _, n in rows] == s.ir["schedule"], "each row names its closure"
    assert cases <= 80, f"{cases} cases: statements that differ in more than their operands"

    model, data, to_q, to_v, from_v = _pinocchio(tree, s, floating)
    for i in range(STATES):
        q, qd, qdd, tau = _state(rng(1800 + i), s, model, floating)
        if query == "rnea":
            assert_close(s(q=q, qd=qd, qdd=qdd)["tau"], from_v(pin.rnea(model, data, to_q(q), to_v(qd), to_v(qdd))),
                         rtol=1e-9, atol=1e-9, what=f"tabulated RNEA, state {i}")
        else:
            assert_close(s(q=q, qd=qd, tau=tau)["qdd"], from_v(pin.aba(model, data, to_q(q), to_v(qd), to_v(tau))),
                         rtol=1e-9, atol=1e-8, what=f"tabulated ABA, state {i}")


@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_tabulated_split_solver_against_pinocchio(tree, floating):
    """ABA with articulated_inertia=cached (rules/stages.lp): both functions, the update and the solve,
    run from tables; the update fills the cache, the solve reads it, as Pinocchio's ABA says. With a
    floating base the free flyer's projection is split too (its Cholesky factor at the update)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = kinlog.synthesize(tree, query="aba", floating_base=floating, validate=False,
                              policies={"articulated_inertia": "cached"})
    text = (s.directory / f"{s.name}.c").read_text()
    assert f"{s.name}_update_rows[" in text and f"{s.name}_rows[" in text, "both functions tabulated"
    model, data, to_q, to_v, from_v = _pinocchio(tree, s, floating)
    for i in range(STATES):
        q, qd, _, tau = _state(rng(1850 + i), s, model, floating)
        s.update(q=q)
        assert_close(s(q=q, qd=qd, tau=tau)["qdd"], from_v(pin.aba(model, data, to_q(q), to_v(qd), to_v(tau))),
                     rtol=1e-9, atol=1e-8, what=f"tabulated cached ABA, state {i}")


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_tabulated_solver_package_builds_on_its_own(tree, tmp_path, cc):
    """The solver directory is a C package (codegen/package.py): it builds with -Werror under gcc and
    clang (no unused argument or variable, the table's enums within C99's limits), and its demo prints
    what the demo kinlog built prints."""
    if shutil.which(cc) is None or shutil.which("cmake") is None:
        pytest.skip(f"{cc} or cmake not installed (make deps installs them)")
    s = _solver(tree, "rnea", False)
    assert _table(s)[1] > 0, "a tabulated solver"
    b, env = tmp_path / "build", dict(os.environ, CC=cc)
    for cmd in (["cmake", "-S", s.directory, "-B", b, "-DCMAKE_C_FLAGS=-std=c99 -pedantic -Wall -Wextra -Werror"],
                ["cmake", "--build", b, "-j2"]):
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
        assert r.returncode == 0, r.stdout + r.stderr
    demo = subprocess.run([b / f"{s.name}_demo"], capture_output=True, text=True, check=True).stdout
    exe = subprocess.run([s.directory / f"{s.name}_demo"], capture_output=True, text=True, check=True).stdout
    assert demo == exe and "tau" in demo
