"""kinlog as users install it: a wheel with everything under kinlog/, the `kinlog` command from any
directory, and generated C packages that build with CMake (gcc and clang) and pkg-config far from the
checkout, linking BLAS/LAPACK only when the solver calls them."""
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA, ROOT

GEN3_URDF = DATA / "gen3.urdf"


def _run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=900, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """A wheel built from a clean clone of the committed tree (what `pip install <clone>` builds)."""
    tmp = tmp_path_factory.mktemp("wheel")
    clone = tmp / "clone"
    _run(["git", "clone", "-q", "--no-hardlinks", ROOT, clone])
    # the working tree's uncommitted state is what is under test: lay it over the clone
    tracked = _run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT).stdout.split()
    for f in tracked:
        src = ROOT / f
        if src.is_file():
            (clone / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, clone / f)
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", tmp / "dist", clone])
    (whl,) = (tmp / "dist").glob("kinlog-*.whl")
    return whl


def test_wheel_holds_only_kinlog_and_its_data(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"kinlog", next(t for t in tops if t.endswith(".dist-info"))}, tops
    for needed in ("kinlog/rules/force.lp", "kinlog/metamodels/kinematic-chain.shacl.ttl",
                   "kinlog/metamodels/query.jsonld", "kinlog/codegen/templates/solver.c.j2",
                   "kinlog/codegen/templates/package/CMakeLists.txt.j2", "kinlog/dyn2b/include/dyn2b/aba.h",
                   "kinlog/dyn2b/src/linalg.c", "kinlog/models/queries/rnea.jsonld",
                   "kinlog/models/kinova-gen3/robot.kin-chain.jsonld", "kinlog/native/call.c",
                   "kinlog/translator/cache.py", "kinlog/base/errors.py", "kinlog/datalog/checker.py",
                   "kinlog/py.typed", "kinlog/rules/shape.lp"):
        assert needed in names, needed
    meta = next(n for n in names if n.endswith(".dist-info/METADATA"))
    text = zipfile.ZipFile(wheel).read(meta).decode()
    requires = [line.split(":", 1)[1].strip() for line in text.splitlines() if line.startswith("Requires-Dist:")]
    runtime = sorted(r.split()[0].split(">")[0].split("<")[0].split("=")[0].lower() for r in requires if "extra ==" not in r)
    assert runtime == ["clingo", "jinja2", "numpy", "pyld", "pyoxigraph", "pyshacl", "rdflib"], runtime
    extras = " ".join(r for r in requires if "extra ==" in r)
    for test_only in ("pin", "example-robot-data", "hypothesis", "matplotlib", "pytest"):
        assert test_only in extras


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """A fresh virtual environment with the wheel installed (its dependencies from the test venv's
    site-packages, so the test needs no network), used from a directory far from the checkout."""
    tmp = tmp_path_factory.mktemp("venv")
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv])
    py = venv / "bin" / "python"
    purelib = _run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
    (Path(purelib) / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    _run([sys.executable, "-m", "pip", "--python", py, "install", "-q", "--no-deps", wheel])
    away = tmp / "elsewhere"
    away.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["KINLOG_CACHE"] = str(tmp / "cache")
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env['PATH']}"
    return {"py": py, "bin": venv / "bin", "cwd": away, "env": env}


