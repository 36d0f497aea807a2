"""Proof bundles of real syntheses (Gen3 FPK, RNEA, ABA, hybrid dynamics) verify; tampering is caught
naming the step."""
import json
import re
import shutil
import subprocess
import sys

import pytest

from conftest import GEN3, QUERIES, ROOT

KINLOG = [sys.executable, "-m", "kinlog", "--quiet"]


def run(*args):
    return subprocess.run([*KINLOG, *map(str, args)], capture_output=True, text=True, cwd=ROOT)


@pytest.fixture(scope="module", params=["fpk", "rnea", "aba", "achd"])
def bundle(request, tmp_path_factory):
    out = tmp_path_factory.mktemp("b") / request.param
    r = run("synth", *sorted(GEN3.glob("*.jsonld")), "--query", QUERIES / f"{request.param}.jsonld",
            # the kernels form: the scalar form's bundle (proofs/scalar) is test_specialize.py's
            "--out", out, "--proofs", "--no-compile", "--policy", "specialize=kernels")
    assert r.returncode == 0, r.stderr
    return out / "proofs"


def check(path):
    return run("check-proofs", path, "--rules", ROOT / "rules")


def test_bundle_verifies(bundle):
    """The bundle verifies, its constants re-folded from the model's numbers (numbers.json) among the rest."""
    r = check(bundle)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "VERIFIED" in r.stdout
    assert re.search(r", ([1-9]\d*) constants re-folded from the model's numbers \(0 of rules", r.stdout), r.stdout


def _copy(bundle, tmp_path):
    dst = tmp_path / "bundle"
    shutil.copytree(bundle, dst)
    return dst


def test_changed_closure_argument_is_caught(bundle, tmp_path):
    b = _copy(bundle, tmp_path)
    ir = json.loads((b / "ir.json").read_text())
    name = ir["schedule"][1]
    role, var = sorted(ir["closures"][name]["args"].items())[0]
    other = next(v for v in ir["variables"] if v != var and ir["variables"][v]["size"] == ir["variables"][var]["size"])
    ir["closures"][name]["args"][role] = other
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and name in r.stdout, r.stdout


def test_removed_premise_is_caught(bundle, tmp_path):
    b = _copy(bundle, tmp_path)
    text = (b / "proofs.json").read_text()
    proofs = json.loads(text)
    fact, node = next((f, n) for f, n in sorted(proofs["nodes"].items()) if len(n.get("premises", [])) >= 2)
    node["premises"] = node["premises"][1:]
    (b / "proofs.json").write_text(json.dumps(proofs))
    r = check(b)
    assert r.returncode == 1 and "premise" in r.stdout.lower(), r.stdout


def test_edited_rule_is_caught(bundle, tmp_path):
    b = _copy(bundle, tmp_path)
    rule = b / "rules" / "traversal.lp"
    edited = rule.read_text().replace("D = #min{ K : cwalk(C, _, K) }", "D = #max{ K : cwalk(C, _, K) }")
    assert edited != rule.read_text()
    rule.write_text(edited)
    r = check(b)
    assert r.returncode == 1 and "traversal.lp" in r.stdout, r.stdout


def test_swapped_schedule_is_caught(bundle, tmp_path):
    b = _copy(bundle, tmp_path)
    ir = json.loads((b / "ir.json").read_text())
    s = ir["schedule"]
    s[0], s[1] = s[1], s[0]
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and "schedule" in r.stdout.lower(), r.stdout


def test_swapped_joint_order_is_caught(bundle, tmp_path):
    """Each joint's place in the joint arrays is a proven joint_order(J, I) (rules/joint_order.lp)."""
    b = _copy(bundle, tmp_path)
    ir = json.loads((b / "ir.json").read_text())
    assert all(j["derived_from"] == f'joint_order("{j["iri"]}",{i})' for i, j in enumerate(ir["joints"]))
    j = ir["joints"]
    j[0]["iri"], j[1]["iri"] = j[1]["iri"], j[0]["iri"]
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and "IR joints[0]" in r.stdout, r.stdout


