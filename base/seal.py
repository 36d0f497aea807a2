"""Seals: what kinlog loads from its cache is what kinlog wrote there.

Every cache entry carries a keyed content hash, written when it is published:
- a single-file entry (rdf/, facts/, shacl/, ...) starts with a line holding the HMAC-SHA256 of its
  name in the cache (<kind>/<name>) and its content (write, read);
- a directory entry (solvers/, native/, inputs/) holds seal.json, written last: the SHA-256 of each of
  its files, and the HMAC of that list and the entry's name (publish, open_entry, cached).
The key is the cache's own secret: seal.key in the cache root, 32 random bytes, the user's, mode 600.
An entry that someone without the key planted or changed, copied under another entry's name, or that
was truncated or half-written, does not verify: it is treated as absent, removed and built again, with
one CacheWarning. Readers hash the bytes they then use (read, Entry.read); a library is hashed through
the open file and checked to be the same file after loading (Entry.opened). What this relies on is
that nobody else can write the cache root (base/paths.py checked_root refuses one that others can):
inside a private root, the seal catches damage and entries planted before the root was private.
"""
import hashlib
import hmac
import json
import os
import re
import secrets
import shutil
import stat
import tempfile
import warnings
from contextlib import contextmanager
from pathlib import Path

from . import atomic
from .errors import CacheWarning, KinlogError
from .paths import TEMPORARY

KEY = "seal.key"
MANIFEST = "seal.json"
_MAGIC = b"kinlog-seal-1 "
_HEX = re.compile("[0-9a-f]{64}")
_READ = os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK   # never a FIFO's wait, nor a link


class Damaged(KinlogError):
    """A cache entry (or a solver directory) whose files are not what was written, or cannot be used."""


def _name(path):
    """An entry's name in its cache, <kind>/<name>: what its seal binds it to."""
    path = Path(path)
    return f"{path.parent.name}/{path.name}"


def _root(path):
    return Path(path).parent.parent


def _mac(key, name, data):
    h = hmac.new(key, b"kinlog-seal-1\0" + name.encode() + b"\0", hashlib.sha256)
    h.update(data)
    return h.hexdigest()


def _secret(root):
    """The cache's key (seal.key in the root), made when absent; one that is not a regular file of the
    user's, readable by the user alone, is replaced (every entry sealed with it is then built again)."""
    path = os.path.join(root, KEY)
    for _ in range(3):
        try:
            fd = os.open(path, _READ)
        except FileNotFoundError:
            key = _new_secret(root, path, replace=False)
            if key is not None:
                return key
            continue                        # another process made it first: read theirs
        except OSError:                     # a link or something else in its place
            return _new_secret(root, path, replace=True)
        try:
            st = os.fstat(fd)
            key = os.read(fd, 64)
        finally:
            os.close(fd)
        if stat.S_ISREG(st.st_mode) and st.st_uid == os.geteuid() and not st.st_mode & 0o077 and len(key) == 32:
            return key
        return _new_secret(root, path, replace=True)
    raise OSError(f"{path}: the cache's seal key cannot be made")


def _new_secret(root, path, replace):
    fd, tmp = tempfile.mkstemp(prefix=f".{KEY}.", suffix=TEMPORARY, dir=root)     # mode 600
    try:
        key = secrets.token_bytes(32)
        with os.fdopen(fd, "wb") as f:
            f.write(key)
        if replace:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                return None
        return key
    finally:
        try:
            os.unlink(tmp)
        except OSError:
            pass


def _read_fd(fd):
    """The whole content of an open regular file (OSError for anything else)."""
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        raise OSError(f"not a regular file (mode {st.st_mode:o})")
    chunks = []
    while True:
        b = os.read(fd, 1 << 20)
        if not b:
            return b"".join(chunks), st
        chunks.append(b)


def _read_regular(path):
    fd = os.open(path, _READ)
    try:
        return _read_fd(fd)[0]
    finally:
        os.close(fd)


def _warn(path, why):
    warnings.warn(CacheWarning(f"kinlog cache: {path} {why}; it is ignored and built again"), stacklevel=3)


NOT_SEALED = "does not match the seal recorded when it was written (damaged, or not written by kinlog)"


# -- single-file entries --------------------------------------------------------------------------------

def write(path, data):
    """Write the single-file cache entry `path` (str or bytes), sealed, whole or not at all; skipped when
    the cache cannot be written (everything in it can be computed again)."""
    data = data.encode() if isinstance(data, str) else data
    try:
        key = _secret(_root(path))
    except OSError:
        return
    atomic.write_entry(path, _MAGIC + _mac(key, _name(path), data).encode() + b"\n" + data)


def read(path):
    """The content (bytes) of the single-file cache entry `path`, or None: when it is absent, and when it
    does not verify (then it is removed, with one CacheWarning)."""
    try:
        data = _read_regular(path)
    except FileNotFoundError:
        return None
    except OSError as e:
        _warn(path, f"cannot be read ({e.strerror or e})")
        atomic.discard(path)
        return None
    head, _, body = data.partition(b"\n")
    try:
        key = _secret(_root(path))
    except OSError:
        return None
    if not (head.startswith(_MAGIC) and hmac.compare_digest(head[len(_MAGIC):], _mac(key, _name(path), body).encode())):
        _warn(path, NOT_SEALED)
        atomic.discard(path)
        return None
    return body


# -- directory entries ----------------------------------------------------------------------------------

