"""xacro expressions (${...}, $(eval ...)) evaluated without running code: a walker over Python's `ast`
that knows a fixed grammar and a fixed set of functions and methods, in place of xacro's eval().

    Evaluator(functions, dotted=()).evaluate(text, names=None) -> value

`names(name)` gives a property's value or raises KeyError; `functions` maps the other names an
expression may use to values (constants, allowed functions, Namespace objects such as math and xacro).
`dotted` are dict types whose keys read as attributes (xacro's YamlDictWrapper). For what an expression
gives, the value is the one Python gives; anything outside the grammar raises Refused(reason) instead:

- literals (numbers, strings, True/False/None, lists, tuples, dicts, sets), names, comprehensions and
  generator expressions (targets are names), f-strings;
- + - * / // % ** & | ^ << >> ~, comparisons (chained, in, not in, is, is not), and/or/not, x if c else y;
- subscripts and slices of strings, lists, tuples, dicts; attributes: a dotted dict's keys, Namespace
  members, Scope properties, and the methods in METHODS; calls of the functions given and those methods.

Attributes or names starting with "__", lambda, :=, * and ** unpacking, await/yield and Python's own
built-ins are refused. Values are bounded (MAX_SIZE characters or items, nested items counted;
MAX_INT_BITS; MAX_WIDTH in format specs; MAX_STEPS nodes per expression) so that an expression cannot
exhaust memory or time.
"""
import ast
import builtins
import functools
import math
import operator
import re
import string

MAX_SIZE = 1_000_000
MAX_INT_BITS = 10_000
MAX_WIDTH = 1000
MAX_STEPS = 1_000_000


class Refused(Exception):
    """An expression outside the grammar; .reason says which construct and why."""

    def __init__(self, reason):
        super().__init__(reason)
        self.reason = reason


class Namespace:
    """A fixed set of members read as attributes (math.pi, xacro.arg)."""

    def __init__(self, name, members):
        self.name, self.members = name, dict(members)

    def member(self, attr):
        if attr not in self.members:
            raise Refused(f"{self.name}.{attr} is not available (the {self.name} namespace has: "
                          f"{', '.join(sorted(self.members))})")
        return self.members[attr]

    def __repr__(self):
        return f"<namespace {self.name}>"


class Scope:
    """Properties read as attributes (an included file's namespace: ns.prop); lookup(name) or KeyError."""

    def __init__(self, lookup):
        self.lookup = lookup

    def __contains__(self, name):
        try:
            self.lookup(name)
        except KeyError:
            return False
        return True

    def __repr__(self):
        return "<xacro namespace>"


def _range(*args):
    r = range(*args)
    if len(r) > MAX_SIZE:
        raise Refused(f"range of {len(r)} items (at most {MAX_SIZE})")
    return r


def _round(number, ndigits=None):
    if ndigits is not None and isinstance(ndigits, int) and abs(ndigits) > MAX_WIDTH:
        raise Refused(f"round to {ndigits} digits (at most {MAX_WIDTH})")
    return round(number) if ndigits is None else round(number, ndigits)


def _sum(iterable, start=0):
    if not isinstance(start, (int, float)):
        raise Refused("sum with a start that is not a number")
    return sum(iterable, start)


# Python built-ins an expression may call (stateless, bounded by the checks above and in Evaluator).
BUILTINS = {
    "abs": abs, "all": all, "any": any, "bool": bool, "dict": dict, "divmod": divmod, "enumerate": enumerate,
    "filter": filter, "float": float, "int": int, "len": len, "list": list, "map": map, "max": max, "min": min,
    "range": _range, "reversed": reversed, "round": _round, "set": set, "sorted": sorted, "str": str,
    "sum": _sum, "tuple": tuple, "zip": zip,
}

# math's floating-point functions and constants (not the integer combinatorics, whose cost grows without bound)
MATH = {k: getattr(math, k) for k in (
    "pi", "e", "tau", "inf", "nan",
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
    "degrees", "radians", "sqrt", "cbrt", "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "pow",
    "hypot", "dist", "fabs", "floor", "ceil", "trunc", "fmod", "remainder", "modf", "frexp", "ldexp", "copysign",
    "fsum", "isclose", "isfinite", "isinf", "isnan", "erf", "erfc", "gamma", "lgamma", "gcd", "isqrt",
    "nextafter", "ulp") if hasattr(math, k)}

