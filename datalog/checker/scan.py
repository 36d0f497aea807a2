"""The tokenizer of the rule language."""

import re

from .errors import AGGS, Reject

# scan's fast path, for an ASCII text: one expression a token (1 a newline, 2 blanks, 3 a number, 4 a word,
# 5 a two-character punctuator, 6 an unsupported operator, 7 a one-character punctuator, 8 a string's
# characters, its escapes \" \\ \n). What it does not match (a comment, a string with another escape or
# no end on its line, any other character) is read by scan_chars, the character-by-character scanner.
_TOKEN = re.compile(r"(\n)|([ \t\r]+)|([0-9]+)|([A-Za-z_#][A-Za-z0-9_']*)|(:-|!=|<=|>=|\.\.)|(\*\*|==)|"
                    r'([(),.;:{}=<>+\-*/\\])|"((?:[^"\\\n]|\\["\\n])*)"')
_ESCAPE = re.compile(r"\\(.)")


def scan(text, fname):
    """Tokens (kind, value, line, start, end). Comments and whitespace dropped."""
    if not text.isascii():
        return scan_chars(text, fname)
    toks = []
    i, n, line = 0, len(text), 1
    match = _TOKEN.match
    while i < n:
        m = match(text, i)
        if m is None:                   # a comment, a string or a character no token starts with
            j = _end_of_other(text, i)
            toks += [(k, v, ln, a + i, b + i) for k, v, ln, a, b in scan_chars(text[i:j], fname, line)[:-1]]
            line += text.count("\n", i, j)
            i = j
            continue
        g, j = m.lastindex, m.end()
        if g == 1:
            line += 1
        elif g == 3:
            toks.append(("num", int(m.group(3)), line, i, j))
        elif g == 4:
            w = m.group(4)
            c = w[0]
            if "a" <= c <= "z":
                kind = "id"
            elif "A" <= c <= "Z":
                kind = "var"
            else:                       # '_' or '#': the reference's reading (anon, _Var, _id, directives)
                kind = scan_chars(w, fname, line)[0][0]
            toks.append((kind, w, line, i, j))
        elif g == 6:
            raise Reject(f"{fname}:{line}: unsupported operator {m.group(6)}")
        elif g == 8:
            v = m.group(8)
            toks.append(("str", _ESCAPE.sub(_unescape, v) if "\\" in v else v, line, i, j))
        elif g != 2:
            toks.append(("p", m.group(g), line, i, j))
        i = j
    toks.append(("eof", None, line, n, n))
    return toks


def _unescape(m):
    return "\n" if m.group(1) == "n" else m.group(1)


def _end_of_other(text, i):
    """Where what starts at i and no token of _TOKEN does ends: a block comment past its close, a line
    comment at its newline, a string past its closing quote (or at its line's end, unterminated), any
    other character after it."""
    n = len(text)
    if text.startswith("%*", i):
        j = text.find("*%", i + 2)
        return n if j < 0 else j + 2
    if text[i] == "%":
        j = text.find("\n", i)
        return n if j < 0 else j
    if text[i] == '"':
        j = i + 1
        while j < n and text[j] not in '"\n':
            j += 2 if text[j] == "\\" else 1
        return min(j + 1, n)
    return i + 1


def scan_chars(text, fname, line=1):
    """scan, character by character, from line `line` (any text: the reference of scan's fast path)."""
    toks = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c in " \t\r":
            i += 1
        elif c == "%":
            if text.startswith("%*", i):
                j = text.find("*%", i + 2)
                if j < 0:
                    raise Reject(f"{fname}:{line}: unterminated block comment")
                line += text.count("\n", i, j)
                i = j + 2
            else:
                j = text.find("\n", i)
                i = n if j < 0 else j
        elif c == '"':
            j = i + 1
            buf = []
            while True:
                if j >= n or text[j] == "\n":
                    raise Reject(f"{fname}:{line}: unterminated string")
                ch = text[j]
                if ch == '"':
                    break
                if ch == "\\":
                    e = text[j + 1] if j + 1 < n else ""
                    if e not in ('"', "\\", "n"):
                        raise Reject(f"{fname}:{line}: unsupported escape \\{e}")
                    buf.append("\n" if e == "n" else e)
                    j += 2
                else:
                    buf.append(ch)
                    j += 1
            toks.append(("str", "".join(buf), line, i, j + 1))
            i = j + 1
        elif c.isdigit():
            j = i
            while j < n and text[j].isdigit():
                j += 1
            toks.append(("num", int(text[i:j]), line, i, j))
            i = j
        elif c.isalpha() or c == "_" or c == "#":
            j = i + 1
            while j < n and (text[j].isalnum() or text[j] in "_'"):
                j += 1
            w = text[i:j]
            if c == "#":
                if w not in AGGS + ("#show", "#const", "#program", "#inf", "#sup"):
                    raise Reject(f"{fname}:{line}: unsupported directive {w}")
                kind = "dir"
            else:
                core = w.lstrip("_")
                if not core:
                    kind = "anon" if w == "_" else None
                elif core[0].isupper():
                    kind = "var"
                elif core[0].islower():
                    kind = "id"
                else:
                    kind = None
                if kind is None:
                    raise Reject(f"{fname}:{line}: bad identifier {w!r}")
            toks.append((kind, w, line, i, j))
            i = j
        else:
            two = text[i:i + 2]
            if two in (":-", "!=", "<=", ">="):
                toks.append(("p", two, line, i, i + 2))
                i += 2
            elif two == "..":
                toks.append(("p", two, line, i, i + 2))
                i += 2
            elif two in ("**", "=="):
                raise Reject(f"{fname}:{line}: unsupported operator {two}")
            elif c in "(),.;:{}=<>+-*/\\":
                toks.append(("p", c, line, i, i + 1))
                i += 1
            else:
                raise Reject(f"{fname}:{line}: unexpected character {c!r}")
    toks.append(("eof", None, line, n, n))
    return toks
