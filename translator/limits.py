"""Input size limits, so that a hostile model cannot exhaust memory or time. Each can be overridden by
an environment variable, read per call (tests and users set them).

Every input file (a URDF, xacro, MJCF or JSON-LD model, a JSON-LD context) is read through read_input
or checked by check_input: only a regular file is read (never a device such as /dev/zero, a FIFO or a
terminal, which could feed data for ever or block), and only up to KINLOG_MAX_FILE_BYTES."""
import os
import stat

from kinlog.base.errors import ModelError

MAX_FILE_BYTES = 16 * 1024 * 1024
MAX_JOINTS = 20000


def env_limit(name, default, unit):
    raw = os.environ.get(name)
    if raw is None or not raw.strip():
        return default
    try:
        return int(raw)
    except ValueError:
        raise ModelError(None, None, f"{name}='{raw}' is not an integer number of {unit}") from None


def max_file_bytes():
    return env_limit("KINLOG_MAX_FILE_BYTES", MAX_FILE_BYTES, "bytes")


def read_input(path, what="model file", referrer=None):
    """The bytes of the input file `path`; a ModelError when it is not a regular file or is larger than
    KINLOG_MAX_FILE_BYTES, checked on the open file before anything is read. The error names `path`, or
    `referrer` (the model file a context was asked for by) with `what` and `path` after it."""
    fd = _open(path, what, referrer)
    try:
        limit = _check(fd, path, what, referrer)
        chunks, got = [], 0
        while got <= limit:
            b = os.read(fd, min(1 << 20, limit + 1 - got))
            if not b:
                break
            chunks.append(b)
            got += len(b)
        if got > limit:                     # grew while it was read
            raise _error(path, what, referrer, f"is over the size limit of {limit} bytes (KINLOG_MAX_FILE_BYTES)")
        return b"".join(chunks)
    finally:
        os.close(fd)


def check_input(path, what="model file", referrer=None, bounded=True):
    """read_input's checks alone, for a file another library reads itself (xacro, MuJoCo); bounded=False
    checks that it is a regular file, of any size."""
    fd = _open(path, what, referrer)
    try:
        _check(fd, path, what, referrer, bounded)
    finally:
        os.close(fd)


def _open(path, what, referrer):
    try:     # O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused after the open)
        return os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as e:
        raise _error(path, what, referrer, f"cannot be read: {e.strerror}") from None
    except ValueError:                      # a NUL in the path
        raise _error(path, what, referrer, "cannot be read: its path holds a NUL character") from None


def _check(fd, path, what, referrer, bounded=True):
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        kind = next((k for test, k in ((stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                                       (stat.S_ISFIFO, "a FIFO (pipe)"), (stat.S_ISSOCK, "a socket"),
                                       (stat.S_ISDIR, "a directory")) if test(st.st_mode)), "not a file")
        raise _error(path, what, referrer, f"is {kind}, not a regular file: kinlog reads models and contexts "
                                           "from regular files only")
    limit = max_file_bytes()
    if bounded and st.st_size > limit:
        raise _error(path, what, referrer, f"is {st.st_size} bytes, over the size limit of {limit} bytes "
                                           "(KINLOG_MAX_FILE_BYTES)")
    return limit


def _error(path, what, referrer, problem):
    if referrer is None:
        return ModelError(path, None, f"{what} {problem}")
    return ModelError(referrer, None, f"{what} ({path}) {problem}")


def check_imported_joints(path, count):
    """The joint limit, checked by an importer (URDF, MJCF) on the user's file before anything is written."""
    limit = max_joints()
    if count > limit:
        raise ModelError(path, None, f"model has {count} joints, over the limit of {limit} joints (KINLOG_MAX_JOINTS)")


def max_joints():
    return env_limit("KINLOG_MAX_JOINTS", MAX_JOINTS, "joints")


def check_joint_count(loaded):
    """Refuse a model with too many joints right after loading: before SHACL, whose time grows faster
    than the model, and before flattening, so the check holds with or without validation."""
    from rdflib import RDF   # only a cold load has a graph to count in
    from kinlog.translator.vocab import KC
    joints = sorted(set(loaded.triples.subjects(RDF.type, KC.Joint)), key=str)
    limit = max_joints()
    if len(joints) > limit:
        file, _ = loaded.where(joints[0])
        raise ModelError(file, str(joints[0]), f"model has {len(joints)} joints, over the limit of {limit} "
                                               f"joints (KINLOG_MAX_JOINTS)")