# methods by the type of the value they are called on
METHODS = {
    str: {"capitalize", "count", "endswith", "find", "format", "isalnum", "isalpha", "isdigit", "islower",
          "isnumeric", "isspace", "isupper", "join", "lower", "lstrip", "partition", "replace", "rfind",
          "rpartition", "rsplit", "rstrip", "split", "splitlines", "startswith", "strip", "title", "upper"},
    dict: {"get", "items", "keys", "values"},
    list: {"count", "index"},
    tuple: {"count", "index"},
}


def _methods_of(value):
    for t, names in METHODS.items():
        if isinstance(value, t):
            return names
    return set()


def _kind(value):
    return type(value).__name__


def size(value, _memo=None):
    """An upper bound, in characters or items, of what str(value) takes (shared items counted each time)."""
    memo = {} if _memo is None else _memo
    if isinstance(value, str):
        return len(value)
    if isinstance(value, int):
        return value.bit_length() // 3 + 1
    if isinstance(value, range):
        return len(value)
    if not isinstance(value, (list, tuple, dict, set, frozenset)):
        return 1
    if id(value) in memo:                      # memo holds only containers reachable from the value
        return memo[id(value)]
    memo[id(value)] = 1                        # a structure that holds itself (a YAML alias) prints as [...]
    total = 1
    if isinstance(value, dict):                # the raw items: the YAML wrappers make new objects on access
        items = list(dict.keys(value)) + list(dict.values(value))
    else:
        items = list.__iter__(value) if isinstance(value, list) else value
    for item in items:
        total += size(item, memo)
        if total > MAX_SIZE:
            break
    memo[id(value)] = total
    return total


def _bounded(value):
    if isinstance(value, int) and value.bit_length() > MAX_INT_BITS:
        raise Refused(f"an integer of {value.bit_length()} bits (at most {MAX_INT_BITS})")
    if size(value) > MAX_SIZE:
        raise Refused(f"a value of more than {MAX_SIZE} characters or items")
    return value


def _check_spec(spec):
    for n in re.findall(r"\d+", spec):
        if int(n) > MAX_WIDTH:
            raise Refused(f"a format width or precision of {n} (at most {MAX_WIDTH})")


_PRINTF = re.compile(r"%[-#0 +]*(\*|\d+)?(?:\.(\*|\d+))?")


def _printf(fmt, args):
    for width, precision in _PRINTF.findall(fmt):
        for n in (width, precision):
            if n == "*":
                raise Refused("a '*' width in % formatting")
            if n and int(n) > MAX_WIDTH:
                raise Refused(f"a format width or precision of {n} (at most {MAX_WIDTH})")
    _bounded(args)
    return fmt % args


class _Format(string.Formatter):
    """str.format without attribute access in fields ('{0.__class__}') and with bounded widths."""

    def get_field(self, field_name, args, kwargs):
        if "." in field_name:
            raise Refused(f"a format field with an attribute ('{{{field_name}}}')")
        return super().get_field(field_name, args, kwargs)

    def format_field(self, value, format_spec):
        _check_spec(format_spec)
        return super().format_field(value, format_spec)


class _Method:
    """A whitelisted method bound to its value (called only through Evaluator)."""

    def __init__(self, obj, name):
        self.obj, self.name = obj, name

    def __call__(self, *args, **kwargs):
        obj, name = self.obj, self.name
        for a in list(args) + list(kwargs.values()):
            _bounded(a)
        if name == "format":
            return _Format().vformat(obj, args, kwargs)
        if name == "join" and args:
            items = list(args[0])
            total = sum(len(i) for i in items if isinstance(i, str)) + len(obj) * max(len(items) - 1, 0)
            if total > MAX_SIZE:
                raise Refused(f"a join of {total} characters (at most {MAX_SIZE})")
            return obj.join(items, *args[1:], **kwargs)
        if name == "replace" and len(args) >= 2 and all(isinstance(a, str) for a in args[:2]):
            old, new = args[:2]
            n = obj.count(old) if old else len(obj) + 1
            if len(obj) + n * (len(new) - len(old)) > MAX_SIZE:
                raise Refused(f"a replace giving more than {MAX_SIZE} characters")
        return getattr(obj, name)(*args, **kwargs)

    def __repr__(self):
        return f"<method {self.name} of {_kind(self.obj)}>"


