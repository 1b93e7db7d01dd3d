"""#include resolves as cgc and C compilers resolve it, and says where it came from.

`#include "x"`: the including file's folder (not the folders of the files that
included it), then the -I dirs; `..` is fine. `#include <x>`: the -I dirs only.
Confinement is opt-in (--include-root). Each layout is also given to cgc, which
must pick the same file: every header defines V to its own value and the
program returns V, so the value in each output says which file was read.
"""
from __future__ import annotations

import re
import shutil

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")

MAIN = "{include}\nfloat4 main() : COLOR {{ return float4(V, 0, 0, 1); }}\n"


def _tree(root, files: dict[str, str]):
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


def _ours(path, **kw):
    r = Source(path.read_text(), str(path), **kw).translate("main", target="330")
    if not r.ok:
        return None, "\n".join(render(d, r.line_map) for d in r.diagnostics)
    m = re.search(r"vec4\(([-0-9.e]+), 0\.0, 0\.0, 1\.0\)", r.glsl)
    return (float(m.group(1)) if m else None), r.glsl


def _cgc(path, include_dirs=()):
    from cg2glsl.compare.cgc import run_cgc
    c = run_cgc(str(path), "main", "fragment", include_dirs=include_dirs)
    if not c.ok:
        return None       # cgc skips an include it cannot find (silently); V is then undefined
    m = re.search(r"vec4\(\s*([-0-9.E+]+),", c.glsl)
    return float(m.group(1)) if m else None


# (layout, main file, -I dirs relative to the tree, the value the program must see; None: not found)
LAYOUTS = {
    "parent_folder": ({"shaders/blur/a.cg": MAIN.format(include='#include "../../common.inc"'),
                       "common.inc": "#define V 0.25\n"}, "shaders/blur/a.cg", [], 0.25),
    "nested_relative_to_the_includer": (
        {"s/a.cg": MAIN.format(include='#include "../lib/b.h"'),
         "lib/b.h": '#include "c.h"\n', "lib/c.h": "#define V 0.5\n", "s/c.h": "#define V 0.75\n"},
        "s/a.cg", [], 0.5),
    "includers_folder_is_not_searched": (
        {"s/a.cg": MAIN.format(include='#include "sub/b.h"'), "s/sub/b.h": '#include "c.h"\n',
         "s/c.h": "#define V 0.75\n"}, "s/a.cg", [], None),
    "own_folder_before_I": (
        {"s/a.cg": MAIN.format(include='#include "v.h"'), "s/v.h": "#define V 0.125\n",
         "inc/v.h": "#define V 0.625\n"}, "s/a.cg", ["inc"], 0.125),
    "I_dir_after_own_folder": (
        {"s/a.cg": MAIN.format(include='#include "v.h"'), "inc/v.h": "#define V 0.625\n"},
        "s/a.cg", ["inc"], 0.625),
    "angle_searches_only_I": (
        {"s/a.cg": MAIN.format(include="#include <v.h>"), "s/v.h": "#define V 0.125\n"}, "s/a.cg", [], None),
    "angle_in_I": (
        {"s/a.cg": MAIN.format(include="#include <v.h>"), "s/v.h": "#define V 0.125\n",
         "inc/v.h": "#define V 0.625\n"}, "s/a.cg", ["inc"], 0.625),
}


@pytest.mark.parametrize("name", sorted(LAYOUTS))
def test_include_resolution(tmp_path, name):
    files, main, incs, want = LAYOUTS[name]
    _tree(tmp_path, files)
    value, text = _ours(tmp_path / main, include_dirs=[str(tmp_path / d) for d in incs])
    if want is None:
        assert value is None and "cannot open include file" in text, text
    else:
        assert value == want, text


@needs_cgc
@pytest.mark.parametrize("name", sorted(LAYOUTS))
def test_include_resolution_matches_cgc(tmp_path, name):
    files, main, incs, want = LAYOUTS[name]
    _tree(tmp_path, files)
    assert _cgc(tmp_path / main, [str(tmp_path / d) for d in incs]) == want


