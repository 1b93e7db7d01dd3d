"""Hostile input: every limit stops it quickly with a clear message, never a traceback, a hang or a lost file."""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import textwrap
import time

import pytest

from cg2glsl.compiler import Source, attach_validation
from cg2glsl.diagnostics import Sink
from cg2glsl.preprocess import MAX_INCLUDE_DEPTH, MAX_SOURCE_BYTES
from cg2glsl.tools import glslang

from conftest import needs_glslang

FRAG = "float4 main(float4 c : COLOR) : COLOR {{ {body} }}\n"


def _errors(r):
    return [d for d in r.diagnostics if d.is_error]


def _translate(text, path="t.cg", **kw):
    return Source(text, path, **kw).translate_targets("main", ["330"])[0]


# ---------------------------------------------------------------- syntax errors: several, capped

def test_several_syntax_errors_reported_and_recovered():
    text = textwrap.dedent("""\
        float4 f(float4 x) { return x +; }
        float4 g(float4 x) { float4 y = x * ; return y; }
        float4 main(float4 c : COLOR) : COLOR { return c ) ; }
        """)
    r = _translate(text)
    msgs = [d.message for d in _errors(r)]
    assert len(msgs) == 3, msgs
    assert all("expected" in m for m in msgs), msgs


def test_syntax_errors_are_capped():
    text = "".join(f"float4 f{i}(float4 x) {{ return x +; }}\n" for i in range(200)) + FRAG.format(body="return c;")
    r = Source(text, "t.cg").translate("main", max_errors=10)
    errs = _errors(r)
    assert 10 <= len(errs) <= 12
    assert any("too many errors" in d.message for d in errs)


def test_implicit_truncation_warns():
    r = _translate(FRAG.format(body="float3 v = c; return float4(v, 1);"))
    assert r.ok
    assert any("implicit truncation" in d.message for d in r.diagnostics if not d.is_error)


# ---------------------------------------------------------------- internal errors say so

def test_internal_error_names_the_bug_and_the_input(monkeypatch):
    from cg2glsl.glsl import writer

    def boom(self):
        raise KeyError("boom")
    monkeypatch.setattr(writer.Writer, "write", boom)
    r = _translate(FRAG.format(body="return c;"), path="hostile.cg")
    (d,) = _errors(r)
    assert d.code == "internal"
    assert d.message.startswith("internal compiler error: KeyError")
    assert any("bug in cg2glsl" in n and "hostile.cg" in n for n in d.notes)


# ---------------------------------------------------------------- preprocessor limits

def test_include_cycle_stops_with_depth_message(tmp_path):
    (tmp_path / "a.cg").write_text('#include "b.cg"\n')
    (tmp_path / "b.cg").write_text('#include "a.cg"\n')
    main = tmp_path / "main.cg"
    main.write_text('#include "a.cg"\n' + FRAG.format(body="return c;"))
    t = time.perf_counter()
    r = _translate(main.read_text(), str(main))
    assert time.perf_counter() - t < 10
    msgs = " ".join(d.message for d in _errors(r))
    assert f"nested more than {MAX_INCLUDE_DEPTH} levels deep" in msgs and "include cycle" in msgs


def test_include_outside_the_include_root_is_refused(tmp_path):
    secret = tmp_path / "secret.cg"
    secret.write_text("float4 leaked;\n")
    src = tmp_path / "src"
    src.mkdir()
    main = src / "main.cg"
    main.write_text('#include "../secret.cg"\n' + FRAG.format(body="return c;"))
    r = _translate(main.read_text(), str(main), include_root=str(src))
    assert not r.ok
    assert any('"../secret.cg" resolves outside the include root' in d.message for d in _errors(r))
    # an -I folder does not widen the root
    r = _translate(main.read_text(), str(main), include_dirs=[str(tmp_path)], include_root=str(src))
    assert not r.ok


