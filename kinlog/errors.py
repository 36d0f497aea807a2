"""kinlog's errors and warnings (defined on the ground floor, kinlog.base.errors, for every layer)."""
from kinlog.base.errors import (BuildError, CacheWarning, CallError, KinlogError, KinlogWarning, ModelError, QueryError,
                                ShapeError)

__all__ = ["BuildError", "CacheWarning", "CallError", "KinlogError", "KinlogWarning", "ModelError", "QueryError", "ShapeError"]
