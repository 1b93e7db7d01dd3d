"""`cg2glsl check`: discovery, configuration, formats, exit codes, parallel runs, hostile files."""
from __future__ import annotations

import json
import os
import re
import tempfile
import xml.etree.ElementTree as ET

import pytest
from click.testing import CliRunner

from cg2glsl.check import check
from cg2glsl.check.discover import entry_points
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink
from cg2glsl.syntax.parser import parse

from conftest import needs_glslang

VERT_FRAG = """\
struct V2F { float4 pos : POSITION; float4 color : COLOR0; float2 uv : TEXCOORD0; };
struct App { float4 pos : POSITION; float2 uv : TEXCOORD0; };

float4 shade(V2F IN) { return IN.color * 0.5; }

V2F vs(App IN, uniform float4x4 mvp) {
    V2F OUT;
    OUT.pos = mul(mvp, IN.pos);
    OUT.color = float4(IN.uv, 0, 1);
    OUT.uv = IN.uv;
    return OUT;
}

float4 fs(V2F IN, uniform sampler2D tex : TEXUNIT0) : COLOR {
    return tex2D(tex, IN.uv) * shade(IN);
}
"""
GOOD = "float4 main(float4 c : COLOR) : COLOR { return c; }\n"
BAD = "float4 main(float4 c : COLOR) : COLOR {\n    return c +;\n}\n"
BOMB = "\n".join(["#define A0 x"] + [f"#define A{i + 1} A{i} A{i}" for i in range(30)]
                 + ["float4 main() : COLOR { return A30; }", ""])


def entries(text):
    return entry_points(parse(Source(text, "t.cg").pre.text, Sink()))


def run(args, cwd):
    old = os.getcwd()
    os.chdir(cwd)
    try:
        return CliRunner().invoke(check, [str(a) for a in args], catch_exceptions=False)
    finally:
        os.chdir(old)


@pytest.fixture
def project(tmp_path):
    (tmp_path / "shaders").mkdir()
    (tmp_path / "shaders" / "pair.cg").write_text(VERT_FRAG)
    (tmp_path / "shaders" / "good.cg").write_text(GOOD)
    return tmp_path


# ---------------------------------------------------------------- discovery

def test_discovery_finds_entries_not_helpers():
    assert entries(VERT_FRAG) == [("vs", None), ("fs", None)]


def test_discovery_named_entries_and_uniform_only_functions():
    text = ("float4 lighting(uniform float4 k) { return k; }\n"
            "float4 main_fragment(float4 c) : COLOR { return c; }\n"
            "void main_vertex(float4 p : POSITION, out float4 o : POSITION) { o = p; }\n")
    assert entries(text) == [("main_fragment", "fragment"), ("main_vertex", "vertex")]


def test_discovery_finds_geometry_and_tessellation_programs():
    text = ("TRIANGLE void gs(AttribArray<float4> p : POSITION) { }\n" + GOOD +
            "gp5tcp PATCH_4 void main(in int id : CONTROLPOINT_ID) { }\n"
            "gp5tep QUADS PATCH_4 void main(in float2 uv : UV, out float4 o : POSITION) { o = uv.xyxy; }\n")
    assert entries(text) == [("gs", "geometry"), ("main", None), ("main", "tess_control"), ("main", "tess_eval")]


def test_discovery_through_typedef():
    text = "struct A { float4 p : POSITION; }; typedef A B;\nvoid v(B IN, out float4 o : COLOR0) { o = IN.p; }\n"
    assert [e for e, _ in entries(text)] == ["v"]


# ---------------------------------------------------------------- runs, exit codes

@needs_glslang
def test_clean_project_passes(project):
    r = run([], project)
    assert r.exit_code == 0, r.output
    assert re.search(r"cg2glsl check passed: 2 files, 9 checks: 9 ok, 0 failed", r.output), r.output


@needs_glslang
def test_one_bad_file_does_not_stop_the_others(project):
    (project / "shaders" / "a_bad.cg").write_text(BAD)
    r = run(["--format", "json"], project)
    assert r.exit_code == 1
    doc = json.loads(r.output)
    by = {os.path.basename(f["path"]): f for f in doc["files"]}
    assert not by["a_bad.cg"]["ok"] and by["good.cg"]["ok"] and by["pair.cg"]["ok"]
    (issue,) = by["a_bad.cg"]["issues"]
    assert issue["line"] == 2 and issue["column"] == 15 and "expected" in issue["message"]


@needs_glslang
def test_text_format_prints_compiler_diagnostics_once(project):
    (project / "shaders" / "a_bad.cg").write_text(BAD)
    r = run(["shaders/a_bad.cg"], project)
    assert r.exit_code == 1
    lines = r.output.splitlines()
    assert lines[0].startswith("shaders/a_bad.cg:2:15: error: syntax error: unexpected ';'; expected ")
    assert lines[1].endswith("|     return c +;") and lines[2].strip().endswith("^")
    assert r.output.count("error: syntax error") == 1
    assert "FAILED" in lines[-1]


