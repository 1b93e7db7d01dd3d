"""The #include cache (cg2glsl/include_cache.py) changes nothing but speed: every result, with the cache
on (cold and warm), is the one the cache-less preprocessor gives."""
from __future__ import annotations

import os
import random
from pathlib import Path

import pytest

from cg2glsl import include_cache
from cg2glsl.preprocess import preprocess

LIBRETRO = Path(__file__).resolve().parents[2].parent / "shared" / "corpora" / "libretro-dev"


def _sig(r):
    lm = r.line_map
    return (r.text, [(d.severity, d.message, d.file, d.line, d.included_from) for d in r.diagnostics],
            r.includes, r.pragmas, [(p.name, p.default) for p in r.parameters], r.comments, r.header_comments,
            lm.origins, lm.chains, sorted(lm.sources.items()), lm.macros)


def _all_ways(monkeypatch, text, path, **kw):
    """(without the cache, with it cold, with it warm)"""
    monkeypatch.setenv("CG2GLSL_NO_INCLUDE_CACHE", "1")
    off = _sig(preprocess(text, path, **kw))
    monkeypatch.delenv("CG2GLSL_NO_INCLUDE_CACHE")
    return off, _sig(preprocess(text, path, **kw)), _sig(preprocess(text, path, **kw))


@pytest.fixture(autouse=True)
def _fresh_cache():
    include_cache.clear()
    include_cache.enable()
    yield
    include_cache.enable(False)
    include_cache.clear()


def _tree(tmp_path):
    inc = tmp_path / "include"
    inc.mkdir()
    (inc / "guarded.h").write_text("#ifndef GUARDED_H\n#define GUARDED_H\n#include \"nested.h\"\n"
                                   "float4 helper(float4 x) { return x * SCALE; }\n#endif\n")
    (inc / "nested.h").write_text("#ifdef FAST\n#define SCALE 2.0\n#else\n#define SCALE 0.5\n#endif\n"
                                  "// a comment kept with the code\nfloat nested_value() { return SCALE; }\n")
    (inc / "once.h").write_text("#pragma once\nuniform float4 once_only;\n")
    (inc / "broken.h").write_text("#error stop here\nfloat4 f() { return 1; }\n#if\n#endif\n")
    (inc / "params.h").write_text('#pragma parameter GAMMA "Gamma" 2.2 1.0 3.0 0.1\n#define USE_GAMMA GAMMA\n')
    (tmp_path / "sub").mkdir()
    return inc


MAIN = ("{pre}#include \"{inc}guarded.h\"\n#include \"{inc}guarded.h\"\n#include \"{inc}once.h\"\n"
        "#include \"{inc}once.h\"\n#include \"{inc}params.h\"\n"
        "float4 main(float4 c : COLOR) : COLOR {{ return helper(c) * nested_value() * USE_GAMMA; }}\n")


@pytest.mark.parametrize("pre", ["", "#define FAST\n", "#define SCALE 9.0\n", "\n\n#define FAST 1\n"])
def test_same_results_whatever_the_state_before(monkeypatch, tmp_path, pre):
    _tree(tmp_path)
    for folder, inc in ((tmp_path, "include/"), (tmp_path / "sub", "../include/")):
        main = folder / "main.cg"
        text = MAIN.format(pre=pre, inc=inc)
        off, cold, warm = _all_ways(monkeypatch, text, str(main))
        assert off == cold == warm


def test_states_do_not_leak_into_each_other(monkeypatch, tmp_path):
    """One header, entered with FAST and without it, in any order: each gets its own SCALE."""
    _tree(tmp_path)
    main = str(tmp_path / "main.cg")
    texts = [MAIN.format(pre=p, inc="include/") for p in ("", "#define FAST\n", "", "#define FAST\n")]
    monkeypatch.setenv("CG2GLSL_NO_INCLUDE_CACHE", "1")
    want = [_sig(preprocess(t, main)) for t in texts]
    monkeypatch.delenv("CG2GLSL_NO_INCLUDE_CACHE")
    got = [_sig(preprocess(t, main)) for t in texts]
    assert got == want
    assert "2.0" in got[1][0] and "0.5" in got[0][0]


