"""kinlog's compiled Python entry point (call.c), built on first use into the user's cache, once per
Python and numpy version, and shared by every solver: a call costs one C function's argument checks
instead of ctypes marshalling. Where it cannot be built (no Python headers), `caller` returns None and
solvers fall back to ctypes, with one warning."""
import hashlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import sysconfig
import warnings
from pathlib import Path

from kinlog.base import seal
from kinlog.base.errors import CallError, KinlogError, KinlogWarning, ShapeError
from kinlog.base.paths import cache_dir

SOURCE = Path(__file__).resolve().parent / "call.c"
_MODULE = None
_FAILED = None


def _build():
    import numpy
    cc = os.environ.get("CC", "gcc")
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    key = hashlib.sha256(b"\0".join([SOURCE.read_bytes(), sys.version.encode(), numpy.__version__.encode(),
                                     cc.encode(), suffix.encode()])).hexdigest()[:24]
    name = f"kinlog_native{suffix}"

    def build(tmp):
        cmd = [cc, "-std=c99", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror", "-Wno-missing-field-initializers",
               f"-I{sysconfig.get_paths()['include']}", f"-I{numpy.get_include()}", str(SOURCE),
               "-o", str(tmp / name), "-lpthread"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise OSError(f"{' '.join(cmd)}:\n{r.stderr.strip()}")

    def load(entry):
        # the sealed module, hashed through the open file before it is loaded (base/seal.py)
        with entry.opened(name) as path:
            loader = importlib.machinery.ExtensionFileLoader("kinlog_native", path)
            spec = importlib.util.spec_from_file_location("kinlog_native", path, loader=loader)
            module = importlib.util.module_from_spec(spec)
            try:
                loader.exec_module(module)
            except ImportError as e:
                raise seal.Damaged(f"{path} cannot be loaded: {e}") from None
        module.set_errors(CallError, ShapeError)
        return module
    return seal.cached(cache_dir("native") / key, build, load)[0]


def module():
    """The compiled module, or None (after one warning) where it cannot be built."""
    global _MODULE, _FAILED
    if _MODULE is None and _FAILED is None:
        try:
            _MODULE = _build()
        except (OSError, ImportError, KinlogError) as e:
            _FAILED = str(e)
            warnings.warn(KinlogWarning(f"kinlog's compiled entry point could not be built, so solvers are called "
                                        f"through ctypes (slower per call): {e}"), stacklevel=3)
    return _MODULE


MAX_INPUTS = 64     # the compiled caller's limit on inputs (MAX_IO in call.c); ctypes beyond. Outputs: any number


def caller(address, name, inputs, outputs, out_size):
    """A compiled caller of a solver's <fn>_ffi at `address`, or None (see module())."""
    if len(inputs) > MAX_INPUTS:
        return None
    m = module()
    return None if m is None else m.caller(address, name, tuple(inputs), tuple(outputs), out_size)