_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
           ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow,
           ast.BitAnd: operator.and_, ast.BitOr: operator.or_, ast.BitXor: operator.xor,
           ast.LShift: operator.lshift, ast.RShift: operator.rshift}
_UNARY = {ast.UAdd: operator.pos, ast.USub: operator.neg, ast.Not: operator.not_, ast.Invert: operator.invert}
_COMPARE = {ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
            ast.Gt: operator.gt, ast.GtE: operator.ge, ast.Is: operator.is_, ast.IsNot: operator.is_not,
            ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b}
_REFUSED = {ast.Lambda: "a lambda", ast.NamedExpr: "an assignment expression (:=)", ast.Starred: "* unpacking",
            ast.Await: "await", ast.Yield: "yield", ast.YieldFrom: "yield from", ast.MatMult: "the @ operator"}
_CONSTANTS = (int, float, complex, str, bool, type(None))


_NODES = (ast.Expression, ast.Constant, ast.List, ast.Tuple, ast.Set, ast.Dict, ast.Name, ast.Load, ast.Store,
          ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare, ast.IfExp, ast.Subscript, ast.Slice, ast.Attribute,
          ast.Call, ast.keyword, ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp, ast.comprehension,
          ast.JoinedStr, ast.FormattedValue, ast.And, ast.Or, *_BINARY, *_UNARY, *_COMPARE)


def _violation(node):
    """Why `node` alone is outside the grammar, or None."""
    if not isinstance(node, _NODES):
        return f"{_REFUSED.get(type(node), type(node).__name__)} is not allowed in a xacro expression"
    if isinstance(node, ast.Attribute) and node.attr.startswith("__"):
        return f"the attribute '{node.attr}' is not allowed (attributes starting with '__' are refused)"
    if isinstance(node, ast.Name) and node.id.startswith("__"):
        return f"the name '{node.id}' is not allowed (names starting with '__' are refused)"
    if isinstance(node, ast.Constant) and not isinstance(node.value, _CONSTANTS):
        return f"a {_kind(node.value)} literal is not allowed"
    if isinstance(node, ast.keyword) and node.arg is None or isinstance(node, ast.Dict) and None in node.keys:
        return "** unpacking is not allowed"
    if isinstance(node, ast.comprehension) and node.is_async:
        return "async comprehensions are not allowed"
    return None


@functools.lru_cache(maxsize=4096)       # the same texts recur in every call of a macro
def _parse(text):
    """The expression's tree, refused as a whole (even in a branch that would not be taken) when any
    part is outside the grammar; the first such part in reading order is named."""
    tree = ast.parse(text, mode="eval")
    bad, todo = [], [tree]
    while todo:                          # a refused kind of node, not its parts (a lambda, not its arguments)
        n = todo.pop()
        why = _violation(n)
        if why:
            bad.append((getattr(n, "end_lineno", 0), getattr(n, "end_col_offset", 0), why))
        if isinstance(n, _NODES):
            todo += ast.iter_child_nodes(n)
    if bad:
        raise Refused(min(bad)[2])
    return tree.body


class Evaluator:
    """Expressions over `functions` (name -> constant, allowed function or Namespace)."""

    def __init__(self, functions, dotted=()):
        self.functions = dict(functions)
        self.dotted = tuple(dotted)
        allowed = []
        for v in self.functions.values():
            allowed += list(v.members.values()) if isinstance(v, Namespace) else [v]
        self._allowed = {id(f): f for f in allowed if callable(f)}

    def evaluate(self, text, names=None):
        """The value of the expression `text` (SyntaxError for what Python cannot parse)."""
        return _Walk(self, names).run(_parse(text.strip()))

    def allowed(self, fn):
        return isinstance(fn, _Method) or self._allowed.get(id(fn)) is fn