def test_include_root_refuses_what_resolves_outside(tmp_path):
    _tree(tmp_path, {"proj/s/a.cg": MAIN.format(include='#include "../../secret.inc"'),
                     "secret.inc": "#define V 1.0\n", "proj/ok.inc": "#define V 0.5\n"})
    main = tmp_path / "proj/s/a.cg"
    root = str(tmp_path / "proj")
    value, text = _ours(main, include_root=root)
    assert value is None
    assert f'#include "../../secret.inc" resolves outside the include root {root}' in text
    # inside the root it is fine, and without a root anything the search finds is
    main.write_text(MAIN.format(include='#include "../ok.inc"'))
    assert _ours(main, include_root=root)[0] == 0.5
    main.write_text(MAIN.format(include='#include "../../secret.inc"'))
    assert _ours(main)[0] == 1.0


def test_include_root_the_first_match_decides(tmp_path):
    # found first outside the root: refused, not silently replaced by a later -I match
    _tree(tmp_path, {"s/a.cg": MAIN.format(include='#include "../v.h"'), "v.h": "#define V 1.0\n",
                     "s/inc/x/v.h": "#define V 0.5\n"})
    value, text = _ours(tmp_path / "s/a.cg", include_dirs=[str(tmp_path / "s/inc/x/y")],
                        include_root=str(tmp_path / "s"))
    assert value is None and "resolves outside the include root" in text


def test_absolute_include_and_a_symlink_out_are_refused_under_a_root(tmp_path):
    _tree(tmp_path, {"s/a.cg": MAIN.format(include='#include "/etc/hostname"'), "out.h": "#define V 1.0\n"})
    assert "resolves outside the include root" in _ours(tmp_path / "s/a.cg", include_root=str(tmp_path / "s"))[1]
    (tmp_path / "s/link.h").symlink_to(tmp_path / "out.h")
    (tmp_path / "s/a.cg").write_text(MAIN.format(include='#include "link.h"'))
    assert "resolves outside the include root" in _ours(tmp_path / "s/a.cg", include_root=str(tmp_path / "s"))[1]


def test_error_in_a_header_names_the_includers(tmp_path):
    _tree(tmp_path, {"s/a.cg": '// a\n#include "../inc/b.h"\nfloat4 main() : COLOR { return f(1); }\n',
                     "inc/b.h": '// b\n\n#include "c.h"\n',
                     "inc/c.h": "float f(float x)\n{\n  return x + nope;\n}\n#error stop here\n"})
    r = Source((tmp_path / "s/a.cg").read_text(), str(tmp_path / "s/a.cg")).translate("main")
    text = "\n".join(render(d, r.line_map) for d in r.diagnostics)
    inc = str(tmp_path / "inc")
    # pcpp's #error stops at the preprocessor; the C-style chain precedes it
    assert text.startswith(f"In file included from {inc}/b.h:3,\n"
                           f"                 from {tmp_path}/s/a.cg:2:\n"
                           f"{inc}/c.h:5: error: #error stop here"), text
    (tmp_path / "inc/c.h").write_text("float f(float x)\n{\n  return x + nope;\n}\n")
    r = Source((tmp_path / "s/a.cg").read_text(), str(tmp_path / "s/a.cg")).translate("main")
    text = "\n".join(render(d, r.line_map) for d in r.diagnostics)
    assert text.startswith(f"In file included from {inc}/b.h:3,\n"
                           f"                 from {tmp_path}/s/a.cg:2:\n"
                           f"{inc}/c.h:3:14: error: undeclared identifier 'nope'"), text


def test_chain_after_a_header_that_prints_nothing(tmp_path):
    # defs.h makes no output line (so no line marker): the chain still names code.h's own include
    _tree(tmp_path, {"a.cg": '#include "defs.h"\n#include "code.h"\nfloat4 main() : COLOR { return g(1); }\n',
                     "defs.h": "#define K 2\n", "code.h": "\nfloat g(float x) { return x * K + nope; }\n"})
    r = Source((tmp_path / "a.cg").read_text(), str(tmp_path / "a.cg")).translate("main")
    text = "\n".join(render(d, r.line_map) for d in r.diagnostics)
    assert text.startswith(f"In file included from {tmp_path}/a.cg:2:\n{tmp_path}/code.h:2:"), text
    # and the main file's own lines after it carry no chain
    assert r.line_map.included_from(r.line_map.text.index("float4 main")) == ()