def test_explain_cli_prints_a_proof_with_sources():
    r = run("explain", *sorted(GEN3.glob("*.jsonld")), "--query", QUERIES / "fpk.jsonld",
            'depth("https://w3id.org/kinlog/robots/kinova/gen3/7dof/link3-root",3)')
    assert r.returncode == 0, r.stderr
    assert "traversal.lp:" in r.stdout and "robot.kin-chain.jsonld" in r.stdout and "property" in r.stdout
    bad = run("explain", *sorted(GEN3.glob("*.jsonld")), "--query", QUERIES / "fpk.jsonld",
              'depth("https://w3id.org/kinlog/robots/kinova/gen3/7dof/link3-root",99)')
    assert bad.returncode == 2 and "not derived" in bad.stderr


def _templated(bundle):
    """The bundle's IR and a closure printed by a template (rules/templates.lp): hybrid dynamics'
    constraint-space steps have no kernel calls."""
    ir = json.loads((bundle / "ir.json").read_text())
    names = [n for n in ir["schedule"] if "calls" not in ir["closures"][n]]
    if not names:
        pytest.skip("every closure of this bundle names its kernel calls")
    return ir, next(n for n in names if ir["closures"][n]["template"] == "constraint_coupling_diagonal")


BLOCKS = {"calls", "aba_project_calls", "aba_project_u_calls", "minv_project_calls", "aba_to_parent_calls",
          "aba_accel_calls", "pose_temp_calls", "screw_temp_calls", "force_temp_calls"}


def test_every_closure_names_its_proven_template(bundle):
    """Every closure's macro is a proven template(C, M) atom: the statement block of its calls (one
    statement per call, or a block declaring their temporaries), or, without calls, its form's macro."""
    ir = json.loads((bundle / "ir.json").read_text())
    for name in ir["schedule"]:
        c = ir["closures"][name]
        assert f"template({c['term']},{c['template']})" in c["derived_from"], name
        assert ("calls" in c) == (c["template"] in BLOCKS), name


@pytest.mark.parametrize("bundle", ["achd"], indirect=True)
def test_edited_call_block_is_caught(bundle, tmp_path):
    """The statement block that holds a closure's calls is its proven template: swapped in the IR (here to
    one statement per call, which would print the block's division and temporary nowhere), it is rejected."""
    ir = json.loads((bundle / "ir.json").read_text())
    names = [n for n in ir["schedule"] if ir["closures"][n]["template"] != "calls" and "calls" in ir["closures"][n]]
    if not names:
        pytest.skip("every closure with calls of this bundle prints them one statement each")
    b = _copy(bundle, tmp_path)
    ir["closures"][names[0]]["template"] = "calls"
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and f"closures.{names[0]}: template 'calls'" in r.stdout, r.stdout


@pytest.mark.parametrize("bundle", ["achd"], indirect=True)
def test_edited_joint_sign_is_caught(bundle, tmp_path):
    """The sign a closure prints (a joint walked backwards, an axis along -k) is its verified jsign atom:
    flipped in the IR, or dropped from it, it is rejected naming the closure."""
    ir = json.loads((bundle / "ir.json").read_text())
    name = next(n for n in ir["schedule"] if "sign" in ir["closures"][n])
    b = _copy(bundle, tmp_path)
    edited = json.loads(json.dumps(ir))
    edited["closures"][name]["sign"] = -edited["closures"][name]["sign"]
    (b / "ir.json").write_text(json.dumps(edited))
    r = check(b)
    assert r.returncode == 1 and f"closures.{name}: sign" in r.stdout, r.stdout
    del edited["closures"][name]["sign"]
    (b / "ir.json").write_text(json.dumps(edited))
    r = check(b)
    assert r.returncode == 1 and f"closures.{name}: the rules derive jsign" in r.stdout, r.stdout


def test_edited_template_is_caught(bundle, tmp_path):
    """A template swapped in the IR (the C would print another macro) is rejected by the IR check; swapped
    in the proofs too, by the rule step that no longer derives it."""
    ir, name = _templated(bundle)
    b = _copy(bundle, tmp_path)
    ir["closures"][name]["template"] = "constraint_coupling"
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and f"closures.{name}: template 'constraint_coupling'" in r.stdout, r.stdout
    term = ir["closures"][name]["term"]
    for f in ("ir.json", "proofs.json"):           # the atom as JSON writes it (its term's quotes escaped)
        text = (b / f).read_text()
        was, now = (json.dumps(f"template({term},{m})")[1:-1] for m in ("constraint_coupling_diagonal",
                                                                        "constraint_coupling"))
        assert was in text, f
        (b / f).write_text(text.replace(was, now))
    r = check(b)
    assert r.returncode == 1 and f"template({term},constraint_coupling)" in r.stdout, r.stdout