def test_a_changed_header_is_read_again(monkeypatch, tmp_path):
    inc = _tree(tmp_path)
    main = str(tmp_path / "main.cg")
    text = MAIN.format(pre="", inc="include/")
    first = _sig(preprocess(text, main))
    (inc / "nested.h").write_text("#define SCALE 7.0\nfloat nested_value() { return SCALE; }\n// longer now\n")
    os.utime(inc / "nested.h", ns=(1, 1))
    off, cold, warm = _all_ways(monkeypatch, text, main)
    assert off == cold == warm != first
    assert "7.0" in warm[0]


def test_headers_with_errors_report_them_every_time(monkeypatch, tmp_path):
    _tree(tmp_path)
    text = '#include "include/broken.h"\nfloat4 main() : COLOR { return f(); }\n'
    off, cold, warm = _all_ways(monkeypatch, text, str(tmp_path / "main.cg"))
    assert off == cold == warm
    assert any("#error stop here" in d[1] for d in warm[1])


def test_volatile_macros_are_never_replayed(monkeypatch, tmp_path):
    (tmp_path / "c.h").write_text("int counter_a = __COUNTER__;\n")
    text = '#include "c.h"\n#include "c.h"\n'
    off, cold, warm = _all_ways(monkeypatch, text, str(tmp_path / "main.cg"))
    assert off == cold == warm


@pytest.mark.skipif(not LIBRETRO.is_dir(), reason=f"libretro corpus not found at {LIBRETRO}")
def test_libretro_sample_and_mutations(monkeypatch):
    """Real headers shared by many shaders (and mutated main files, as the fuzzer makes them)."""
    from tests.fuzz.mutate import mutate
    files = sorted(LIBRETRO.rglob("*.cg"))
    rng = random.Random(12)
    sample = [files[rng.randrange(len(files))] for _ in range(4)]
    cases = [(str(f), f.read_text(errors="replace")) for f in sample]
    cases += [(p, mutate(t, rng)) for p, t in cases]
    monkeypatch.setenv("CG2GLSL_NO_INCLUDE_CACHE", "1")
    want = [_sig(preprocess(t, p)) for p, t in cases]
    monkeypatch.delenv("CG2GLSL_NO_INCLUDE_CACHE")
    assert [_sig(preprocess(t, p)) for p, t in cases] == want


def _ways_in_turn(monkeypatch, cases):
    """Each (text, path) preprocessed in turn without the cache, then in turn with it (cold), then again
    (warm): the three lists of results."""
    monkeypatch.setenv("CG2GLSL_NO_INCLUDE_CACHE", "1")
    off = [_sig(preprocess(t, p)) for t, p in cases]
    monkeypatch.delenv("CG2GLSL_NO_INCLUDE_CACHE")
    include_cache.clear()
    return off, [_sig(preprocess(t, p)) for t, p in cases], [_sig(preprocess(t, p)) for t, p in cases]


def _count_hits(monkeypatch):
    hits = []
    real = include_cache.lookup

    def lookup(k, macros, once):
        e = real(k, macros, once)
        hits.append((os.path.basename(k[2]), e is not None))
        return e
    monkeypatch.setattr(include_cache, "lookup", lookup)
    return hits


def test_a_header_right_after_itself_is_written_as_its_tokens_are(monkeypatch, tmp_path):
    """An unguarded header included twice in a row: the second copy's first line follows a line of the
    same file, so pcpp writes no #line marker before it and numbers on from the first copy; its text
    stored from a first sighting elsewhere (which starts with a marker) must not be used there."""
    (tmp_path / "a.h").write_text("float4 twice(float4 x) { return x; }\n")
    (tmp_path / "two.h").write_text('#include "a.h"\n#include "a.h"\nfloat two;\n')
    (tmp_path / "wrap.h").write_text('#include "a.h"\n')
    cases = [('#include "a.h"\nfloat gap;\n#include "a.h"\n#include "a.h"\n', str(tmp_path / "m1.cg")),
             ('#include "two.h"\n#include "two.h"\n\n\n\n\n\n\n\n\n#include "a.h"\n', str(tmp_path / "m2.cg"))]
    off, cold, warm = _ways_in_turn(monkeypatch, cases)
    assert off == cold == warm
    assert cold[0][7].count((str(tmp_path / "a.h"), 1)) == 2     # pcpp's numbering: 1, then 1, 2 in a row
    # a.h's first sighting at this depth follows a line of its own (from wrap.h's copy): not kept
    cases = [('#include "wrap.h"\n#include "a.h"\n', str(tmp_path / "m3.cg")),
             ('float gap;\n#include "a.h"\n', str(tmp_path / "m4.cg"))]
    off, cold, warm = _ways_in_turn(monkeypatch, cases)
    assert off == cold == warm


