"""Where kinlog's own files are and where its caches go.

Installed, the repository's top-level folders are the subpackages of `kinlog` (translator/ is
kinlog/translator/, rules/ is kinlog/rules/, ...), so in a checkout and in site-packages alike the
package's root is the folder above this one.
"""
import os
import stat
from pathlib import Path

from .errors import KinlogError

PACKAGE = Path(__file__).resolve().parent.parent
RULES = PACKAGE / "rules"
METAMODELS = PACKAGE / "metamodels"
MODELS = PACKAGE / "models"
QUERIES = MODELS / "queries"
TEMPLATES = PACKAGE / "codegen" / "templates"
DYN2B = PACKAGE / "dyn2b"
DYN2B_INCLUDE = DYN2B / "include"

# The code and data a synthesized solver depends on: a change in any of them is a new solver.
TOOLCHAIN = ("base", "rules", "codegen", "dyn2b/include", "dyn2b/src", "translator", "datalog", "metamodels",
             "kinlog")


def cache_root():
    """KINLOG_CACHE when set, else the user's cache directory (XDG: $XDG_CACHE_HOME/kinlog, by default
    ~/.cache/kinlog). Read on every call, so a process can point its children elsewhere."""
    explicit = os.environ.get("KINLOG_CACHE")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache") / "kinlog"


def cache_dir(kind):
    """One kind of cache entry (solvers, facts, rdf, shacl, native, ...): a folder of the cache root,
    created private (mode 700) in a root that is checked to be the user's own (checked_root). A kind's
    temporary files and directories that a killed process left behind are removed on its first use."""
    d = checked_root() / kind
    try:
        make_private(d)
    except OSError:         # a read-only cache: nothing is found in it, and writes to it are skipped
        return d
    if str(d) not in _SWEPT:
        _SWEPT.add(str(d))
        sweep_stale(d)
    return d


def checked_root():
    """The cache root, created private if absent; refused (KinlogError) unless it is a directory the
    user owns that neither group nor others can write: whoever can write there could plant code that
    kinlog loads and runs."""
    root = cache_root()
    try:
        make_private(root)
    except OSError:
        pass                # said below, with the reason
    try:
        st = os.stat(root)
    except OSError as e:
        raise KinlogError(f"kinlog cache {root} cannot be used: {e.strerror}; "
                          f"set KINLOG_CACHE to a directory of your own") from None
    fix = f"chmod 700 {root}, or set KINLOG_CACHE to a private directory of your own"
    if not stat.S_ISDIR(st.st_mode):
        raise KinlogError(f"kinlog cache {root} is not a directory; set KINLOG_CACHE to a private directory "
                          f"of your own")
    if st.st_uid != os.geteuid():
        raise KinlogError(f"kinlog cache {root} belongs to {_user(st.st_uid)}, not to you ({_user(os.geteuid())}): "
                          f"its owner could plant code that kinlog loads and runs; set KINLOG_CACHE to a private "
                          f"directory of your own (kinlog creates it with mode 700)")
    if st.st_mode & 0o022:
        who = " and ".join(w for bit, w in ((0o020, "its group"), (0o002, "others")) if st.st_mode & bit)
        raise KinlogError(f"kinlog cache {root} is writable by {who} (mode {stat.S_IMODE(st.st_mode):o}): anyone "
                          f"who can write there could plant code that kinlog loads and runs; {fix}")
    if str(root) not in _SWEPT:
        _SWEPT.add(str(root))
        sweep_stale(root)
    return root


def make_private(d):
    """Create the directory `d` and any missing parents with mode 700, whatever the umask (the mode
    mkdir is given is masked by it, so each created folder is set again)."""
    d = Path(d)
    if d.is_dir():
        return
    missing = []
    while not d.exists() and d != d.parent:
        missing.append(d)
        d = d.parent
    for p in reversed(missing):
        try:
            os.mkdir(p, 0o700)
        except FileExistsError:
            continue
        os.chmod(p, 0o700)


# Temporary names of kinlog's own (base/atomic.py, base/seal.py): a dot, the entry's name, a random part,
# this suffix. Only these are ever swept, so a cache root pointed at a folder of the user's loses nothing.
TEMPORARY = ".kinlog-tmp"
STALE_SECONDS = 24 * 3600
_SWEPT = set()


def sweep_stale(d):
    """Remove the temporary files and directories in `d` not touched for a day (a process killed while
    building an entry leaves its private directory; a living one touches it within seconds)."""
    import shutil
    import time
    now = time.time()
    try:
        with os.scandir(d) as it:
            found = [e for e in it if e.name.startswith(".") and e.name.endswith(TEMPORARY)]
    except OSError:
        return
    for e in found:
        try:
            st = e.stat(follow_symlinks=False)
        except OSError:
            continue
        if now - st.st_mtime < STALE_SECONDS:
            continue
        if stat.S_ISDIR(st.st_mode):
            shutil.rmtree(e.path, ignore_errors=True)
        else:
            try:
                os.unlink(e.path)
            except OSError:
                pass


def _user(uid):
    try:
        import pwd
        return f"{pwd.getpwuid(uid).pw_name} (uid {uid})"
    except (ImportError, KeyError):
        return f"uid {uid}"


def toolchain_files():
    """Every file of the toolchain, in a stable order (compiled Python and build output left out)."""
    for sub in TOOLCHAIN:
        yield from sorted(p for p in (PACKAGE / sub).rglob("*")
                          if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".so"))