# Run in the installed venv: every write (open for writing, mkdir, rename, remove, chmod, temporary files)
# under the installed package is recorded by an audit hook, then a synthesis through the API and one
# through the CLI (with proofs, checked) run with a fresh cache. The hook first sees a write of its own,
# so that the check can fail.
_NO_WRITES = r"""
import os, sys
import kinlog
pkg = os.path.realpath(os.path.dirname(kinlog.__file__))
seen = []
WRITE = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_APPEND
PATH_EVENTS = ("os.mkdir", "os.rename", "os.remove", "os.rmdir", "os.chmod", "os.symlink", "os.link",
               "os.truncate", "os.utime", "os.chown", "tempfile.mkstemp", "tempfile.mkdtemp", "shutil.copyfile",
               "shutil.copytree", "shutil.rmtree", "shutil.move", "shutil.copymode", "shutil.copystat")

def under(p):
    try:
        p = os.path.realpath(os.fsdecode(p))
    except (TypeError, ValueError):
        return False
    return p == pkg or p.startswith(pkg + os.sep)

def hook(event, args):
    if event == "open":
        path, mode, flags = args
        if not isinstance(path, int) and ((mode and any(c in mode for c in "wax+")) or (flags or 0) & WRITE):
            if under(path):
                seen.append((event, path))
    elif event in PATH_EVENTS:
        paths = [a for a in args if isinstance(a, (str, bytes, os.PathLike))]
        if event.startswith("shutil.copy"):
            paths = paths[1:]                   # (source, destination): a copy only writes its destination
        if any(under(a) for a in paths):
            seen.append((event, args))

sys.addaudithook(hook)
probe = os.path.join(pkg, "rules", ".probe")
try:
    open(probe, "w").close()
    os.remove(probe)
except OSError:
    pass
assert seen and seen[0][1] == probe, seen
seen.clear()
from kinlog.cli import main
solver = kinlog.synthesize(sys.argv[1], query="rnea")
assert solver(q=[0.0] * 7, qd=[0.0] * 7, qdd=[0.0] * 7)["tau"].shape == (7,)
assert main(["--quiet", "synth", sys.argv[1], "--query", "jacobian", "--proofs", "--out", sys.argv[2]]) == 0
assert main(["--quiet", "check-proofs", sys.argv[2]]) == 0
print("WRITES", seen)
"""


def test_synthesis_writes_nothing_into_the_installed_package(installed, tmp_path):
    """Derived files (SHACL shape rows, SPARQL screen verdicts, compiled templates) go to the cache, never
    into the package: with the package read-only (a read-only bind mount in a private mount namespace,
    where the machine allows one) every write attempt under it is recorded, and there must be none."""
    env = dict(installed["env"], KINLOG_CACHE=str(tmp_path / "cache"), PYTHONDONTWRITEBYTECODE="1")
    script = tmp_path / "no_writes.py"
    script.write_text(_NO_WRITES)
    pkg = _run([installed["py"], "-c", "import os, kinlog; print(os.path.dirname(kinlog.__file__))"],
               env=env, cwd=installed["cwd"]).stdout.strip()
    assert "site-packages" in pkg, pkg
    cmd = [installed["py"], script, GEN3_URDF, tmp_path / "out"]
    ro = shutil.which("unshare") and subprocess.run(["unshare", "-m", "true"], capture_output=True).returncode == 0
    if ro:      # the package read-only for this process alone
        cmd = ["unshare", "-m", "sh", "-c", f'mount --bind -o ro "$0" "$0" && exec "$@"', pkg, *cmd]
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=900, cwd=installed["cwd"],
                       env=env)
    if ro and r.returncode != 0 and "mount" in r.stderr:
        pytest.skip(f"no read-only bind mount here: {r.stderr.strip()}")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "WRITES []" in r.stdout, r.stdout
    cache = tmp_path / "cache"
    for kind, pattern in (("templates", "*.jinja"), ("shapes", "*.rows"), ("sparql", "*.verdicts")):
        assert list((cache / kind).glob(pattern)), f"no {kind} in the cache"
    version = _run([installed["py"], "-c", "import kinlog; print(kinlog.__version__)"], env=env,
                   cwd=installed["cwd"]).stdout.strip()
    assert version == _run([installed["py"], "-c", "from importlib.metadata import version; print(version('kinlog'))"],
                           env=env, cwd=installed["cwd"]).stdout.strip()
    assert _run([installed["bin"] / "kinlog", "--version"], env=env, cwd=installed["cwd"]).stdout.strip() == f"kinlog {version}"


def test_installed_kinlog_imports_from_anywhere(installed):
    r = _run([installed["py"], "-c", "import kinlog, kinlog.translator, kinlog.codegen, kinlog.datalog;"
              "print(kinlog.__file__)"], cwd=installed["cwd"], env=installed["env"])
    assert "site-packages/kinlog/__init__.py" in r.stdout and str(ROOT) not in r.stdout
    for generic in ("translator", "codegen", "datalog", "extensions", "base"):
        r = subprocess.run([installed["py"], "-c", f"import {generic}"], cwd=installed["cwd"],
                           env=installed["env"], capture_output=True, text=True)
        assert r.returncode != 0, f"'{generic}' is importable as a top-level name"