class Entry:
    """The files of a directory: a sealed cache entry's (`files`: relative path -> SHA-256, each file
    checked as it is read) or, with files=None, a directory of the user's, read as it is."""

    def __init__(self, directory, files=None):
        self.directory = Path(directory)
        self.files = files

    def _expect(self, rel):
        if self.files is None:
            return None
        want = self.files.get(rel)
        if want is None:
            raise Damaged(f"{self.directory}: {rel} is not in its seal")
        return want

    def read(self, rel):
        """The bytes of the file `rel`, checked against the seal (Damaged when they differ or it is missing)."""
        want = self._expect(rel)
        try:
            data = _read_regular(self.directory / rel)
        except OSError as e:
            raise Damaged(f"{self.directory / rel} cannot be read: {e.strerror or e}") from None
        if want is not None and hashlib.sha256(data).hexdigest() != want:
            raise Damaged(f"{self.directory / rel} {NOT_SEALED}")
        return data

    @contextmanager
    def opened(self, rel):
        """The path to load the file `rel` from (dlopen takes a path), its bytes hashed through the open
        file first; after the load, the path must still name that same, unchanged file."""
        want = self._expect(rel)
        path = self.directory / rel
        try:
            fd = os.open(path, _READ)
        except OSError as e:
            raise Damaged(f"{path} cannot be read: {e.strerror or e}") from None
        try:
            try:
                data, st = _read_fd(fd)
            except OSError as e:
                raise Damaged(f"{path} cannot be read: {e}") from None
            if want is not None and hashlib.sha256(data).hexdigest() != want:
                raise Damaged(f"{path} {NOT_SEALED}")
            del data
            yield str(path)
            try:
                after = os.stat(path)
            except OSError:
                after = None
            if after is None or _identity(after) != _identity(st):
                raise Damaged(f"{path} was replaced while it was loaded")
        finally:
            os.close(fd)

    def check_all(self):
        """Every sealed file checked (an entry whose files are read later by path: generated models)."""
        for rel in sorted(self.files or ()):
            self.read(rel)


def _identity(st):
    return st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns


def publish(tmp, target):
    """Seal the finished directory `tmp` as the cache entry `target` and publish it (atomic.publish_entry:
    the entry another process published first is kept). Its folders are made 700 and its files 600
    (700 when executable) whatever the umask; seal.json, written last, lists every file's SHA-256."""
    tmp = Path(tmp)
    files = {}
    for dirpath, _dirs, names in os.walk(tmp):
        os.chmod(dirpath, 0o700)
        for n in names:
            p = os.path.join(dirpath, n)
            st = os.lstat(p)
            if not stat.S_ISREG(st.st_mode):
                continue                    # never read through the seal
            os.chmod(p, 0o700 if st.st_mode & 0o111 else 0o600)
            files[os.path.relpath(p, tmp)] = hashlib.sha256(_read_regular(p)).hexdigest()
    name = _name(target)
    files.pop(MANIFEST, None)
    listing = json.dumps(files, sort_keys=True, separators=(",", ":")).encode()
    doc = {"entry": name, "files": files, "mac": _mac(_secret(_root(target)), name, listing)}
    atomic.write_file(tmp / MANIFEST, json.dumps(doc, sort_keys=True))
    return atomic.publish_entry(tmp, target)


def open_entry(target):
    """The sealed directory entry `target` as an Entry, or None when there is none; Damaged when its
    seal is missing or does not verify."""
    target = Path(target)
    try:
        st = os.lstat(target)
    except FileNotFoundError:
        return None
    if not stat.S_ISDIR(st.st_mode):
        raise Damaged(f"{target} is not a directory")
    try:
        doc = json.loads(_read_regular(target / MANIFEST))
        files, mac = doc["files"], doc["mac"]
        if not (doc["entry"] == _name(target) and isinstance(files, dict) and isinstance(mac, str)
                and all(isinstance(k, str) and isinstance(v, str) and _HEX.fullmatch(v) for k, v in files.items())):
            raise ValueError
    except FileNotFoundError:
        raise Damaged(f"{target} has no seal ({MANIFEST})") from None
    except (OSError, ValueError, KeyError, TypeError):
        raise Damaged(f"{target / MANIFEST} is damaged") from None
    listing = json.dumps(files, sort_keys=True, separators=(",", ":")).encode()
    try:
        key = _secret(_root(target))
    except OSError as e:
        raise Damaged(f"{target}: the cache's seal key cannot be read: {e}") from None
    if not hmac.compare_digest(mac, _mac(key, _name(target), listing)):
        raise Damaged(f"{target} {NOT_SEALED}")
    return Entry(target, files)


def cached(target, build, use, reuse=True):
    """(use(the sealed entry at `target`), whether it was built now). When there is no entry (or
    reuse=False), build(d) fills an empty private directory d, which is then sealed and published. An
    entry that does not verify, or that `use` finds damaged (raising Damaged), is removed with one
    CacheWarning and built again; a freshly built one that is damaged raises Damaged."""
    built = False
    while True:
        try:
            entry = open_entry(target) if reuse or built else None
            if entry is None:
                tmp = atomic.private_dir(target)
                try:
                    build(tmp)
                    publish(tmp, target)
                finally:
                    shutil.rmtree(tmp, ignore_errors=True)
                built = True
                entry = open_entry(target)
                if entry is None:
                    raise Damaged(f"{target} was removed as it was published")
            return use(entry), built
        except Damaged as e:
            if built:
                raise
            _warn(target, f"is damaged ({e})")
            atomic.discard(target)
            reuse = False