@needs_glslang
def test_semantic_error_in_all_targets_prints_once(project):
    (project / "t.cg").write_text("float4 main(float4 c : COLOR) : COLOR { return d; }\n")
    r = run(["t.cg"], project)
    assert r.exit_code == 1 and r.output.count("undeclared") == 1, r.output


def test_usage_errors_exit_2(project, tmp_path):
    assert run(["--target", "999"], project).exit_code == 2
    empty = tmp_path / "empty"
    empty.mkdir()
    r = run([], empty)
    assert r.exit_code == 2 and "no .cg files" in r.output


def test_missing_validator_exits_3(project, monkeypatch):
    monkeypatch.setenv("CG2GLSL_GLSLANG", "/nonexistent/glslangValidator")
    r = run([], project)
    assert r.exit_code == 3 and "does not exist or is not executable" in r.output
    monkeypatch.delenv("CG2GLSL_GLSLANG")
    monkeypatch.setenv("PATH", "/nonexistent")
    r = run([], project)
    assert r.exit_code == 3 and "glslangValidator not found" in r.output
    assert run(["--no-validate"], project).exit_code == 0


# ---------------------------------------------------------------- configuration

@needs_glslang
def test_cg2glsl_toml_per_file_rules(project):
    (project / "shaders" / "defs.cg").write_text(
        "float4 shade(float4 c : COLOR) : COLOR { return c * SCALE; }\n"
        "float4 other(float4 c : COLOR) : COLOR { return c; }\n")
    (project / "cg2glsl.toml").write_text(
        'targets = ["330"]\n'
        '[[file]]\nmatch = "shaders/defs.cg"\nentries = ["shade"]\ntargets = ["300es"]\n'
        'defines = { SCALE = "2.0" }\n'
        '[[file]]\nmatch = "good.cg"\nskip = true\n')
    doc = json.loads(run(["--format", "json"], project).output)
    by = {os.path.basename(f["path"]): f for f in doc["files"]}
    assert "good.cg" not in by
    assert [(c["entry"], c["target"]) for c in by["defs.cg"]["cases"]] == [("shade", "300es")]
    assert {c["target"] for c in by["pair.cg"]["cases"]} == {"330"}
    assert doc["ok"]


@needs_glslang
def test_pyproject_table_and_entry_override(project):
    (project / "pyproject.toml").write_text('[project]\nname = "x"\n[tool.cg2glsl]\ntargets = "110"\n'
                                            'paths = ["shaders"]\n')
    doc = json.loads(run(["--format", "json", "--entry", "fs"], project).output)
    cases = [(os.path.basename(f["path"]), c["entry"], c["target"]) for f in doc["files"] for c in f["cases"]]
    assert ("pair.cg", "fs", "110") in cases and all(e == "fs" for _, e, _ in cases)


def test_include_root_in_config_and_on_the_command_line(project):
    (project / "common.inc").write_text("#define K 2.0\n")
    (project / "shaders" / "up.cg").write_text('#include "../common.inc"\n'
                                               "float4 main(float4 c : COLOR) : COLOR { return c * K; }\n")
    opts = ["--format", "json", "--no-validate", "-t", "330"]
    doc = json.loads(run(opts + ["shaders/up.cg"], project).output)
    assert doc["ok"]          # no root: found beside the including file's folder, as cgc finds it
    (project / "cg2glsl.toml").write_text('include-root = "shaders"\n')
    r = run(opts + ["shaders/up.cg"], project)
    assert r.exit_code == 1 and "resolves outside the include root" in r.output
    r = run(opts + ["--include-root", ".", "shaders/up.cg"], project)
    assert r.exit_code == 0, r.output


def test_uniform_defaults_in_config_and_on_the_command_line(project):
    (project / "shaders" / "d.cg").write_text("float4 tint = { 1, 0.5, 0.25, 1 };\n"
                                              "float4 main() : COLOR { return tint; }\n")
    opts = ["--no-validate", "-t", "300es", "shaders/d.cg"]
    r = run(opts, project)
    assert r.exit_code == 0 and "uniform 'tint' with a default becomes a constant" in r.output, r.output
    (project / "cg2glsl.toml").write_text('uniform-defaults = "uniform"\n')
    r = run(opts, project)
    assert "initializer of uniform 'tint' dropped" in r.output, r.output
    r = run(opts + ["--uniform-defaults", "const"], project)
    assert "becomes a constant" in r.output and "dropped" not in r.output, r.output
    (project / "cg2glsl.toml").write_text('uniform-defaults = "zero"\n')
    r = run(opts, project)
    assert r.exit_code == 2 and "'uniform-defaults' must be" in r.output


