"""Diagnostics as a C compiler prints them: file:line:col, the source line, a caret under the span,
notes; positions survive the preprocessor (#include, macros); many errors are reported, up to a limit."""
from __future__ import annotations

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Severity

from helpers import errors_of, translate


def lines_of(result):
    return errors_of(result).split("\n")


def test_rendered_shape():
    r = translate("float4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  return float4(uv, nope, 1);\n}\n",
                  path="shade.cg")
    assert lines_of(r) == [
        "shade.cg:3:21: error: undeclared identifier 'nope'",
        "    3 |   return float4(uv, nope, 1);",
        "      |                     ^~~~",
    ]


def test_notes_follow_their_error():
    r = translate("float4 main(float4 a : TEXCOORD0) : COLOR { return float4(cross(a.xy, a.zw), 1); }")
    out = lines_of(r)
    assert out[0].endswith("error: no matching overload for 'cross(float2, float2)'")
    assert out[3].endswith("note: candidates: cross(float3, float3)")


def test_structured_fields():
    r = translate("float4 main() : COLOR\n{\n  return brightness;\n}\n")
    (d,) = r.errors
    assert d.severity is Severity.ERROR and d.is_error
    assert d.span is not None and r.line_map is not None


def test_warning_does_not_fail():
    r = translate("float4 main(float4 a : TEXCOORD0) : COLOR { float3 b = a; return float4(b, 1); }")
    assert r.ok
    assert [d.severity for d in r.diagnostics] == [Severity.WARNING]
    assert "warning: implicit truncation from float4 to float3" in errors_of(r)


def test_all_semantic_errors_reported():
    src = "float4 main() : COLOR\n{\n  float a = b1;\n  float c = d1;\n  float e = f1;\n  return a + c + e;\n}\n"
    text = errors_of(translate(src))
    for name, line in (("b1", 3), ("d1", 4), ("f1", 5)):
        assert f":{line}:13: error: undeclared identifier '{name}'" in text


def test_syntax_errors_recover_per_statement():
    src = "float4 main() : COLOR\n{\n  float a = ;\n  float b = 1 1;\n  return 0;\n}\n"
    text = errors_of(translate(src))
    assert ":3:13: error:" in text and ":4:15: error:" in text


def test_error_limit():
    src = "float4 main() : COLOR\n{\n" + "".join(f"  float v{k} = u{k};\n" for k in range(40)) + "  return 0;\n}\n"
    r = Source(src, "many.cg").translate("main", target="330", max_errors=5)
    text = errors_of(r)
    assert text.count("undeclared identifier") == 5
    assert "too many errors (5); stopping" in text


def test_position_inside_include(tmp_path):
    (tmp_path / "lib.cgh").write_text("// helper\nfloat helper(float x)\n{\n  return x + missing;\n}\n")
    src = '#include "lib.cgh"\nfloat4 main() : COLOR { return helper(1); }\n'
    r = Source(src, str(tmp_path / "main.cg")).translate("main")
    out = lines_of(r)
    assert out[0] == f"In file included from {tmp_path / 'main.cg'}:1:"
    assert out[1].endswith("lib.cgh:4:14: error: undeclared identifier 'missing'")
    assert out[2] == "    4 |   return x + missing;"


def test_position_after_multiline_macro_and_comment():
    src = ("/* a\n   long\n   comment */\n#define TWICE(x) \\\n  ((x) * 2)\n"
           "float4 main() : COLOR\n{\n  float a = TWICE(1);\n  return a + oops;\n}\n")
    assert lines_of(translate(src, path="m.cg"))[0] == "m.cg:9:14: error: undeclared identifier 'oops'"


def test_error_inside_macro_expansion_points_at_use():
    src = "#define BAD(x) ((x) + nothere)\nfloat4 main() : COLOR\n{\n  return BAD(1);\n}\n"
    first = lines_of(translate(src, path="m.cg"))[0]
    assert first.startswith("m.cg:4:") and "undeclared identifier 'nothere'" in first


def test_caret_after_an_expansion_keeps_the_source_column():
    # the expansion is longer than the name: later tokens still point where the user wrote them
    src = "#define LONG (1.0 + 2.0 + 3.0)\nfloat4 main() : COLOR\n{\n  float a = LONG + oops;\n  return a;\n}\n"
    out = lines_of(translate(src, path="m.cg"))
    assert out[0] == "m.cg:4:20: error: undeclared identifier 'oops'" and out[2] == "      | " + " " * 19 + "^~~~"


def test_line_and_file_macros_expand_without_any_directive():
    src = "float4 main() : COLOR\n{\n  float l = __LINE__;\n  return l;\n}\n"
    r = translate(src, path="m.cg")
    assert r.ok and "float l = 3.0;" in r.glsl


def test_caret_width_is_the_token():
    r = translate("float4 main(float3 n : TEXCOORD0) : COLOR { return n.xyzw; }")
    caret = lines_of(r)[2]
    assert caret.split("|", 1)[1].strip() == "^~~~"      # under xyzw


def test_tabs_in_source_line():
    r = translate("float4 main() : COLOR\n{\n\treturn\tnope;\n}\n", path="t.cg")
    out = lines_of(r)
    assert out[0] == "t.cg:3:9: error: undeclared identifier 'nope'"
    # the caret sits under 'nope' when the line is shown as printed
    shown, caret = out[1].split("| ", 1)[1], out[2].split("| ", 1)[1]
    assert shown.expandtabs(8).index("nope") == caret.expandtabs(8).index("^") or \
        shown.index("nope") == caret.index("^")


def test_cascade_free_type_error_names_both_types():
    r = translate("struct S { float3 a; };\nfloat4 main() : COLOR { S s; float4x4 m = s; return m[0]; }")
    assert "cannot convert S to float4x4" in errors_of(r)


def test_control_characters_escaped_in_source_line():
    r = translate("float4 main() : COLOR\n{\n  return 0;\x00\x01\n}\n")
    text = errors_of(r)
    assert "\x00" not in text and "\x01" not in text


def test_malformed_if_message():
    text = errors_of(translate("#if 1 +\n#endif\nfloat4 main() : COLOR { return 0; }\n", path="p.cg"))
    assert "SyntaxError" not in text and "evaluator" not in text


def test_unsupported_operator_caret_on_its_operand():
    # 1.10 lowers non-square matrices to structs of rows, which have no ++
    r = translate("float4 main(uniform float2x3 m) : COLOR\n{\n  float2x3 a = m;\n  a++;\n  return a[0].xyxy;\n}\n",
                  target="110")
    assert lines_of(r)[0].startswith("t.cg:4:3: error: '++' on a non-square matrix needs GLSL 1.20"), lines_of(r)[0]


def test_non_square_matrix_error_has_position():
    # a uniform array of them is rows of vectors on 1.10 (cgc's layout): it cannot be passed whole
    r = translate("uniform float2x3 m[2];\nfloat2 f(float2x3 a[2]) { return a[1][0].xy; }\n"
                  "float4 main(float3 v : TEXCOORD0) : COLOR { return f(m).xyxy; }", target="110")
    assert lines_of(r)[0].startswith("t.cg:3:54: error: the uniform array 'm' of non-square matrices used whole"), \
        lines_of(r)[0]


def test_unclosed_brace_names_opening():
    r = translate("float4 main() : COLOR\n{\n  if (true) {\n    return 1;\n  return 0;\n}\n")
    text = errors_of(r)
    assert "t.cg:3:13: note: this '{' is never closed" in text, text
