"""The only ways text reaches generated C: three escapers (comment text, string literal content, identifier),
kinlog's own C fragments and numbers, each a str subclass that says where it may be printed.

The template environment (codegen/emit.py) prints nothing else: `finalize` refuses a plain str, so a
template that prints a model's text without one of these fails to render instead of emitting it, and
every rendered file is checked (`seal`): comment text inside a comment, string content inside a string
literal, and none of what C's translation phases 1-2 would turn into something else (trigraphs, a
backslash before a newline, control characters, non-ASCII).
"""
import bisect
import json
import math
import re


class CText(str):
    """Text safe to print in generated C at the places its subclass says."""
    __slots__ = ()


class Comment(CText):
    """The inside of a /* */ comment: no comment delimiter, no trigraph, printable ASCII, no trailing
    backslash; other characters as JSON escapes (\\n, \\u00e9)."""
    __slots__ = ()


class String(CText):
    """The inside of a C string literal: every quote, backslash, ? and non-printable byte escaped."""
    __slots__ = ()


class Identifier(CText):
    """A C identifier: [A-Za-z_][A-Za-z0-9_]*, not a keyword. Safe anywhere: as code, in a comment, in a
    string, in CMake and pkg-config files."""
    __slots__ = ()


class Code(CText):
    """C kinlog wrote: a fragment of identifiers, numbers and operators (code(), number()), or what a
    template or macro rendered from its own text and finalized values (joined())."""
    __slots__ = ()


class UnescapedText(TypeError):
    """A template printed a value that no escaper produced: a kinlog bug, never the model's fault."""


# -- comment text ---------------------------------------------------------------------------------------
_SHORT = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
# two characters that must not be adjacent in a comment: */ ends it, /* is a warning (-Wcomment), ??x a
# trigraph (??/ is a backslash, and a backslash before a newline joins lines)
_BREAK = {("*", "/"), ("/", "*"), ("?", "?")}
_PRINTABLE = re.compile(r"[\x20-\x7e]*")


def comment(text):
    """Text for the inside of a /* */ comment. Printable ASCII stays as it is, so ordinary names and IRIs
    print unchanged; a newline, tab or carriage return becomes \\n, \\t, \\r and any other character
    its JSON escape (\\u0000, \\u00e9, surrogate pairs beyond the BMP); a `*/`, `/*` or `??` gets a
    backslash between its two characters; a final backslash becomes \\u005c. Idempotent:
    comment(comment(x)) == comment(x), so escaped pieces may be joined and the line escaped again."""
    if isinstance(text, Comment):
        return text
    text = str(text)
    if _PRINTABLE.fullmatch(text) and not _needs_break(text) and not text.endswith("\\"):
        return Comment(text)
    out = []
    for ch in text:
        piece = ch if "\x20" <= ch <= "\x7e" else _SHORT.get(ch) or json.dumps(ch, ensure_ascii=True)[1:-1]
        if out and (out[-1][-1], piece[0]) in _BREAK:
            out.append("\\")
        out.append(piece)
    s = "".join(out)
    if s.endswith("\\"):
        s = s[:-1] + "\\u005c"
    return Comment(s)


def _needs_break(text):
    return "*/" in text or "/*" in text or "??" in text


def comment_lines(lines):
    return [comment(line) for line in lines]


_JOINER = re.compile(r"[\n\x20-\x7e]*")


def comment_join(pieces, sep):
    """comment(piece) for each piece, joined by kinlog's `sep`, which may hold a newline (a comment that
    continues on the next line, " * " and all); ValueError when the result is not comment text."""
    s = sep.join(comment(p) for p in pieces)
    if not _JOINER.fullmatch(s) or _needs_break(s) or "\\\n" in s or s.endswith("\\"):
        raise ValueError(f"not comment text: {s[:200]!r}")
    return Comment(s)


