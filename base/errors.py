"""Errors every kinlog stage raises: one message naming the file, the JSON-LD @id and the problem."""


class KinlogError(Exception):
    """A user-facing error: printed as-is by the CLI, raised as-is by the API."""


class ModelError(KinlogError):
    """A problem in an input model, located by file and @id (either may be None when unknown)."""

    def __init__(self, file, node_id, message):
        self.file = str(file) if file is not None else None
        self.node_id = node_id
        self.message = message
        where = ": ".join(x for x in (self.file, f"<{node_id}>" if node_id else None) if x)
        super().__init__(f"{where}: {message}" if where else message)


class QueryError(KinlogError):
    """A query that cannot be answered for the given robot (unknown solver, output not in the model)."""


class OutputError(KinlogError):
    """An output path that holds something kinlog did not write (a user's directory or file)."""


class CallError(KinlogError, TypeError):
    """A solver called with inputs it does not take, lacks, or cannot read as real numbers."""


class ShapeError(KinlogError, ValueError):
    """A solver input of the wrong shape, or batch inputs of different lengths."""


class BuildError(KinlogError):
    """The C compiler rejected generated code (a kinlog bug, not a user error)."""


class KinlogWarning(UserWarning):
    """A model problem kinlog tolerates (e.g. terms an upstream context leaves undefined): one line, file first."""


class CacheWarning(KinlogWarning):
    """A cache entry that does not match its seal (damaged, or not written by kinlog): ignored and built
    again. About this process's cache, never about a model, so never recorded with a synthesis."""
