"""Atomic writes for caches that many processes share: a reader sees a whole entry or none, and of two
writers of the same entry, one wins and the other treats the winner's entry as its own."""
import os
import shutil
import tempfile
from pathlib import Path

from .paths import TEMPORARY


def write_file(path, data):
    """Write `data` (str or bytes) to `path` through a private temporary file and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TEMPORARY, dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        _unlink(tmp)
        raise
    return path


def write_entry(path, data):
    """write_file for a cache entry: a cache that cannot be written (a read-only directory, a full disk)
    is skipped, since everything it holds can be computed again."""
    try:
        write_file(path, data)
    except OSError:
        pass


def publish_dir(tmp, target):
    """Move a finished directory `tmp` to `target`. Replaces an existing `target` (the caller's own
    output); returns target."""
    tmp, target = Path(tmp), Path(target)
    if target.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", suffix=TEMPORARY, dir=target.parent))
        os.replace(target, old / "x")
        shutil.rmtree(old, ignore_errors=True)
    os.replace(tmp, target)
    return target


def publish_entry(tmp, target):
    """Move a finished directory `tmp` to the cache entry `target` unless another process published
    the same entry first, in which case that one is kept and `tmp` discarded. Returns target."""
    tmp, target = Path(tmp), Path(target)
    try:
        os.rename(tmp, target)          # fails when target exists and is not empty: someone else won
    except OSError:
        if not target.is_dir():
            raise
        shutil.rmtree(tmp, ignore_errors=True)
    return target


def private_dir(target):
    """A fresh temporary directory beside `target` (mode 700), for building it before publishing."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=TEMPORARY, dir=target.parent))


def discard(target):
    """Remove the file or directory `target` at once for everyone (a rename out of the way, then the
    removal): a reader sees the whole entry or none."""
    target = Path(target)
    if not (target.is_dir() and not target.is_symlink()):
        _unlink(target)
        return
    gone = Path(tempfile.mkdtemp(prefix=f".{target.name}.gone.", suffix=TEMPORARY, dir=target.parent))
    try:
        os.replace(target, gone / "x")
    except OSError:         # already gone (another process discarded it too)
        pass
    shutil.rmtree(gone, ignore_errors=True)


def _unlink(p):
    try:
        os.unlink(p)
    except OSError:
        pass