# -- string literal content -----------------------------------------------------------------------------
def string(text, printf=False):
    """Text for the inside of a C string literal ("..."): `"`, `\\` and `?` escaped (no trigraph can
    form), newline, tab and carriage return as \\n, \\t, \\r, every other byte outside printable ASCII
    (its UTF-8 encoding) as a three-digit octal escape, which no following character can extend.
    printf=True: for a printf format, `%` doubled (a NUL, which would end the format, is refused)."""
    if printf and "\0" in str(text):
        raise ValueError("a printf format cannot hold a NUL")
    out = []
    for b in str(text).encode("utf-8", "surrogatepass"):
        ch = chr(b)
        if ch in '"\\?':
            out.append("\\" + ch)
        elif ch in _SHORT:
            out.append(_SHORT[ch])
        elif 0x20 <= b <= 0x7e:
            out.append("%%" if printf and ch == "%" else ch)
        else:
            out.append(f"\\{b:03o}")
    return String("".join(out))


# -- identifiers ----------------------------------------------------------------------------------------
KEYWORDS = frozenset("""auto break case char const continue default do double else enum extern float for goto if
    inline int long register restrict return short signed sizeof static struct switch typedef union unsigned
    void volatile while _Alignas _Alignof _Atomic _Bool _Complex _Generic _Imaginary _Noreturn
    _Static_assert _Thread_local asm typeof""".split())
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def identifier(text):
    """`text` as a C identifier; ValueError when it is not one (a keyword included). Identifiers are
    derived, never escaped: codegen/names.py makes them from IRIs."""
    if isinstance(text, Identifier):
        return text
    s = str(text)
    if not _IDENT.fullmatch(s) or s in KEYWORDS:
        raise ValueError(f"not a C identifier: {s!r}")
    return Identifier(s)


def upper(text):
    """The `upper` filter of the templates: an identifier stays one (FN_H from fn)."""
    if isinstance(text, Identifier):
        return Identifier(text.upper())
    return str(text).upper()            # plain text: refused when printed


# -- kinlog's own C ----------------------------------------------------------------------------------------
# a fragment is code: identifiers, numbers, operators, brackets, braces, ; and whitespace (newlines for a
# multi-line statement). Nothing that starts a comment, string, character constant, preprocessor line,
# escape, trigraph or universal character name.
_CODE = re.compile(r"[A-Za-z0-9_ \n()\[\]{}+\-*/%<>=!&|^~.,;:]*")
_CODE_BAD = re.compile(r"/\*|\*/|//")


def code(text):
    """A C fragment kinlog wrote (a lowered operand, an expression of literals, a statement); ValueError
    when it holds anything else."""
    if type(text) is Code or type(text) is Identifier:
        return text
    s = str(text)
    if _CODE.fullmatch(s) is None or ("/" in s and _CODE_BAD.search(s)):
        raise ValueError(f"not a C fragment kinlog writes: {s[:200]!r}")
    return Code(s)


def code_tree(value):
    """`value` with every plain str in it (through dicts, lists and tuples) as code(); ints, floats and
    CText as they are. For the lowered steps: all of a step is code made from IR identifiers. The
    strings are checked together, one match for a whole step (a 1000-joint solver has 100,000)."""
    leaves = []
    out = _as_code(value, leaves)
    if leaves:
        code("\n".join(leaves))            # a newline between them: no pair of strings forms a // or */
    return out


# Code objects of the strings code_tree met, shared: a 1000-joint ABA's steps hold 84,000 strings, 24,000
# of them distinct, and making a str subclass copies the text (checked each time, made once)
_SHARED = {}


def _as_code(value, leaves):
    kind = type(value)
    if kind is str:
        leaves.append(value)
        out = _SHARED.get(value)
        if out is None:
            if len(_SHARED) > 1 << 17:
                _SHARED.clear()
            out = _SHARED[value] = Code(value)
        return out
    if kind is dict:
        return {k: _as_code(v, leaves) for k, v in value.items()}
    if kind is list:
        return [_as_code(v, leaves) for v in value]
    if kind is tuple:
        return tuple(_as_code(v, leaves) for v in value)
    if isinstance(value, str) and not isinstance(value, CText):     # a str subclass (a clingo constant)
        leaves.append(value)
        return Code(value)
    return value


class Build(CText):
    """A line's worth of kinlog's own CMake or pkg-config text (a find_package call, link flags, source
    paths): no newline, quote, backslash, # or ;, so it cannot start a comment or split an argument."""
    __slots__ = ()


_BUILD = re.compile(r"[A-Za-z0-9_ ${}<>:./+\-=()]*")


def build(text):
    if isinstance(text, (Build, Identifier)):
        return text
    s = str(text)
    if not _BUILD.fullmatch(s):
        raise ValueError(f"not build-file text kinlog writes: {s[:200]!r}")
    return Build(s)