@pytest.fixture(scope="module")
def package(installed, tmp_path_factory):
    """`kinlog synth robot.urdf --query rnea --out pkg` with the installed command, then pkg moved away."""
    r = _run([installed["bin"] / "kinlog", "--quiet", "synth", GEN3_URDF, "--query", "rnea", "--out", "pkg"],
             cwd=installed["cwd"], env=installed["env"])
    assert "gen3_rnea" in r.stdout
    moved = tmp_path_factory.mktemp("moved") / "gen3_rnea_pkg"
    shutil.move(str(installed["cwd"] / "pkg"), moved)
    return moved


def test_generated_package_is_self_contained(package):
    files = sorted(str(p.relative_to(package)) for p in package.rglob("*") if p.is_file())
    for f in ("CMakeLists.txt", "gen3_rnea.c", "gen3_rnea.h", "gen3_rnea_demo.c", "gen3_rnea.pc.in",
              "cmake/gen3_rneaConfig.cmake.in"):
        assert f in files
    text = "".join((package / f).read_text(errors="ignore") for f in files
                   if f.endswith((".c", ".h", ".txt", ".in", ".json")))
    assert str(ROOT) not in text and "site-packages" not in text
    # only the dyn2b headers the solver includes (transitively), and no BLAS sources for RNEA
    includes = {l.split("<dyn2b/")[1].rstrip(">\n") for l in (package / "gen3_rnea.c").read_text().splitlines()
                if l.startswith("#include <dyn2b/")}
    shipped = {Path(f).name for f in files if f.startswith("dyn2b/include/")}
    assert includes <= shipped and "linalg.h" not in shipped and "loops.h" not in shipped
    assert not any(f.startswith("dyn2b/src/") for f in files)
    assert "LAPACK" not in (package / "CMakeLists.txt").read_text()


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_package_builds_with_cmake_installs_and_is_found(package, tmp_path, cc):
    if shutil.which(cc) is None:
        pytest.skip(f"{cc} not installed (make deps installs it)")
    env = dict(os.environ, CC=cc)
    b = tmp_path / "build"
    _run(["cmake", "-S", package, "-B", b, "-DCMAKE_C_FLAGS=-std=c99 -pedantic -Wall -Wextra -Werror"], env=env)
    _run(["cmake", "--build", b, "-j2"], env=env)
    demo = _run([b / "gen3_rnea_demo"]).stdout
    assert demo.count("tau =") == 3
    libs = _run(["readelf", "-d", b / "libgen3_rnea.so"]).stdout
    assert "blas" not in libs and "lapack" not in libs
    prefix = tmp_path / "prefix"
    _run(["cmake", "--install", b, "--prefix", prefix])
    # a consumer project: find_package, and pkg-config, against the installed package only
    consumer = tmp_path / "consumer"
    consumer.mkdir()
    (consumer / "main.c").write_text(
        '#include <stdio.h>\n#include "gen3_rnea.h"\n'
        "int main(void) { double q[GEN3_RNEA_NJ] = {0}, qd[GEN3_RNEA_NJ] = {0}, qdd[GEN3_RNEA_NJ] = {0};\n"
        "gen3_rnea_out out; q[1] = 1.0; gen3_rnea(q, qd, qdd, &out); printf(\"%.17g\\n\", out.tau[1]); return 0; }\n")
    (consumer / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.16)\nproject(consumer C)\nfind_package(gen3_rnea REQUIRED)\n"
        "add_executable(consumer main.c)\ntarget_link_libraries(consumer PRIVATE gen3_rnea::gen3_rnea_static)\n")
    cb = tmp_path / "consumer-build"
    _run(["cmake", "-S", consumer, "-B", cb, f"-DCMAKE_PREFIX_PATH={prefix}"], env=env)
    _run(["cmake", "--build", cb], env=env)
    via_cmake = float(_run([cb / "consumer"]).stdout)
    pc_env = dict(env, PKG_CONFIG_PATH=str(next(prefix.rglob("pkgconfig"))))
    flags = _run(["pkg-config", "--cflags", "--libs", "--static", "gen3_rnea"], env=pc_env).stdout.split()
    exe = tmp_path / "consumer-pc"
    _run([cc, "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", consumer / "main.c", "-o", exe,
          *flags, f"-Wl,-rpath,{next(prefix.rglob('libgen3_rnea.so')).parent}"])
    assert float(_run([exe]).stdout) == via_cmake
    assert abs(via_cmake) > 1.0          # gravity acts on joint 2, the arm leaning by 1 rad