def test_absolute_include_outside_the_root_is_refused(tmp_path):
    main = tmp_path / "main.cg"
    main.write_text('#include "/etc/passwd"\n' + FRAG.format(body="return c;"))
    r = _translate(main.read_text(), str(main), include_root=str(tmp_path))
    assert any("/etc/passwd" in d.message and "outside the include root" in d.message for d in _errors(r))


def test_expansion_budget_stops_a_wide_macro(monkeypatch):
    # The real budget (8e6 characters) takes pcpp ~40 s to reach (reported to the lead, /tmp/fuzzbugs/05.cg);
    # the mechanism and its message are the same with a smaller one.
    import cg2glsl.preprocess as pp
    monkeypatch.setattr(pp, "MAX_EXPANDED_CHARS", 20_000)
    lines = ["#define A0 x"] + [f"#define A{i + 1} A{i} A{i} A{i} A{i} A{i} A{i} A{i} A{i} A{i} A{i}"
                                for i in range(3)]
    text = "\n".join(lines + ["float4 main() : COLOR { return 0; }"] + ["A3"] * 30)
    t = time.perf_counter()
    r = _translate(text)
    assert time.perf_counter() - t < 10
    assert any("macro expansion exceeds 20000 characters" in d.message for d in _errors(r)), [d.message for d in r.diagnostics]


BOMB = "\n".join(["#define A0 x"] + [f"#define A{i + 1} A{i} A{i}" for i in range(30)]
                 + ["float4 main() : COLOR { return A30; }"])