def test_headers_that_write_only_blank_lines(monkeypatch, tmp_path):
    """Their blank lines count towards the 7 after which pcpp writes a #line marker instead of newlines."""
    (tmp_path / "defs.h").write_text("#define K 2.0\n\n\n\n\n#define L (K * K)\n\n\n\n\n#define M 1\n")
    (tmp_path / "use.h").write_text('#include "defs.h"\nfloat use() { return L; }\n')
    cases = [(f'{pre}#include "defs.h"\n{mid}#include "use.h"\nfloat4 main() : COLOR {{ return L; }}\n',
              str(tmp_path / f"m{i}.cg")) for i, (pre, mid) in enumerate([("", ""), ("\n" * 9, ""), ("", "\n" * 9),
                                                                             ("float a;\n", "float b;\n")])]
    cases += [(f'float a;\n#include "defs.h"\nfloat b;\n', str(tmp_path / "m.cg"))] * 2
    off, cold, warm = _ways_in_turn(monkeypatch, cases)
    assert off == cold == warm


def test_a_header_replayed_inside_one_being_recorded(monkeypatch, tmp_path):
    """wrap.h is recorded while the inner.h it includes is replayed: wrap.h depends on the macro that
    inner.h looked up, so with another value of it wrap.h is not replayed (it would say N 1)."""
    (tmp_path / "inner.h").write_text("float inner() { return N; }\n")
    (tmp_path / "wrap1.h").write_text('#include "inner.h"\n')
    (tmp_path / "wrap2.h").write_text('#include "inner.h"\nfloat w2;\n')
    (tmp_path / "own.h").write_text('#define N 5\n#include "inner.h"\n')
    hits = _count_hits(monkeypatch)
    texts = ['#define N 1\n#include "wrap1.h"\n', '#define N 1\n#include "wrap2.h"\n',
             '#define N 2\n#include "wrap2.h"\n', '#define N 7\n#include "own.h"\n', '#define N 8\n#include "own.h"\n']
    off, cold, warm = _ways_in_turn(monkeypatch, [(t, str(tmp_path / "m.cg")) for t in texts])
    assert off == cold == warm
    assert "return 2" in cold[2][0] and "return 5" in cold[4][0]
    assert hits[:9] == [("wrap1.h", False), ("inner.h", False), ("wrap2.h", False), ("inner.h", True),
                        ("wrap2.h", False), ("inner.h", False), ("own.h", False), ("inner.h", False),
                        ("own.h", True)]  # own.h sets N itself: the value before it does not matter


def test_the_size_limit_stops_a_replay_where_it_stops_the_tokens(monkeypatch, tmp_path):
    from cg2glsl import preprocess as pp
    monkeypatch.setattr(pp, "MAX_EXPANDED_CHARS", 3000)
    (tmp_path / "big.h").write_text("".join(f"float v{i} = {i}.0;\n" for i in range(30)))
    text = "".join(f'#include "big.h"\nfloat sep{i};\n' for i in range(12))
    off, cold, warm = _ways_in_turn(monkeypatch, [(text, str(tmp_path / "m.cg"))] * 2)
    assert off == cold == warm
    assert any("exceeds 3000 characters" in d[1] for d in warm[0][1])


@pytest.mark.parametrize("room", [0, 300, 8_000_000])
def test_the_scan_of_a_texts_comments_is_the_same_remembered_or_not(monkeypatch, tmp_path, room):
    """preprocess._scan keeps each text's comments, directive lines and #define names (least recently
    used out first): a text remembered, pushed out or too large for the room gives what a fresh scan gives."""
    from cg2glsl import preprocess as pp
    _tree(tmp_path)
    texts = [MAIN.format(pre=p, inc="include/") for p in ("", "#define FAST\n", "/* a\n#define X */\n")]
    monkeypatch.setattr(pp, "_SCANS", {})
    monkeypatch.setattr(pp, "_SCANNED", [0])
    fresh = []
    for t in texts:
        pp._SCANS.clear()
        pp._SCANNED[0] = 0
        fresh.append(_sig(preprocess(t, str(tmp_path / "main.cg"))))
    monkeypatch.setattr(pp, "MAX_SCANNED_CHARS", room)
    assert [_sig(preprocess(t, str(tmp_path / "main.cg"))) for t in texts * 2] == fresh * 2
    assert pp._SCANNED[0] == sum(map(len, pp._SCANS)) <= room
