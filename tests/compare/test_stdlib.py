"""Every Cg standard-library function, cgc against cg2glsl (compare/stdlib.py)."""
import shutil
import time

import pytest

pytestmark = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")


def test_whole_stdlib_agrees_with_cgc_quickly():
    from cg2glsl.compare import stdlib
    t = time.time()
    res = stdlib.run_all()
    elapsed = time.time() - t
    bad = [(r.probe.name, r.reason, r.bad[:3]) for r in res if r.status != "agree"]
    assert not bad, bad
    assert elapsed < 60, elapsed


def test_stdlib_suite_catches_fmod_as_mod():
    from cg2glsl.compare import stdlib
    p = [p for p in stdlib.probes() if p.name == "fmod"][0]
    r = stdlib.run_probe(p, mutate=lambda g: g.replace("return sign(x) * fract(abs(x / y)) * abs(y);",
                                                     "return mod(x, y);"))
    assert r.status == "disagree"


def test_stdlib_suite_catches_swapped_atan2():
    from cg2glsl.compare import stdlib
    p = [p for p in stdlib.probes() if p.name == "atan2"][0]
    import re
    r = stdlib.run_probe(p, mutate=lambda g: re.sub(r"atan\(([^,()]+), ([^,()]+)\)", r"atan(\2, \1)", g))
    assert r.status == "disagree"


def test_stdlib_suite_catches_glsl_clamp_for_unordered_bounds():
    # Cg's clamp is max(a, min(b, x)); GLSL's clamp is undefined (Mesa: b) when a > b
    from cg2glsl.compare import stdlib
    import re
    p = [p for p in stdlib.probes() if p.name == "clamp" and "order" in p.note][0]
    r = stdlib.run_probe(p, mutate=lambda g: re.sub(r"max\(([^,()]+), min\(([^,()]+), ([^()]+?)\)\)",
                                                     r"clamp(\3, \1, \2)", g))
    assert r.status == "disagree"
