"""kinlog's compiled Python entry point (call.c), built on first use into the user's cache, once per
Python and numpy version, and shared by every solver: a call costs one C function's argument checks
instead of ctypes marshalling. Where it cannot be built (no Python headers), `caller` returns None and
solvers fall back to ctypes, with one warning."""
import hashlib
import importlib.machinery
import importlib.util
import os
import shutil
import subprocess
import sys
import sysconfig
import warnings
from pathlib import Path

from kinlog.base import atomic
from kinlog.base.errors import CallError, KinlogWarning, ShapeError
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
    entry = cache_dir("native") / key
    so = entry / f"kinlog_native{suffix}"
    if not so.exists():
        tmp = atomic.private_dir(entry)
        cmd = [cc, "-std=c99", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror", "-Wno-missing-field-initializers",
               f"-I{sysconfig.get_paths()['include']}", f"-I{numpy.get_include()}", str(SOURCE),
               "-o", str(tmp / so.name), "-lpthread"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            shutil.rmtree(tmp, ignore_errors=True)
            raise OSError(f"{' '.join(cmd)}:\n{r.stderr.strip()}")
        atomic.publish_entry(tmp, entry)
    spec = importlib.util.spec_from_file_location("kinlog_native", so)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.set_errors(CallError, ShapeError)
    return module


def module():
    """The compiled module, or None (after one warning) where it cannot be built."""
    global _MODULE, _FAILED
    if _MODULE is None and _FAILED is None:
        try:
            _MODULE = _build()
        except (OSError, ImportError) as e:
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