def test_loop_solver_package_links_lapack(tmp_path, private_cache):
    """A closed chain's constrained dynamics calls dyn2b's LAPACK solve: its package carries that
    source and links LAPACK (found by CMake)."""
    import kinlog
    fourbar = sorted((ROOT / "models" / "fourbar").glob("*.jsonld"))
    s = kinlog.synthesize(fourbar, query=ROOT / "models" / "fourbar" / "queries" / "fd.jsonld")
    fn = s.name
    assert (s.directory / "dyn2b" / "src" / "linalg.c").exists()
    assert "find_package(LAPACK REQUIRED)" in (s.directory / "CMakeLists.txt").read_text()
    pkg = tmp_path / "pkg"
    shutil.copytree(s.directory, pkg, ignore=shutil.ignore_patterns("*.so", "*_demo", "proofs"))
    _run(["cmake", "-S", pkg, "-B", tmp_path / "b"])
    _run(["cmake", "--build", tmp_path / "b"])
    assert "lapack" in _run(["readelf", "-d", tmp_path / "b" / f"lib{fn}.so"]).stdout
    _run([tmp_path / "b" / f"{fn}_demo"])


def test_package_sources_compile_pedantic_with_both_compilers(tmp_path, private_cache):
    import kinlog
    s = kinlog.synthesize(GEN3_URDF, query="aba")
    for cc in ("gcc", "clang"):
        if shutil.which(cc) is None:
            continue
        _run([cc, "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2", f"-I{s.directory}",
              f"-I{s.directory / 'dyn2b' / 'include'}", s.directory / f"{s.name}.c", s.directory / f"{s.name}_demo.c",
              "-o", tmp_path / f"demo-{cc}", "-lm"])
        assert _run([tmp_path / f"demo-{cc}"]).stdout.count("qdd =") == 3


def test_user_cache_follows_xdg(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "KINLOG_CACHE"}
    env["XDG_CACHE_HOME"] = str(tmp_path / "xdg")
    r = _run([sys.executable, "-c", "from kinlog.base.paths import cache_root; print(cache_root())"], env=env)
    assert r.stdout.strip() == str(tmp_path / "xdg" / "kinlog")
    env.pop("XDG_CACHE_HOME")
    env["HOME"] = str(tmp_path / "home")
    r = _run([sys.executable, "-c", "from kinlog.base.paths import cache_root; print(cache_root())"], env=env)
    assert r.stdout.strip() == str(tmp_path / "home" / ".cache" / "kinlog")
    env["KINLOG_CACHE"] = str(tmp_path / "explicit")
    r = _run([sys.executable, "-c", "from kinlog.base.paths import cache_root; print(cache_root())"], env=env)
    assert r.stdout.strip() == str(tmp_path / "explicit")


def test_interface_json_is_what_the_package_describes(package):
    interface = json.loads((package / "interface.json").read_text())
    assert interface["function"] == "gen3_rnea" and [i["name"] for i in interface["inputs"]] == ["q", "qd", "qdd"]
    header = (package / "gen3_rnea.h").read_text()
    assert "void gen3_rnea_batch(size_t n," in header and "void gen3_rnea_ffi(size_t n," in header
    assert np.isfinite(interface["out_size"])