def test_bad_config_is_a_usage_error(project):
    (project / "cg2glsl.toml").write_text('targets = ["330"]\ntargetz = 1\n')
    r = run([], project)
    assert r.exit_code == 2 and "unknown key 'targetz'" in r.output


# ---------------------------------------------------------------- formats

@needs_glslang
def test_junit_format(project):
    (project / "shaders" / "a_bad.cg").write_text(BAD)
    out = project / "report.xml"
    r = run(["--format", "junit", "-o", out], project)
    assert r.exit_code == 1
    suite = ET.parse(out).getroot().find("testsuite")
    cases = suite.findall("testcase")
    assert int(suite.get("tests")) == len(cases) == 10
    assert int(suite.get("failures")) == 1 and int(suite.get("errors")) == 0
    failed = [c for c in cases if c.find("failure") is not None]
    assert failed[0].get("classname").endswith("a_bad.cg") and "2:15" in failed[0].find("failure").text
    assert any(c.get("name") == "fs (fragment, GLSL 300es)" for c in cases)


@needs_glslang
def test_github_format(project):
    (project / "shaders" / "a_bad.cg").write_text(BAD)
    r = run(["--format", "github"], project)
    assert r.exit_code == 1
    first = r.output.splitlines()[0]
    assert first.startswith("::error file=shaders/a_bad.cg,line=2,col=15,title=cg2glsl syntax::syntax error")
    assert r.output.count("::error") == 1


def test_github_escaping():
    from cg2glsl.check.report import _gh_data, _gh_prop
    assert _gh_data("a%b\nc") == "a%25b%0Ac"
    assert _gh_prop("x:y,z") == "x%3Ay%2Cz"


# ---------------------------------------------------------------- parallel, time limit, link, render

def _stable(output):
    doc = json.loads(output)
    doc["summary"].pop("seconds")
    for f in doc["files"]:
        f.pop("seconds")
        for c in f["cases"]:
            c.pop("seconds")
    return doc


@needs_glslang
def test_jobs_give_the_same_report_in_the_same_order(project):
    for i in range(5):
        (project / "shaders" / f"g{i}.cg").write_text(GOOD if i % 2 else BAD)
    one = run(["--format", "json", "--jobs", "1"], project)
    three = run(["--format", "json", "--jobs", "3"], project)
    assert one.exit_code == three.exit_code == 1
    assert _stable(one.output) == _stable(three.output)


@needs_glslang
def test_a_hanging_file_times_out_and_the_rest_is_checked(project, tmp_path, monkeypatch):
    private = tmp_path / "tmp"
    private.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(private))
    (project / "shaders" / "bomb.cg").write_text(BOMB)
    # Without its expansion budget the bomb runs for minutes (workers are forked, so they see the patch):
    # the timeout stops it, and a limit of seconds leaves the good files room on a loaded machine.
    from cg2glsl import preprocess
    monkeypatch.setattr(preprocess, "MAX_EXPANSION_TOKENS", 10**12)
    monkeypatch.setattr(preprocess, "MAX_PREPROCESS_SECONDS", 3600.0)
    r = run(["--format", "json", "--timeout", "6", "--jobs", "2"], project)
    assert r.exit_code == 1
    doc = json.loads(r.output)
    by = {os.path.basename(f["path"]): f for f in doc["files"]}
    (issue,) = by["bomb.cg"]["issues"]
    assert issue["code"] == "timeout" and "longer than 6 s" in issue["message"]
    assert by["good.cg"]["ok"] and by["pair.cg"]["ok"]
    assert doc["summary"]["timeouts"] == 1
    assert list(private.iterdir()) == []


@needs_glslang
def test_link_pairs_the_files_vertex_and_fragment(project):
    doc = json.loads(run(["--format", "json", "--link", "shaders/pair.cg"], project).output)
    links = [c for c in doc["files"][0]["cases"] if c["kind"] == "link"]
    assert [(c["entry"], c["target"], c["ok"]) for c in links] == [
        ("vs+fs", "110", True), ("vs+fs", "330", True), ("vs+fs", "300es", True)]


@pytest.fixture
def gl():
    from cg2glsl.render import harness
    try:
        harness.get_context()
    except harness.RenderUnavailable as e:
        pytest.skip(str(e))


@needs_glslang
@pytest.mark.render
def test_link_reports_a_mismatch(project, gl):
    (project / "m.cg").write_text(
        "void vs(float4 p : POSITION, out float4 o : POSITION) { o = p; }\n"
        "float4 fs(float4 c : COLOR0) : COLOR { return c; }\n")
    r = run(["--format", "json", "--link", "-t", "110", "m.cg"], project)
    doc = json.loads(r.output)
    (link,) = [c for c in doc["files"][0]["cases"] if c["kind"] == "link"]
    assert not link["ok"] and r.exit_code == 1
    assert "do not link" in link["issues"][0]["message"]


