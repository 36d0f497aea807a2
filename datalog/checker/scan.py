"""The tokenizer of the rule language."""

from .errors import AGGS, Reject


def scan(text, fname):
    """Tokens (kind, value, line, start, end). Comments and whitespace dropped."""
    toks = []
    i, n, line = 0, len(text), 1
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