# ---------------------------------------------------------------- C++ consumers
CXX_MAIN = r"""// A C++ program calling two kinlog solvers through their C headers as they are.
#include <cstdio>
#include "gen3_rnea.h"
#include "gen3_aba.h"

int main() {
    double q[GEN3_RNEA_NJ], qd[GEN3_RNEA_NJ], qdd[GEN3_RNEA_NJ];
    for (int i = 0; i < GEN3_RNEA_NJ; ++i) {
        q[i] = 0.3 * i - 0.8;
        qd[i] = 0.5 - 0.2 * i;
        qdd[i] = 0.1 * i * i - 1.0;
    }
    gen3_rnea_out inv;
    gen3_rnea(q, qd, qdd, &inv);
    gen3_aba_out fwd;
    gen3_aba(q, qd, inv.tau, &fwd);
    for (int i = 0; i < GEN3_RNEA_NJ; ++i) std::printf("%.17g %.17g\n", inv.tau[i], fwd.qdd[i]);
    return 0;
}
"""


@pytest.fixture(scope="module")
def cxx_prefix(tmp_path_factory):
    """Two solvers' packages (Gen3 RNEA and ABA) built with CMake and installed into one prefix, and their
    outputs at the consumer's state computed by the libraries kinlog built (the Python API)."""
    import kinlog
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("KINLOG_CACHE", str(tmp_path_factory.mktemp("kinlog-cache")))
        rnea, aba = kinlog.synthesize(GEN3_URDF, query="rnea"), kinlog.synthesize(GEN3_URDF, query="aba")
    tmp = tmp_path_factory.mktemp("cxx")
    prefix = tmp / "prefix"
    for s in (rnea, aba):
        pkg = tmp / s.name
        shutil.copytree(s.directory, pkg, ignore=shutil.ignore_patterns("*.so", "*_demo", "proofs"))
        _run(["cmake", "-S", pkg, "-B", tmp / f"b-{s.name}"])
        _run(["cmake", "--build", tmp / f"b-{s.name}", "-j2"])
        _run(["cmake", "--install", tmp / f"b-{s.name}", "--prefix", prefix])
    i = np.arange(len(rnea.joints), dtype=float)
    q, qd, qdd = 0.3 * i - 0.8, 0.5 - 0.2 * i, 0.1 * i * i - 1.0
    tau = rnea(q=q, qd=qd, qdd=qdd)["tau"]
    expected = np.column_stack([tau, aba(q=q, qd=qd, tau=tau)["qdd"]])
    assert np.allclose(expected[:, 1], qdd, rtol=0, atol=1e-9)       # ABA undoes RNEA
    return prefix, expected


def _numbers(out):
    return np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])