@needs_glslang
@pytest.mark.render
def test_render_smoke_frame(project, gl):
    doc = json.loads(run(["--format", "json", "--render", "shaders/good.cg"], project).output)
    renders = [c for c in doc["files"][0]["cases"] if c["kind"] == "render"]
    assert len(renders) == 3 and all(c["ok"] for c in renders)


def test_unreadable_and_oversized_files(project, monkeypatch):
    from cg2glsl.check import runner
    monkeypatch.setattr(runner, "MAX_SOURCE_BYTES", 10)
    doc = json.loads(run(["--format", "json", "--no-validate", "--timeout", "0"], project).output)
    assert all(f["issues"][0]["code"] == "limit" and "larger than 10 bytes" in f["issues"][0]["message"]
               for f in doc["files"])


REJECTED = "float4 main(float4 c : COLOR, uniform float4 reject_me) : COLOR { return c * reject_me; }\n"
# A glslangValidator that rejects any shader naming reject_me (at its line) and passes the others,
# in glslangValidator's own output format: which file a verdict belongs to is only told by the name line.
REJECTING_VALIDATOR = r'''#!{python}
import sys
bad = False
for name in sys.argv[1:]:
    lines = open(name).read().split("\n")
    hits = [i + 1 for i, l in enumerate(lines) if "reject_me" in l]
    print(name)
    if hits:
        bad = True
        print(f"ERROR: 0:{{hits[0]}}: 'reject_me' : rejected by the test validator")
        print("ERROR: 1 compilation errors.  No code generated.")
    print()
sys.exit(2 if bad else 0)
'''


def test_batched_validation_keeps_each_verdict_with_its_file(project, tmp_path, monkeypatch):
    """Files are validated many to a glslangValidator process, part of them while the last files are still
    being checked (runner._EarlyValidation): each rejection must stay with its own file and entry."""
    import sys
    from cg2glsl.check import runner
    tool = tmp_path / "glslangValidator"
    tool.write_text(REJECTING_VALIDATOR.format(python=sys.executable))
    tool.chmod(0o755)
    monkeypatch.setenv("CG2GLSL_GLSLANG", str(tool))
    rejected = {f"f{i}.cg" for i in (1, 6, 7)}
    for i in range(8):
        (project / "shaders" / f"f{i}.cg").write_text(REJECTED if f"f{i}.cg" in rejected else GOOD)
    claimed = []
    start = runner._EarlyValidation.start

    def spy(self, done):
        start(self, done)
        claimed.append(len(self.claimed))
    monkeypatch.setattr(runner._EarlyValidation, "start", spy)
    docs = {jobs: run(["--format", "json", "--target", "330,110", "--jobs", jobs], project) for jobs in ("1", "2", "3")}
    assert claimed and max(claimed) >= 1          # --jobs 2 and 3 validated some files before the last was done
    for r in docs.values():
        assert r.exit_code == 1
        doc = json.loads(r.output)
        failed = {os.path.basename(f["path"]) for f in doc["files"] if not f["ok"]}
        assert failed == rejected
        for f in doc["files"]:
            if os.path.basename(f["path"]) in rejected:
                assert [(c["target"], c["ok"]) for c in f["cases"]] == [("330", False), ("110", False)]
                for c in f["cases"]:
                    (issue,) = c["issues"]
                    assert "rejected by the test validator" in issue["message"] and issue["code"] == "internal"
                    assert issue["line"] == 1 and issue["file"].endswith(os.path.basename(f["path"]))
    assert _stable(docs["1"].output) == _stable(docs["2"].output) == _stable(docs["3"].output)


def test_check_file_pauses_the_collector_and_gives_it_back(project, monkeypatch):
    """check_file pauses the cyclic GC for a file (its tree lives until the file is done) and
    collects each entry's cycles itself: the collector is on again afterwards, even after a bug."""
    import gc
    from cg2glsl.check import runner
    seen = []
    collect = gc.collect
    monkeypatch.setattr(gc, "collect", lambda *a: seen.append((gc.isenabled(), a)) or collect(*a))
    rep = runner.check_file(runner.Job(str(project / "shaders" / "pair.cg"), ["330"], validate=False))
    assert rep.ok and [c.entry for c in rep.cases] == ["vs", "fs"]
    assert gc.isenabled() and seen == [(False, (0,))]        # after vs, not after the last entry

    def bug(job, rep):
        assert not gc.isenabled()
        raise RuntimeError("boom")
    monkeypatch.setattr(runner, "_check", bug)
    rep = runner.check_file(runner.Job("x.cg", ["330"]))
    assert rep.issues[0].code == "internal" and "boom" in rep.issues[0].message and gc.isenabled()
