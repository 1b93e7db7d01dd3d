"""One -D parser: translate, validate, render, check and compare read `-D NAME[=VALUE]` alike."""
import pytest

from cg2glsl.compare import command, diff
from cg2glsl.preprocess import parse_defines


def test_bare_name_means_1_everywhere():
    assert parse_defines(["FOO", "BAR=2", "E="]) == {"FOO": "1", "BAR": "2", "E": ""}
    assert command._defines(["FOO", "BAR=2"]) == {"FOO": "1", "BAR": "2"}


def test_a_bad_name_is_a_usage_error():
    with pytest.raises(ValueError):
        parse_defines(["1X"])


def test_compare_gives_cgc_the_same_values(monkeypatch, tmp_path):
    seen = {}

    def fake_run_cgc(path, entry, stage, *, defines=(), include_dirs=()):
        seen["defines"] = list(defines)
        raise RuntimeError("stop here")

    monkeypatch.setattr(diff, "run_cgc", fake_run_cgc)
    f = tmp_path / "t.cg"
    f.write_text("float4 main(float4 c : COLOR0) : COLOR {\n#if FOO == 1\n return c;\n#else\n return 0;\n#endif\n}\n")
    with pytest.raises(RuntimeError):
        diff.compare_source(f.read_text(), str(f), "main", "fragment", "330", command._defines(["FOO", "E="]))
    assert seen["defines"] == ["FOO=1", "E="]