@pytest.mark.parametrize("cxx", ["g++", "clang++"])
@pytest.mark.parametrize("std", ["c++11", "c++17"])
def test_cxx_consumer_through_find_package_and_pkg_config(cxx_prefix, tmp_path, cxx, std):
    """The generated headers have C linkage for C++ (extern "C") and compile as C++ (-pedantic-errors):
    a C++ program calls two solvers, built through find_package and through pkg-config, and prints the
    libraries' own numbers."""
    if shutil.which(cxx) is None:
        pytest.skip(f"{cxx} not installed (make deps installs it)")
    prefix, expected = cxx_prefix
    flags = [f"-std={std}", "-Wall", "-Wextra", "-Werror", "-pedantic-errors"]
    consumer = tmp_path / "consumer"
    consumer.mkdir()
    (consumer / "main.cpp").write_text(CXX_MAIN)
    (consumer / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.16)\nproject(consumer CXX)\n"
        "find_package(gen3_rnea REQUIRED)\nfind_package(gen3_aba REQUIRED)\n"
        "add_executable(consumer main.cpp)\n"
        f"target_compile_options(consumer PRIVATE {' '.join(flags)})\n"
        "target_link_libraries(consumer PRIVATE gen3_rnea::gen3_rnea gen3_aba::gen3_aba_static)\n")
    env = dict(os.environ, CXX=cxx)
    b = tmp_path / "build"
    _run(["cmake", "-S", consumer, "-B", b, f"-DCMAKE_PREFIX_PATH={prefix}"], env=env)
    _run(["cmake", "--build", b], env=env)
    lib = next(prefix.rglob("libgen3_rnea.so")).parent
    via_cmake = _numbers(_run([b / "consumer"], env=dict(env, LD_LIBRARY_PATH=str(lib))).stdout)
    np.testing.assert_allclose(via_cmake, expected, rtol=1e-12, atol=1e-12)
    pc_env = dict(env, PKG_CONFIG_PATH=str(next(prefix.rglob("pkgconfig"))))
    pc = _run(["pkg-config", "--cflags", "--libs", "gen3_rnea", "gen3_aba"], env=pc_env).stdout.split()
    exe = tmp_path / "consumer-pc"
    _run([cxx, *flags, consumer / "main.cpp", "-o", exe, *pc, f"-Wl,-rpath,{lib}"])
    np.testing.assert_allclose(_numbers(_run([exe]).stdout), expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("cxx", ["g++", "clang++"])
def test_dyn2b_headers_compile_as_cxx(tmp_path, cxx):
    """The dyn2b headers a package ships compile in C++ too (-pedantic-errors), each on its own, with C
    linkage: C++17 (trig.h's exact constants are hexadecimal floating literals, C++17's)."""
    if shutil.which(cxx) is None:
        pytest.skip(f"{cxx} not installed (make deps installs it)")
    include = ROOT / "dyn2b" / "include"
    headers = sorted((include / "dyn2b").glob("*.h"))
    assert len(headers) > 10
    for h in headers:
        assert 'extern "C"' in h.read_text() or h.name == "dyn2b.h", h
    src = tmp_path / "all.cpp"
    src.write_text("".join(f"#include <dyn2b/{h.name}>\n" for h in headers)
                   + "int main() { double s, c; dyn2b_sincos(0.5, &s, &c); return s > 0 && c > 0 ? 0 : 1; }\n")
    _run([cxx, "-std=c++17", "-Wall", "-Wextra", "-Werror", "-pedantic-errors", f"-I{include}", src,
          "-o", tmp_path / "a.out", "-lm"])
    _run([tmp_path / "a.out"])
    for h in headers:
        one = tmp_path / f"{h.stem}.cpp"
        one.write_text(f"#include <dyn2b/{h.name}>\n")
        _run([cxx, "-std=c++17", "-Wall", "-Wextra", "-Werror", "-pedantic-errors", f"-I{include}", "-fsyntax-only",
              one])


def test_split_solver_header_from_cxx(tmp_path, private_cache):
    """A split solver's header (update, then solve) has C linkage for C++ as well."""
    import kinlog
    s = kinlog.synthesize(GEN3_URDF, query="aba", policies={"articulated_inertia": "cached"})
    fn, n = s.name, len(s.joints)
    assert s.inputs == ["q", "qd", "tau"] and s.update_inputs == ["q"]
    main = tmp_path / "main.cpp"
    main.write_text(
        f'#include <cstdio>\n#include "{fn}.h"\n'
        f"int main() {{ double q[{n}], qd[{n}], tau[{n}]; {fn}_cache cache; {fn}_out out;\n"
        f"  for (int i = 0; i < {n}; ++i) {{ q[i] = 0.2 * i; qd[i] = 0.1; tau[i] = 1.0 - i; }}\n"
        f"  {fn}_update(q, &cache); {fn}(&cache, q, qd, tau, &out);\n"
        f'  for (int i = 0; i < {n}; ++i) std::printf("%.17g\\n", out.qdd[i]);\n  return 0; }}\n')
    i = np.arange(n, dtype=float)
    s.update(q=0.2 * i)
    expected = s(q=0.2 * i, qd=np.full(n, 0.1), tau=1.0 - i)["qdd"]
    for cxx in ("g++", "clang++"):
        if shutil.which(cxx) is None:
            continue
        exe = tmp_path / f"split-{cxx}"
        _run([cxx, "-std=c++11", "-Wall", "-Wextra", "-Werror", "-pedantic-errors", f"-I{s.directory}", main, "-o", exe,
              f"-L{s.directory}", f"-l{fn}", f"-Wl,-rpath,{s.directory}"])
        got = np.array([float(x) for x in _run([exe]).stdout.split()])
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
