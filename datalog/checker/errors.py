"""What a rejection is, and the rule language's aggregates and comparisons."""


INF, SUP = ("inf",), ("sup",)
AGGS = ("#count", "#sum", "#min", "#max")
CMPS = ("=", "!=", "<", "<=", ">", ">=")


class Reject(Exception):
    pass


class Undef(Exception):
    pass