def test_a_template_without_a_macro_is_refused_naming_the_closure(bundle):
    """A closure whose template the templates do not define (an operator the rules give kernel calls,
    here without them) is refused by the emitter, naming the closure, not printed some other way."""
    from kinlog.base.errors import KinlogError
    from kinlog.codegen import emit
    ir = json.loads((bundle / "ir.json").read_text())
    name = next(n for n in ir["schedule"] if "calls" in ir["closures"][n])
    c = ir["closures"][name]
    del c["calls"]
    c["template"] = c["operator"]
    with pytest.raises(KinlogError, match=f"closure {name} .*no macro"):
        emit.render(ir)


def test_a_templated_closures_edited_variant_is_caught(bundle, tmp_path):
    """What a template prints from its variants (a joint's kind and axis, the sizes, the solve method)
    is its verified variant atoms: a variant edited in the IR, or one dropped from it, is rejected
    naming the closure."""
    ir, _name = _templated(bundle)
    name = next(n for n in ir["schedule"] if "calls" not in ir["closures"][n]
                and {"m", "method"} <= set(ir["closures"][n]["variant"]))
    b = _copy(bundle, tmp_path)
    edited = json.loads(json.dumps(ir))
    edited["closures"][name]["variant"]["method"] = "lstsq"
    (b / "ir.json").write_text(json.dumps(edited))
    r = check(b)
    assert r.returncode == 1 and f"closures.{name}: variant method='lstsq'" in r.stdout, r.stdout
    edited = json.loads(json.dumps(ir))
    del edited["closures"][name]["variant"]["m"]
    (b / "ir.json").write_text(json.dumps(edited))
    r = check(b)
    assert r.returncode == 1 and f"closures.{name}: the rules derive variant m" in r.stdout, r.stdout


def _a_static_pose(ir):
    return next(n for n, v in sorted(ir["variables"].items()) if v["role"] == "constant"
                and v["derived_from"].endswith(",static_chain)") and any(abs(x) > 1e-3 for x in v["init"][9:]))


@pytest.mark.parametrize("bundle", ["achd"], indirect=True)
def test_an_edited_literal_is_caught(bundle, tmp_path):
    """A constant the C prints as literals (a frame's pose in its segment) edited in the IR: its values are
    no longer the model's numbers folded by its rule, and the checker says which entry."""
    b = _copy(bundle, tmp_path)
    ir = json.loads((b / "ir.json").read_text())
    name = _a_static_pose(ir)
    ir["variables"][name]["init"][9] += 1e-3            # 1 mm on the frame's x
    (b / "ir.json").write_text(json.dumps(ir))
    r = check(b)
    assert r.returncode == 1 and f"IR variables.{name}: init[9]" in r.stdout and "static_chain" in r.stdout, r.stdout


@pytest.mark.parametrize("bundle", ["achd"], indirect=True)
def test_an_edited_model_number_is_caught(bundle, tmp_path):
    """The model's numbers are the bundle's: edited, the file no longer has the manifest's digest; edited with
    the digest made to match, the constants folded from them no longer match the IR's."""
    import hashlib
    b = _copy(bundle, tmp_path)
    numbers = json.loads((b / "numbers.json").read_text())
    ident = next(k for k, n in sorted(numbers.items()) if "p" in n and "R" in n and any(abs(x) > 1e-3 for x in n["p"]))
    numbers[ident]["p"] = [x + 0.01 for x in numbers[ident]["p"]]
    text = json.dumps(numbers, indent=1, sort_keys=True) + "\n"
    (b / "numbers.json").write_text(text)
    r = check(b)
    assert r.returncode == 1 and "numbers file: sha256" in r.stdout, r.stdout
    m = json.loads((b / "manifest.json").read_text())
    m["numbers"]["sha256"] = hashlib.sha256(text.encode()).hexdigest()
    (b / "manifest.json").write_text(json.dumps(m))
    r = check(b)
    assert r.returncode == 1 and "but the model's numbers fold by" in r.stdout, r.stdout