def test_macro_bomb_terminates_quickly_with_a_clear_message():
    code = ("import sys; from cg2glsl.compiler import Source; "
            "s = Source(sys.stdin.read(), 'bomb.cg'); "
            "print('|'.join(d.message for d in s.pre_diags))")
    try:
        p = subprocess.run([sys.executable, "-c", code], input=BOMB, capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail("a 30-level macro bomb did not finish within 30 s (it stops at the 10 s budget)")
    assert "macro expansion" in p.stdout


def test_source_size_limit():
    big = "//" + "x" * (MAX_SOURCE_BYTES + 1) + "\n" + FRAG.format(body="return c;")
    r = _translate(big)
    assert [d.message for d in _errors(r)] == [f"source is larger than {MAX_SOURCE_BYTES} bytes"]


def test_included_file_size_limit(tmp_path):
    (tmp_path / "big.cg").write_text("//" + "x" * (MAX_SOURCE_BYTES + 1) + "\n")
    main = tmp_path / "main.cg"
    main.write_text('#include "big.cg"\n' + FRAG.format(body="return c;"))
    r = _translate(main.read_text(), str(main))
    assert not r.ok and any("big.cg" in d.message for d in _errors(r))


# ---------------------------------------------------------------- nesting: no RecursionError anywhere

def test_5000_nested_parentheses():
    r = _translate(FRAG.format(body="return " + "(" * 5000 + "c" + ")" * 5000 + ";"))
    assert r.ok or any(d.code == "limit" for d in _errors(r))


@pytest.mark.parametrize("name,body", [
    ("binary", "return " + "c + " * 5000 + "c;"),
    ("unary", "return " + "-" * 5000 + "c;"),
    ("calls", "return " + "sin(" * 3000 + "c" + ")" * 3000 + ";"),
    ("ternary", "return " + "c.x > 0 ? c : " * 3000 + "c;"),
    ("ifs", "float4 r = c; " + "if (c.x > 0) { " * 3000 + "r = r * 2;" + " }" * 3000 + " return r;"),
    ("ifs-without-braces", "float4 r = c; " + "if (c.x > 0) " * 3000 + "r = r * 2; return r;"),
])
def test_deep_nesting_is_a_limit_diagnostic(name, body, monkeypatch):
    from cg2glsl.sema.check import _Checker
    monkeypatch.setattr(_Checker, "MAX_DEPTH", 200)     # the real limit (20,000) is costly to reach in a test
    t = time.perf_counter()
    r = _translate(FRAG.format(body=body))
    assert time.perf_counter() - t < 20
    errs = _errors(r)
    assert errs and all(d.code == "limit" for d in errs), [d.message for d in errs]
    assert any("nested more than 200 deep" in d.message for d in errs)


def test_deep_statements_say_statements(monkeypatch):
    from cg2glsl.sema.check import _Checker
    monkeypatch.setattr(_Checker, "MAX_DEPTH", 200)
    r = _translate(FRAG.format(body="float4 r = c; " + "if (c.x > 0) { " * 3000 + "r = r * 2;" + " }" * 3000
                               + " return r;"))
    assert any("statements nested more than" in d.message for d in _errors(r))


@pytest.mark.parametrize("name,body", [
    ("sum of 10,000 terms", "return " + "c + c - " * 5000 + "c;"),
    ("1,000 nested parentheses", "return " + "(c + " * 1000 + "c" + ")" * 1000 + ";"),
    ("1,000 nested blocks", "float4 r = c; " + "{ r = r * 0.5; " * 1000 + "}" * 1000 + " return r;"),
    ("1,000 nested ifs", "float4 r = c; " + "if (r.x > 0) { r = r * 2; " * 1000 + "}" * 1000 + " return r;"),
])
def test_ordinary_deep_code_translates(name, body):
    """Deeper than Python's default recursion limit: translated in a deep thread (compiler.deep_call)."""
    r = _translate(FRAG.format(body=body))
    assert r.ok, [d.message for d in r.diagnostics]
    assert sys.getrecursionlimit() < 100_000          # raised only while the deep thread ran


@pytest.mark.parametrize("depth,parses", [(150, 1), (1000, 1)])
def test_deeply_bracketed_code_is_parsed_once(depth, parses, monkeypatch):
    """Nesting the default recursion limit cannot take goes to the deep thread at once: no first
    attempt that parses and checks half the program and fails (1,000 nested blocks parsed once)."""
    import cg2glsl.syntax.parser as P
    calls = []
    real = P.parse
    monkeypatch.setattr(P, "parse", lambda text, sink: calls.append(1) or real(text, sink))
    r = _translate(FRAG.format(body="float4 r = c; " + "{ r = r * 0.5; " * depth + "}" * depth + " return r;"))
    assert r.ok and len(calls) == parses


def test_beyond_the_limit_in_the_deep_thread_is_a_limit_diagnostic(monkeypatch):
    from cg2glsl.sema.check import _Checker
    monkeypatch.setattr(_Checker, "MAX_DEPTH", 3000)    # above the default recursion limit: the deep path
    r = _translate(FRAG.format(body="return " + "c + " * 4000 + "c;"))
    errs = _errors(r)
    assert errs and all(d.code == "limit" for d in errs), [d.message for d in errs]
    assert any("expression nested more than 3000 deep" in d.message for d in errs)


def test_5000_nested_blocks_are_a_limit_diagnostic(monkeypatch):
    from cg2glsl.sema.check import _Checker
    monkeypatch.setattr(_Checker, "MAX_DEPTH", 200)
    r = _translate(FRAG.format(body="{" * 5000 + "}" * 5000 + " return c;"))
    errs = _errors(r)
    assert errs and all(d.code == "limit" for d in errs)
    assert any("statements nested more than 200 deep" in d.message for d in errs)


# ---------------------------------------------------------------- glslangValidator: timeout, missing

@pytest.fixture
def sleepy_validator(tmp_path, monkeypatch):
    script = tmp_path / "glslangValidator"
    script.write_text("#!/bin/sh\nexec sleep 30\n")
    script.chmod(0o755)
    monkeypatch.setenv("CG2GLSL_GLSLANG", str(script))
    return script


def test_validator_timeout_is_a_clear_error(sleepy_validator):
    r = _translate(FRAG.format(body="return c;"))
    assert r.ok
    t = time.perf_counter()
    (v,) = glslang.validate_many([(r.stage, r.glsl)], timeout=1)
    assert time.perf_counter() - t < 5
    attach_validation(r, v)
    assert not r.ok
    assert [d.message for d in _errors(r)] == ["glslangValidator timed out after 1 s"]


def test_validator_timeout_leaves_no_temp_files(sleepy_validator, tmp_path, monkeypatch):
    private = tmp_path / "tmp"          # a temp dir of our own: other runs may share the system one
    private.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(private))
    (v,) = glslang.validate_many([("fragment", "#version 330\nvoid main() {}\n")], timeout=1)
    assert "timed out" in v.failure
    assert list(private.iterdir()) == []


