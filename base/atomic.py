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


# An output directory kinlog writes holds this file (what wrote it): kinlog replaces a directory that
# holds it, and nothing else without force.
OUTPUT_MARKER = ".kinlog-output"


def output_refusal(target, force=False):
    """Why kinlog must not put an output directory at `target`, or None when it may: nothing is there, an
    empty directory, a directory kinlog wrote (it holds OUTPUT_MARKER), or, with force, anything but the
    current directory or a directory that holds it (replacing it would pull the ground from under the
    caller's shell)."""
    target = Path(target)
    if not os.path.lexists(target):
        return None
    real = Path(os.path.realpath(target))
    for place, mine in ((_place(Path.cwd), "the current directory"), (_place(Path.home), "your home directory")):
        if place is not None and place.is_relative_to(real):
            return (f"{target}: is {mine} or holds it; kinlog writes an output directory whole and will not "
                    "replace this one: name a new directory")
    if force:
        return None
    if target.is_dir() and not target.is_symlink():
        if (target / OUTPUT_MARKER).is_file() or _empty(target):
            return None
        return (f"{target}: is a directory kinlog did not write (it has no {OUTPUT_MARKER}) and is not empty; "
                "writing there would replace what it holds: name a new directory, or --force replaces it")
    kind = "a symbolic link" if target.is_symlink() else "a directory" if target.is_dir() else "a file"
    return f"{target}: exists and is {kind}, not an output directory of kinlog's; --force replaces it"


def _empty(directory):
    with os.scandir(directory) as entries:
        return next(entries, None) is None


def _place(where):
    try:
        return where().resolve()
    except (OSError, RuntimeError):     # the current directory is gone; no home directory
        return None


def file_refusal(target, force=False):
    """Why kinlog must not write a file at `target`, or None when it may: nothing is there, or (force) a
    file."""
    target = Path(target)
    if os.path.isdir(target):
        return f"{target}: is a directory; kinlog writes a file there only in place of a file"
    if os.path.lexists(target) and not force:
        return f"{target}: exists; kinlog does not replace a file it may not have written: --force replaces it"
    return None


def publish_dir(tmp, target, force=False, what="kinlog"):
    """Move a finished directory `tmp` to `target`, marked as kinlog's (OUTPUT_MARKER, saying `what` wrote
    it). An existing `target` is replaced atomically when output_refusal allows it (FileExistsError saying
    why otherwise, and `tmp` is left to the caller). Returns target."""
    tmp, target = Path(tmp), Path(target)
    (tmp / OUTPUT_MARKER).write_text(f"{what}\nkinlog wrote this directory and replaces it whole when it "
                                     "writes here again.\n")
    why = output_refusal(target, force)
    if why:
        raise FileExistsError(why)
    if os.path.lexists(target):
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
