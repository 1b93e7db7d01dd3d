"""Small helpers shared by the tests."""
from __future__ import annotations

from pathlib import Path

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render


TESTS = Path(__file__).resolve().parent


def snapshot_and_error_inputs() -> list[Path]:
    """Every program the snapshot and diagnostics tests read (tests/in, tests/errors)."""
    return sorted((TESTS / "in").glob("*.cg")) + sorted((TESTS / "errors").glob("*.cg"))


def outcome_with(decline: str, targets: list[str], reflection: bool = False):
    """An `outcome` for the lazy-declaration tests: the translations of an entry to `targets` (one to the
    first before, where not `last`, so that these are a working copy's too), with their diagnostics;
    `eager` patches sema's `decline` method to decline every declaration (everything declared at once)."""
    def outcome(text, path, entry, stage, last, eager, monkeypatch):
        from cg2glsl.sema import check
        with monkeypatch.context() as m:
            if eager:
                m.setattr(check._Checker, decline, lambda self, item: False)
            src = Source(text, path)
            if not last:
                src.translate_targets(entry, targets[:1], stage=stage)
            rs = src.translate_targets(entry, targets, stage=stage, last=last)
        return [(r.glsl, *((r.reflection,) if reflection else ()), [str(d) for d in r.diagnostics]) for r in rs]
    return outcome


def same_lazy_and_eager(path: Path, outcome, monkeypatch) -> None:
    """`outcome(text, path, entry, stage, last, eager, monkeypatch)` alike declared lazily and eagerly, for
    every entry point of the file at `path` (its `main` where it has none found)."""
    from cg2glsl.check.discover import entry_points
    from cg2glsl.diagnostics import Sink
    from cg2glsl.preprocess import read_text
    text = read_text(path.read_bytes())
    module = Source(text, str(path)).parse(Sink())
    entries = (entry_points(module) if module is not None else []) or [("main", None)]
    for entry, stage in entries:
        lazy = outcome(text, str(path), entry, stage, False, False, monkeypatch)
        assert lazy == outcome(text, str(path), entry, stage, False, True, monkeypatch), entry


def translate(src: str, entry: str = "main", target: str = "330", stage: str | None = None, path="t.cg"):
    return Source(src, path).translate(entry, stage=stage, target=target)


def errors_of(result) -> str:
    return "\n".join(render(d, result.line_map, default_file=result.path) for d in result.diagnostics)


def body_of(glsl: str, function: str) -> str:
    """The text of one function's body in generated GLSL (for one-line expectations)."""
    lines = glsl.split("\n")
    for i, l in enumerate(lines):
        if l.split("(")[0].split()[-1:] == [function] and i + 1 < len(lines) and lines[i + 1] == "{":
            out = []
            for l2 in lines[i + 2:]:
                if l2 == "}":
                    break
                out.append(l2.strip())
            return "\n".join(out)
    raise AssertionError(f"no function {function} in\n{glsl}")


# ---- one-line expression checks, in sqlglot's validate_all manner -------------------------------

# Uniforms every checked expression may use (Cg name -> Cg type).
ENV = {
    "x": "float", "y": "float", "z": "float", "t": "float",
    "u2": "float2", "v2": "float2", "u3": "float3", "v3": "float3", "n3": "float3",
    "a": "float4", "b": "float4", "c": "float4",
    "h": "half", "h3": "half3", "fx": "fixed",
    "i": "int", "j": "int", "i2": "int2", "i3": "int3", "k4": "int4",
    "p": "bool", "q": "bool", "p3": "bool3",
    "M": "float4x4", "N": "float3x3", "A": "float2x3", "B": "float3x2",
    "s1": "sampler1D", "s2": "sampler2D", "s3": "sampler3D", "sc": "samplerCUBE", "sr": "samplerRECT",
}


class Error:
    """Expected outcome: translation fails with a diagnostic containing `text`."""

    def __init__(self, text: str = ""):
        self.text = text

    def __repr__(self):
        return f"Error({self.text!r})"


def expr_program(expr: str, rtype: str, env: dict | None = None) -> str:
    env = {**ENV, **(env or {})}
    uniforms = "\n".join(f"uniform {ty} {name};" for name, ty in env.items() if name in _words(expr))
    return (f"{uniforms}\n\nfloat4 main(float4 cg_in : TEXCOORD0) : COLOR\n{{\n"
            f"  {rtype} r = {expr};\n  return cg_in;\n}}\n")


def _words(text: str) -> set[str]:
    import re
    return set(re.findall(r"[A-Za-z_]\w*", text))


def glsl_expr(expr: str, target: str = "330", rtype: str = "float4", env: dict | None = None):
    """The GLSL of `rtype r = expr;` in a fragment program, or the diagnostics when it fails."""
    r = translate(expr_program(expr, rtype, env), target=target, stage="fragment")
    if not r.ok:
        return Error(errors_of(r))
    body = body_of(r.glsl, "main_").split("\n")
    line = next(l for l in body if " r = " in l)
    return line.split(" r = ", 1)[1].rstrip(";")


def check_expr(expr: str, expected: dict, rtype: str = "float4", env: dict | None = None):
    """Assert the translation of `expr` per target: {target: "glsl text" or Error("message part")}."""
    failures = []
    for target, want in expected.items():
        got = glsl_expr(expr, target, rtype, env)
        if isinstance(want, Error):
            if not isinstance(got, Error) or want.text not in got.text:
                failures.append(f"[{target}] expected an error containing {want.text!r}, got {got!r}")
        elif isinstance(got, Error):
            failures.append(f"[{target}] expected {want!r}, got errors:\n{got.text}")
        elif got != want:
            failures.append(f"[{target}] expected {want!r}\n{' ' * (len(target) + 3)}got      {got!r}")
    assert not failures, f"{expr}:\n" + "\n".join(failures)


def tree(root) -> dict:
    """Every path under `root` with what it is and holds (links and FIFOs not followed): compare
    before and after a command to prove nothing outside its intended outputs changed."""
    import os
    import stat
    out = {}
    for dirpath, dirs, files in os.walk(root):
        for name in dirs + files:
            p = os.path.join(dirpath, name)
            st = os.lstat(p)
            rel = os.path.relpath(p, root)
            if stat.S_ISREG(st.st_mode):
                with open(p, "rb") as fh:
                    out[rel] = ("file", fh.read(), stat.S_IMODE(st.st_mode), st.st_mtime_ns)
            elif stat.S_ISLNK(st.st_mode):
                out[rel] = ("link", os.readlink(p))
            else:
                out[rel] = (stat.S_IFMT(st.st_mode), stat.S_IMODE(st.st_mode))
    return out