def test_missing_validator_on_path(monkeypatch):
    monkeypatch.delenv("CG2GLSL_GLSLANG", raising=False)
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(glslang.ValidatorMissing, match="glslangValidator not found"):
        glslang.validate_many([("fragment", "void main() {}\n")])


def test_validator_env_pointing_nowhere_is_missing(monkeypatch):
    monkeypatch.setenv("CG2GLSL_GLSLANG", "/nonexistent/glslangValidator")
    with pytest.raises(glslang.ValidatorMissing):
        glslang.validate_many([("fragment", "void main() {}\n")])


# ---------------------------------------------------------------- the invariant

@needs_glslang
@pytest.mark.parametrize("program", [
    FRAG.format(body="return c;"),
    FRAG.format(body="float3 v = c.xyz * 2; return float4(normalize(v), 1);"),
    "void main(float4 p : POSITION, uniform float4x4 m, out float4 o : POSITION) { o = mul(m, p); }\n",
])
def test_every_successful_translation_validates(program):
    rs = Source(program, "t.cg").translate_targets("main", ["110", "120", "330", "450", "300es"])
    ok = [r for r in rs if r.ok]
    assert ok
    for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
        attach_validation(r, v)
        assert r.ok, [d.message for d in r.diagnostics]


@needs_glslang
def test_glsl_that_fails_validation_is_an_internal_error():
    r = _translate(FRAG.format(body="return c;"))
    attach_validation(r, glslang.validate(r.stage, r.glsl.replace("void main", "void main_broken(")))
    errs = _errors(r)
    assert not r.ok and errs and all(d.code == "internal" for d in errs)
    assert errs[0].message.startswith("internal error: GLSL 330 validation failed")
    assert any("this is a cg2glsl bug" in n for n in errs[0].notes)


@needs_glslang
def test_missing_return_of_struct_still_validates():
    src = ("struct Out { float4 color : COLOR; };\n"
           "Out main(float4 color : COLOR) { Out OUT; OUT.color = color; }\n")
    r = _translate(src)
    attach_validation(r, glslang.validate(r.stage, r.glsl))
    assert r.ok, [d.message for d in r.diagnostics]


@pytest.mark.parametrize("seed", range(4))
def test_the_bracket_scan_finds_the_deepest_nesting(seed):
    """compiler._nesting picks the brackets out of the encoded text: whatever else a text holds (letters
    of other scripts, emoji, a lone surrogate), its answer is a plain walk's over the characters."""
    import random
    from cg2glsl.compiler import DIRECT_DEEP_NESTING, _nesting
    rng = random.Random(seed)
    other = ["a", " ", "\n", "é", "中", "\U0001F600", "\udc80", "//"]
    for size in (10, 2 * DIRECT_DEEP_NESTING + 1, 5000):
        for _ in range(20):
            depth = rng.randrange(size)
            chars = ["([{"[rng.randrange(3)] for _ in range(depth)] + [")]}"[rng.randrange(3)] for _ in range(depth)]
            chars += [rng.choice(other) for _ in range(size)] + [rng.choice("()[]{}") for _ in range(size // 3)]
            if rng.random() < 0.5:
                rng.shuffle(chars)
            text = "".join(chars)
            level = best = 0
            for c in text:
                level += (c in "([{") - (c in ")]}")
                best = max(best, level)
            brackets = sum(c in "()[]{}" for c in text)
            assert _nesting(text) == (best if brackets > 2 * DIRECT_DEEP_NESTING else brackets // 2)
