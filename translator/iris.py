"""Which strings are IRIs (RFC 3987): the check every IRI of a model passes before it becomes a fact.

A model's IRIs end up in facts (clingo's input), in ir.json, in interface.json and, escaped, in C comments.
JSON-LD processors take any string for an IRI: PyLD keeps one with a NUL or a control character and
silently drops one with a space. Refusing what RFC 3987 refuses (spaces, control characters, <>"{}|\\^`,
a % without two hex digits, a second #, brackets outside the host) names the mistake instead.
"""
import functools
import re
import unicodedata

# RFC 3987 section 2.2
_UCS = ("\u00a0-\ud7ff\uf900-\ufdcf\ufdf0-\uffef"
        + "".join(f"{chr(p << 16)}-{chr((p << 16) + 0xfffd)}" for p in range(1, 14))
        + "\U000e1000-\U000efffd")
_PRIVATE = "\ue000-\uf8ff\U000f0000-\U000ffffd\U00100000-\U0010fffd"
_UNRESERVED = "A-Za-z0-9\\-._~" + _UCS
_SUB = "!$&'()*+,;="
_PCT = "%[0-9A-Fa-f]{2}"
_PCHAR = f"(?:[{_UNRESERVED}{_SUB}:@]|{_PCT})"
_SEGMENT = f"{_PCHAR}*"
_IP_LITERAL = f"\\[(?:[0-9A-Fa-f:.]+|v[0-9A-Fa-f]+\\.[A-Za-z0-9\\-._~{_SUB}:]+)\\]"
_AUTHORITY = (f"(?:(?:[{_UNRESERVED}{_SUB}:]|{_PCT})*@)?"
              f"(?:{_IP_LITERAL}|(?:[{_UNRESERVED}{_SUB}]|{_PCT})*)"
              "(?::[0-9]*)?")
_HIER = f"(?://{_AUTHORITY}(?:/{_SEGMENT})*|/?(?:{_PCHAR}+(?:/{_SEGMENT})*)?)"
_IRI = re.compile(f"[A-Za-z][A-Za-z0-9+\\-.]*:{_HIER}(?:\\?(?:{_PCHAR}|[/?{_PRIVATE}])*)?(?:#(?:{_PCHAR}|[/?])*)?")
# every character some part of an IRI may hold
_ALLOWED = re.compile(f"[{_UNRESERVED}{_SUB}:/?#\\[\\]@%{_PRIVATE}]")


@functools.lru_cache(maxsize=1 << 16)
def iri_problem(text):
    """None when `text` is an IRI; otherwise what is wrong with it, in words."""
    if _IRI.fullmatch(text):
        return None
    for i, ch in enumerate(text):
        if not _ALLOWED.match(ch):
            return f"it contains {describe(ch)} at character {i + 1}"
    pct = re.search(f"%(?![0-9A-Fa-f]{{2}})", text)
    if pct:
        return f"a '%' at character {pct.start() + 1} is not followed by two hex digits"
    if not re.match(r"[A-Za-z][A-Za-z0-9+\-.]*:", text):
        return "it has no scheme (such as https:)"
    if text.count("#") > 1:
        return "it has a '#' after the '#' of its fragment"
    return "brackets [ ] or its authority are out of place (RFC 3987 syntax)"


def bad_character(text):
    """The first character of `text` that no part of an IRI may hold, or None."""
    return next((ch for ch in text if not _ALLOWED.match(ch)), None)


def describe(ch):
    """A character as a reader can see it: 'x', a space, or U+000A (LINE FEED)."""
    if ch == " ":
        return "a space"
    name = unicodedata.name(ch, "") or {"\n": "LINE FEED", "\r": "CARRIAGE RETURN", "\t": "TAB",
                                         "\0": "NUL"}.get(ch, "a control character")
    if unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp", "Zs"):
        return f"U+{ord(ch):04X} ({name})"
    return f"'{ch}'"


def shown(text, limit=160):
    """`text` with control and other invisible characters escaped (\\n, \\u0000), for a message."""
    out = "".join(c if c.isprintable() and c != "\\" else c.encode("unicode_escape").decode("ascii") for c in text)
    return out if len(out) <= limit else out[:limit] + "..."