class _Walk:
    def __init__(self, ev, names):
        self.ev, self.names, self.frames, self.steps = ev, names, [], 0

    def run(self, node):
        try:
            return _bounded(self.eval(node))
        except RecursionError:
            raise Refused("an expression nested too deeply") from None

    def eval(self, node):
        self.steps += 1
        if self.steps > MAX_STEPS:
            raise Refused(f"an expression of more than {MAX_STEPS} steps")
        method = getattr(self, "_" + type(node).__name__, None)
        if method is None:
            raise Refused(f"{_REFUSED.get(type(node), type(node).__name__)} is not allowed in a xacro expression")
        return method(node)

    # -- literals and names

    def _Constant(self, node):
        if not isinstance(node.value, _CONSTANTS):
            raise Refused(f"a {_kind(node.value)} literal is not allowed")
        return node.value

    def _List(self, node):
        return _bounded([self.eval(e) for e in node.elts])

    def _Tuple(self, node):
        return _bounded(tuple(self.eval(e) for e in node.elts))

    def _Set(self, node):
        return _bounded({self.eval(e) for e in node.elts})

    def _Dict(self, node):
        if any(k is None for k in node.keys):
            raise Refused("** unpacking is not allowed")
        return _bounded({self.eval(k): self.eval(v) for k, v in zip(node.keys, node.values)})

    def _Name(self, node):
        name = node.id
        if name.startswith("__"):
            raise Refused(f"the name '{name}' is not allowed (names starting with '__' are refused)")
        for frame in reversed(self.frames):
            if name in frame:
                return frame[name]
        if self.names is not None:
            try:
                return self.names(name)
            except KeyError:
                pass
        return self.function(name)

    def function(self, name):
        if name in self.ev.functions:
            return self.ev.functions[name]
        if name == "python":
            raise Refused("'python' (xacro's namespace of Python built-ins) is not available; "
                          "call the listed functions directly, e.g. abs(x), sorted(l)")
        if hasattr(builtins, name):
            raise Refused(f"'{name}' (a Python built-in) is not available in a xacro expression")
        raise NameError(f"name '{name}' is not defined")

    # -- operators

    def _BinOp(self, node):
        op = type(node.op)
        if op not in _BINARY:
            raise Refused(f"{_REFUSED.get(op, op.__name__)} is not allowed")
        a, b = self.eval(node.left), self.eval(node.right)
        if op is ast.Mult:
            for seq, n in ((a, b), (b, a)):
                if isinstance(seq, (str, list, tuple)) and isinstance(n, int) and size(seq) * max(n, 0) > MAX_SIZE:
                    raise Refused(f"a repetition of more than {MAX_SIZE} characters or items")
        if op is ast.Pow and isinstance(a, int) and isinstance(b, int) and b > 0 \
                and max(a.bit_length() - 1, 1) * b > MAX_INT_BITS:
            raise Refused(f"a power of more than {MAX_INT_BITS} bits")
        if op is ast.LShift and isinstance(a, int) and isinstance(b, int) and a.bit_length() + b > MAX_INT_BITS:
            raise Refused(f"a shift to more than {MAX_INT_BITS} bits")
        if op is ast.Mod and isinstance(a, str):
            return _bounded(_printf(a, b))
        return _bounded(_BINARY[op](a, b))

    def _UnaryOp(self, node):
        return _UNARY[type(node.op)](self.eval(node.operand))

    def _BoolOp(self, node):
        value = None
        for v in node.values:
            value = self.eval(v)
            if isinstance(node.op, ast.And) != bool(value):
                return value
        return value

    def _Compare(self, node):
        left = self.eval(node.left)
        result = True
        for op, right in zip(node.ops, node.comparators):
            right = self.eval(right)
            result = _COMPARE[type(op)](left, right)
            if not result:
                return result
            left = right
        return result

    def _IfExp(self, node):
        return self.eval(node.body) if self.eval(node.test) else self.eval(node.orelse)

    # -- subscripts, attributes, calls

    def _Subscript(self, node):
        obj = self.eval(node.value)
        if isinstance(node.slice, ast.Slice):
            s = node.slice
            key = slice(*(None if p is None else self.eval(p) for p in (s.lower, s.upper, s.step)))
        else:
            key = self.eval(node.slice)
        if isinstance(obj, Scope) and isinstance(key, str) and key.isidentifier() and not key.startswith("__"):
            return self._scope(obj, key)
        if not isinstance(obj, (str, list, tuple, dict, range)):
            raise Refused(f"a subscript of a {_kind(obj)} value is not allowed")
        if not isinstance(key, (*_CONSTANTS, tuple, slice)):
            raise Refused(f"a subscript by a {_kind(key)} value is not allowed")
        return obj[key]

    def _Attribute(self, node):
        attr = node.attr
        if attr.startswith("__"):
            raise Refused(f"the attribute '{attr}' is not allowed (attributes starting with '__' are refused)")
        obj = self.eval(node.value)
        if isinstance(obj, Namespace):
            return obj.member(attr)
        if isinstance(obj, Scope):
            return self._scope(obj, attr)
        if isinstance(obj, self.ev.dotted):
            if attr in METHODS[dict]:
                return _Method(obj, attr)
            if attr.startswith("_") or hasattr({}, attr):
                raise Refused(f"the dict method '{attr}' is not available (only {', '.join(sorted(METHODS[dict]))}); "
                              f"read a key of that name as ['{attr}']")
            return getattr(obj, attr)            # the key, or AttributeError naming it
        if attr in _methods_of(obj):
            return _Method(obj, attr)
        raise Refused(f"the attribute '{attr}' of a {_kind(obj)} value is not available")

    def _scope(self, scope, name):
        try:
            return scope.lookup(name)
        except KeyError:
            return self.function(name)

    def _Call(self, node):
        fn = self.eval(node.func)
        if not self.ev.allowed(fn):
            raise Refused(f"calling a {_kind(fn)} value is not allowed (only the listed functions and methods)")
        args = [self.eval(a) for a in node.args]
        kwargs = {}
        for k in node.keywords:
            if k.arg is None:
                raise Refused("** unpacking is not allowed")
            kwargs[k.arg] = self.eval(k.value)
        for v in args + list(kwargs.values()):
            if callable(v) and not self.ev.allowed(v):
                raise Refused(f"passing a {_kind(v)} value to a function is not allowed")
            if not isinstance(v, (map, filter, zip, enumerate, reversed)):
                _bounded(v)
        return _bounded(fn(*args, **kwargs))

    # -- comprehensions and f-strings

    def _each(self, generators, produce):
        """produce() for each binding of the comprehension's `for ... in ... if ...` clauses."""
        frame = {}
        self.frames.append(frame)
        try:
            self._loop(generators, 0, frame, produce)
        finally:
            self.frames.pop()

    def _loop(self, generators, i, frame, produce):
        if i == len(generators):
            produce()
            return
        g = generators[i]
        if g.is_async:
            raise Refused("async comprehensions are not allowed")
        for item in self.eval(g.iter):
            self._bind(g.target, item, frame)
            if all(self.eval(c) for c in g.ifs):
                self._loop(generators, i + 1, frame, produce)

    def _bind(self, target, value, frame):
        if isinstance(target, ast.Name):
            if target.id.startswith("__"):
                raise Refused(f"the name '{target.id}' is not allowed")
            frame[target.id] = value
        elif isinstance(target, (ast.Tuple, ast.List)):
            values = list(value)
            if len(values) != len(target.elts):
                raise ValueError(f"cannot unpack {len(values)} values into {len(target.elts)} names")
            for t, v in zip(target.elts, values):
                self._bind(t, v, frame)
        else:
            raise Refused(f"a comprehension target {type(target).__name__} is not allowed (names only)")

    def _ListComp(self, node):
        out = []
        self._each(node.generators, lambda: out.append(self.eval(node.elt)))
        return _bounded(out)

    def _GeneratorExp(self, node):
        return iter(self._ListComp(node))

    def _SetComp(self, node):
        return _bounded(set(self._ListComp(node)))

    def _DictComp(self, node):
        out = {}
        self._each(node.generators, lambda: out.__setitem__(self.eval(node.key), self.eval(node.value)))
        return _bounded(out)

    def _JoinedStr(self, node):
        return _bounded("".join(str(self.eval(v)) for v in node.values))

    def _FormattedValue(self, node):
        value = _bounded(self.eval(node.value))
        value = {-1: lambda v: v, ord("s"): str, ord("r"): repr, ord("a"): ascii}[node.conversion](value)
        spec = "" if node.format_spec is None else self.eval(node.format_spec)
        _check_spec(spec)
        return format(value, spec)