def number(x):
    """A double as a C literal: repr (round-trips exactly); a non-finite value has no C99 literal and is
    refused (translator and IR refuse such constants with the model element first)."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"non-finite constant {x!r} has no C literal")
    return Code(repr(x))


def joined(parts):
    """Jinja2's concat (Environment.concat): what a template or macro renders, from template text and
    finalized values only, is C (kinlog's code with the escaped values in place)."""
    return Code("".join(parts))


# -- the template environment's output hook -----------------------------------------------------------
# Comment and string values are printed between markers (private-use characters, which no escaper lets
# through), so that `seal` can check that each lies inside a comment or string literal of the finished
# file; the markers are removed there.
_OPEN = {Comment: "\ue000", String: "\ue002"}
_CLOSE = {Comment: "\ue001", String: "\ue003"}
_MARKS = re.compile("[\ue000-\ue003]")


def finalize(value):
    """Environment.finalize: the value of every {{ ... }} passes here. CText and integers are printed;
    anything else (a plain str above all) raises UnescapedText."""
    kind = type(value)
    if kind is Code or kind is Identifier or kind is Build:
        return value
    if kind in _OPEN:
        return _OPEN[kind] + value + _CLOSE[kind]
    if kind is int or isinstance(value, CText) or (isinstance(value, int) and not isinstance(value, bool)):
        return value
    raise UnescapedText(f"a template printed {type(value).__name__} {str(value)[:120]!r}, which no escaper "
                        "of codegen/c_text.py produced (comment, string, identifier, code, number)")


# C, after the markers are gone: printable ASCII and newlines only, no trigraph (??), no line splice
_C_BAD = re.compile(r"[^\n\x20-\x7e]|\?\?|\\\n")
_NOT_TEXT = re.compile(r"[^\n\x20-\x7e]")
# the lexical elements that contain comment or string text (others cannot hold a marker)
_C_LEX = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:[^"\\\n]|\\.)*"|\'(?:[^\'\\\n]|\\.)*\'', re.S)
# build files (CMake, pkg-config): printable ASCII, newlines
_BUILD_BAD = re.compile(r"[^\n\x20-\x7e]")


def seal(text, language="c"):
    """A rendered file checked and without its markers: every comment value inside one /* */ comment,
    every string value inside one string literal; then nothing C would translate behind the reader's
    back. language "build": a CMake or pkg-config file, which holds identifiers and kinlog's own text
    only (no comment or string values). Raises UnescapedText (a kinlog bug) otherwise."""
    if any(m in text for m in "\ue000\ue001\ue002\ue003"):
        if language != "c":
            raise UnescapedText("comment or string text in a build file")
        _check_places(text)
        text = _MARKS.sub("", text)
    bad = None
    if language != "c":
        bad = _BUILD_BAD.search(text)
    elif _NOT_TEXT.search(text) or "??" in text or "\\\n" in text:      # a third of one alternation's time
        bad = _C_BAD.search(text)
    if bad:
        line = text.count("\n", 0, bad.start()) + 1
        raise UnescapedText(f"generated {language} line {line} holds {bad.group()!r}: "
                            f"{text.splitlines()[line - 1][:200]!r}")
    return text


def _check_places(text):
    """Each marked value lies inside one token of its kind: a comment value in a /* */ comment, a string
    value in a string literal."""
    tokens = [(m.start(), m.end(), m.group()[:2]) for m in _C_LEX.finditer(text)]
    starts = [t[0] for t in tokens]
    for m in re.finditer("[\ue000\ue002]", text):
        opener = m.group()
        start, what = ("/*", "comment") if opener == "\ue000" else ('"', "string literal")
        close = text.find(chr(ord(opener) + 1), m.end())
        i = bisect.bisect_right(starts, m.start()) - 1
        if i < 0 or not tokens[i][0] < m.start() < tokens[i][1] or not tokens[i][2].startswith(start):
            raise UnescapedText(f"{what} text printed outside a {what}: {text[m.start():m.start() + 200]!r}")
        if close < 0 or close >= tokens[i][1] or _MARKS.search(text, m.end(), close):
            raise UnescapedText(f"{what} text runs across the end of a {what}: {text[m.start():m.start() + 200]!r}")
