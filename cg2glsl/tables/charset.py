"""Comment text on targets whose character set is ASCII.

GLSL before 4.20 and GLSL ES 1.00 allow only ASCII, even in comments; GLSL
4.20+ and ES 3.00 allow any UTF-8 character in a comment. Where ASCII is
required, a comment keeps its meaning: `©` -> `(c)`, `é` -> `e` (Unicode
NFKD, combining marks dropped), the rest by the table below; what neither
knows becomes `?`.
"""
from __future__ import annotations

import re

# anything but printable ASCII, tab and newline (a regex scan: comment text is checked per target)
_NOT_PLAIN = re.compile(r"[^\x20-\x7e\t\n]")

# Characters NFKD leaves alone (or turns into something unhelpful), spelled in ASCII.
ASCII_SPELLING = {
    "©": "(c)", "®": "(R)", "™": "(TM)", "℗": "(P)",
    "«": "<<", "»": ">>", "‹": "<", "›": ">",
    "“": '"', "”": '"', "„": '"', "‟": '"', "‘": "'", "’": "'", "‚": "'", "‛": "'", "′": "'", "″": '"',
    "–": "-", "—": "--", "―": "--", "‐": "-", "‑": "-", "−": "-", "…": "...",
    "×": "x", "÷": "/", "±": "+/-", "·": ".", "•": "*", "°": " deg", "µ": "u", "¬": "!", "¦": "|",
    "⁄": "/", "∕": "/", "≤": "<=", "≥": ">=", "≠": "!=", "≈": "~=", "∞": "inf", "√": "sqrt",
    "→": "->", "←": "<-", "↔": "<->", "⇒": "=>", "⇐": "<=",
    "ß": "ss", "æ": "ae", "Æ": "AE", "œ": "oe", "Œ": "OE", "ø": "o", "Ø": "O", "đ": "d", "Đ": "D",
    "ł": "l", "Ł": "L", "þ": "th", "Þ": "Th", "ð": "d", "Ð": "D", "ı": "i", "ħ": "h", "Ħ": "H",
    "€": "EUR", "£": "GBP", "¥": "JPY", "¢": "c", "§": "S", "¶": "P", "¡": "!", "¿": "?",
    "\u00a0": " ", "\u2009": " ", "\u200b": "", "\ufeff": "",
}


def ascii_text(text: str) -> str:
    """`text` in printable ASCII (tabs and newlines kept)."""
    if _NOT_PLAIN.search(text) is None:
        return text
    out = []
    for c in text:
        if c.isascii():
            out.append(c if c.isprintable() or c in "\t\n" else "?")
        elif c in ASCII_SPELLING:
            out.append(ASCII_SPELLING[c])
        else:
            import unicodedata           # only for non-ASCII text (~0.3 ms of a cold start otherwise)
            base = "".join(d for d in unicodedata.normalize("NFKD", c) if not unicodedata.combining(d))
            if "\u2044" in base and out and out[-1][-1:].isdigit():
                base = " " + base                  # 1½ -> 1 1/2, not 11/2
            base = "".join(ASCII_SPELLING.get(d, d) for d in base)
            out.append(base if base and base.isascii() and base.isprintable() else _greek(c))
    return "".join(out)


def _greek(c: str) -> str:
    """Greek letters by name (shader comments use them for angles and weights): α -> alpha, Σ -> Sigma."""
    import unicodedata
    name = unicodedata.name(c, "")
    for prefix, case in (("GREEK SMALL LETTER ", str.lower), ("GREEK CAPITAL LETTER ", str.capitalize)):
        if name.startswith(prefix) and name[len(prefix):].isalpha():
            return case(name[len(prefix):])
    return "?"


def utf8_text(text: str) -> str:
    """`text` for a UTF-8 comment: every printable character kept; controls and invisible format
    characters (bidirectional overrides could make the comment read differently from the code) as `?`."""
    if _NOT_PLAIN.search(text) is None:
        return text
    import unicodedata
    return "".join(c if c.isprintable() or c in "\t\n" else " " if unicodedata.category(c) == "Zs" else "?"
                   for c in text)
