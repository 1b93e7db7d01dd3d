"""Mutations of real shaders: tokens and lines deleted, duplicated, swapped; random bytes and tokens inserted.

`mutate(text, rng)` applies one to four mutations chosen with `rng` (a
random.Random) and returns the new text; the same seed gives the same text.
"""
from __future__ import annotations

import os
import random
import re
import tomllib
from pathlib import Path

TOKEN = re.compile(r"[A-Za-z_]\w*|\d+(?:\.\d*)?(?:[eE][-+]?\d+)?[fhx]?|\S")
VOCAB = ["{", "}", "(", ")", "[", "]", ";", ",", ".", ":", "?", "=", "+=", "#", "##", "\\", "\"", "'", "/*", "*/",
         "//", "float4", "struct", "typedef", "uniform", "in", "out", "inout", "return", "if", "else", "for", "while",
         "do", "discard", "sampler2D", "tex2D", "mul", "POSITION", "COLOR", "TEXCOORD0", "main", "#define X X X",
         "#include \"x.cg\"", "#if 1", "#endif", "#else", "#line 99999999", "#pragma", "\n", "1e99999", "0x",
         "1.0.0", "float4x4", "half", "fixed", "bool", "int", "packed", "const", "static", "<", ">", "<<", ">>",
         "asm", "template", "interface", "register(c0)", "..", "...", "-", "!", "~", "&&", "||", "++", "--",
         "\t", "\x00", "\ufeff", "\u00e9"]

EXAMPLES = Path(os.environ.get("CG2GLSL_CG_EXAMPLES", "/usr/share/doc/nvidia-cg-doc/examples/OpenGL"))
ROOT = Path(__file__).resolve().parents[2]
LIBRETRO = ROOT.parent / "shared" / "corpora" / "libretro-dev"
ENTRY = re.compile(r"\b(main_vertex|main_fragment)\s*\(")


def seeds() -> list[tuple[str, str, str | None, str]]:
    """(path, entry, stage, text) of every real shader to mutate: NVIDIA's examples (when installed),
    original_cg/, and libretro's shader library (../shared/corpora/libretro-dev, when present): each
    of its main_vertex / main_fragment entries, read in place so its #includes resolve."""
    out = []
    manifest = tomllib.loads((ROOT / "tests/corpus/nvidia_examples.toml").read_text())
    if EXAMPLES.is_dir():
        for p in manifest["program"]:
            if p["kind"] == "cg" and p["stage"] in ("vertex", "fragment"):
                f = EXAMPLES / p["file"]
                if f.is_file():
                    out.append((str(f), p["entry"], p["stage"], f.read_text(errors="replace")))
    for f in sorted((ROOT / "original_cg").glob("*.cg")):
        out.append((str(f), "main", None, f.read_text(errors="replace")))
    if LIBRETRO.is_dir():
        for f in sorted(LIBRETRO.rglob("*.cg")):
            text = f.read_text(errors="replace")
            for entry in dict.fromkeys(ENTRY.findall(text)):
                out.append((str(f), entry, "vertex" if entry == "main_vertex" else "fragment", text))
    return out


def _tokens(text: str) -> list[tuple[int, int]]:
    return [m.span() for m in TOKEN.finditer(text)]


def mutate(text: str, rng: random.Random) -> str:
    for _ in range(rng.randint(1, 4)):
        text = _one(text, rng)
    return text


def _one(text: str, rng: random.Random) -> str:
    op = rng.randrange(9)
    if op <= 3:
        toks = _tokens(text)
        if not toks:
            return text + rng.choice(VOCAB)
        a, b = toks[rng.randrange(len(toks))]
        if op == 0:                          # delete a token
            return text[:a] + text[b:]
        if op == 1:                          # duplicate a token
            return text[:b] + " " + text[a:b] + text[b:]
        if op == 2:                          # swap two tokens
            c, d = toks[rng.randrange(len(toks))]
            if c < a:
                (a, b), (c, d) = (c, d), (a, b)
            if c < b:
                return text
            return text[:a] + text[c:d] + text[b:c] + text[a:b] + text[d:]
        return text[:a] + rng.choice(VOCAB) + text[a:]    # insert a token
    lines = text.split("\n")
    i = rng.randrange(len(lines))
    if op == 4:                              # delete a line
        del lines[i]
    elif op == 5:                            # duplicate a line
        lines.insert(i, lines[i])
    elif op == 6:                            # swap two lines
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 7:                            # random bytes, read the way the CLI reads a file
        pos = rng.randint(0, len(text))
        junk = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        return text[:pos] + junk.decode("latin-1") + text[pos:]
    else:                                    # truncate
        return text[:rng.randint(0, len(text))]
    return "\n".join(lines)
