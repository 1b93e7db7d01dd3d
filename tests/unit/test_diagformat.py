"""Diagnostics for editors and CI: --diagnostics-format json|sarif (SARIF checked against the official
2.1.0 schema, tests/data/), --color and NO_COLOR, the include chain in every format, check's summary."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from cg2glsl.cli import main
from cg2glsl.diagformat import colorize, use_color

from conftest import needs_glslang

SCHEMA = json.loads((Path(__file__).resolve().parents[1] / "data/sarif-schema-2.1.0.json").read_text())
HEADER = "float4 shade(float2 uv) { return float4(uv, nope, 1); }\n"
MAIN = '#include "lib/shade.cgh"\nfloat4 main(float2 uv : TEXCOORD0) : COLOR { return shade(uv); }\n'
GOOD = "float4 main(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 0, 1); }\n"
BROKEN_PP = "#if\nfloat4 main() : COLOR { return 1; }\n"


def valid_sarif(text: str) -> dict:
    import jsonschema
    doc = json.loads(text)
    jsonschema.Draft4Validator(SCHEMA, format_checker=jsonschema.FormatChecker()).validate(doc)
    return doc


@pytest.fixture
def proj(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib/shade.cgh").write_text(HEADER)
    (tmp_path / "a.cg").write_text(MAIN)
    (tmp_path / "good.cg").write_text(GOOD)
    return tmp_path


def cli(*args, env=None):
    return CliRunner(env=env).invoke(main, list(args), catch_exceptions=False)


def test_text_shows_the_include_chain(proj):
    r = cli("translate", "a.cg", "--no-validate")
    assert r.exit_code == 1
    assert r.stderr.startswith("In file included from a.cg:1:\nlib/shade.cgh:1:45: error: undeclared identifier 'nope'")


def test_json_diagnostics(proj):
    r = cli("translate", "a.cg", "--no-validate", "--diagnostics-format", "json")
    assert r.exit_code == 1
    doc = json.loads(r.stderr)
    assert doc["version"] == 1 and doc["tool"] == "cg2glsl"
    [d] = doc["diagnostics"]
    assert (d["severity"], d["code"], d["file"], d["line"], d["column"], d["end_column"]) == \
        ("error", "type", "lib/shade.cgh", 1, 45, 49)
    assert d["message"] == "undeclared identifier 'nope'"
    assert d["includes"] == [{"file": "a.cg", "line": 1}]
    assert d["rendered"].startswith("In file included from a.cg:1:\n")


def test_sarif_from_translate_is_valid_and_points_at_the_header(proj):
    r = cli("translate", "a.cg", "good.cg", "--out-dir", "o", "--no-validate", "--diagnostics-format", "sarif")
    assert r.exit_code == 1
    doc = valid_sarif(r.stderr)
    run = doc["runs"][0]
    assert run["tool"]["driver"]["name"] == "cg2glsl"
    [res] = run["results"]
    assert res["level"] == "error" and res["ruleId"] == "type"
    assert run["tool"]["driver"]["rules"][res["ruleIndex"]]["id"] == "type"
    loc = res["locations"][0]["physicalLocation"]
    assert loc["artifactLocation"]["uri"] == "lib/shade.cgh"
    assert loc["region"] == {"startLine": 1, "startColumn": 45, "endColumn": 49}
    [rel] = res["relatedLocations"]
    assert rel["physicalLocation"]["artifactLocation"]["uri"] == "a.cg"
    assert rel["physicalLocation"]["region"] == {"startLine": 1}
    assert not (proj / "o").exists()


def test_sarif_with_no_findings_is_valid(proj):
    r = cli("translate", "good.cg", "--no-validate", "--diagnostics-format", "sarif", "-o", "x.frag")
    assert r.exit_code == 0
    assert valid_sarif(r.stderr)["runs"][0]["results"] == []


@needs_glslang
def test_sarif_from_validate(proj):
    (proj / "bad.frag").write_text("#version 330 core\nout vec4 c;\nvoid main() { c = nope; }\n")
    r = cli("validate", "bad.frag", "a.cg", "--diagnostics-format", "sarif")
    assert r.exit_code == 1
    res = valid_sarif(r.stderr)["runs"][0]["results"]
    assert {x["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] for x in res} == \
        {"bad.frag", "lib/shade.cgh"}
    glsl = next(x for x in res if x["ruleId"] == "glsl")
    assert glsl["locations"][0]["physicalLocation"]["region"] == {"startLine": 3}


def test_sarif_from_check_with_a_preprocessor_failure(proj):
    (proj / "pp.cg").write_text(BROKEN_PP)
    r = cli("check", "a.cg", "good.cg", "pp.cg", "--no-validate", "--no-config", "--format", "sarif",
            "-o", "report.sarif")
    assert r.exit_code == 1
    doc = valid_sarif((proj / "report.sarif").read_text())
    uris = sorted(x["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] for x in doc["runs"][0]["results"])
    assert uris == ["lib/shade.cgh", "pp.cg"]           # one result per place, not one per target
    assert "1 file failed before translation" in r.stderr


def test_check_text_summary_counts_files_that_failed_before_translation(proj):
    for i in range(3):
        (proj / f"pp{i}.cg").write_text(BROKEN_PP)
    r = cli("check", ".", "--no-validate", "--no-config")
    assert r.exit_code == 1
    last = r.stdout.strip().splitlines()[-1]
    assert "5 files, 6 checks: 3 ok, 3 failed, 3 files failed before translation" in last
    doc = json.loads(cli("check", ".", "--no-validate", "--no-config", "--format", "json").stdout)
    assert doc["summary"]["files_failed_before_translation"] == 3


def test_color_always_never_and_no_color(proj):
    red = "\x1b[1;31merror:\x1b[0m"
    assert red in cli("translate", "a.cg", "--no-validate", "--color", "always").stderr
    assert "\x1b[" not in cli("translate", "a.cg", "--no-validate", "--color", "never").stderr
    assert "\x1b[" not in cli("translate", "a.cg", "--no-validate").stderr        # not a terminal
    assert red in cli("check", "a.cg", "--no-validate", "--no-config", "--color", "always").stdout

    class Tty:
        def isatty(self):
            return True
    env = {k: v for k, v in os.environ.items() if k not in ("NO_COLOR", "TERM")}
    old = dict(os.environ)
    try:
        os.environ.clear()
        os.environ.update(env)
        assert use_color("auto", Tty())
        os.environ["NO_COLOR"] = "1"
        assert not use_color("auto", Tty()) and use_color("always", Tty())
    finally:
        os.environ.clear()
        os.environ.update(old)


def test_colorize_marks_location_severity_and_caret():
    text = "a.cg:1:5: warning: x\n    1 | abcd\n      |     ^~~\na.cg:1:5: note: y"
    out = colorize(text)
    assert "\x1b[1ma.cg:1:5:\x1b[0m \x1b[1;35mwarning:\x1b[0m x" in out
    assert "\x1b[1;32m^~~\x1b[0m" in out and "\x1b[1;36mnote:\x1b[0m y" in out
