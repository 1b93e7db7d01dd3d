"""Bounded fuzzing inside `make test`: a few seconds, derandomized, same cases every run.

`make fuzz` (tests/fuzz/run.py) is the long run.
"""
from __future__ import annotations

import random
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import needs_glslang

from .gen import HypothesisChooser, RandomChooser, program
from .mutate import LIBRETRO as LIBRETRO_DIR, mutate, seeds
from .oracle import run_case

FAST = settings(max_examples=12, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _explain(text, v):
    return f"verdict {v.kind}\n--- program ---\n{text}\n--- diagnostics ---\n" + "\n".join(v.messages[:6])


@needs_glslang
@pytest.mark.parametrize("stage", ["fragment", "vertex"])
@FAST
@given(data=st.data())
def test_generated_programs_translate_and_validate(stage, data):
    """A well-typed program translates for 110, 330 and 300es and passes glslangValidator (or is cleanly unsupported)."""
    text = program(HypothesisChooser(data), stage)
    v = run_case(text, "main", stage, budget=20)
    assert v.kind in ("ok", "unsupported"), _explain(text, v)


@needs_glslang
@pytest.mark.parametrize("seed", range(8))
def test_generated_programs_fixed_seeds(seed):
    for stage in ("fragment", "vertex"):
        text = program(RandomChooser(f"test:{seed}"), stage)
        v = run_case(text, "main", stage, budget=20)
        assert v.kind in ("ok", "unsupported"), _explain(text, v)


ALL = seeds()
LIBRETRO = [s for s in ALL if s[0].startswith(str(LIBRETRO_DIR))]
CORPUS = [s for s in ALL if s not in LIBRETRO]


def _mutated(corpus, seed):
    rng = random.Random(f"mutation:{seed}")
    path, entry, stage, base = corpus[rng.randrange(len(corpus))]
    text = mutate(base, rng)
    v = run_case(text, entry, stage, path=path, budget=10)
    assert not v.bad, _explain(text, v)


@needs_glslang
@pytest.mark.parametrize("seed", range(60))
def test_mutated_shaders_never_crash_or_hang(seed):
    """Mutated real shaders: errors are fine, an internal error, a traceback or a hang is not."""
    _mutated(CORPUS, seed)


@needs_glslang
@pytest.mark.skipif(not LIBRETRO, reason=f"libretro shader corpus not found at {LIBRETRO_DIR}")
@pytest.mark.parametrize("seed", range(16))
def test_mutated_libretro_shaders_never_crash_or_hang(seed):
    """The same on libretro's shader library: large real programs with shared headers (read in place)."""
    _mutated(LIBRETRO, seed)


@needs_glslang
def test_long_run_counts_every_kind_of_failure(tmp_path):
    """`make fuzz`'s harness (run.py), a few seconds of it with faults injected: a loop in Python (stopped
    by the worker's CPU timer), a loop in C (the worker is killed and replaced), a traceback and a worker
    that dies are each counted once and saved; nothing else is bad and no temporary file is left."""
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    r = subprocess.run([sys.executable, "-m", "tests.fuzz.run", "--minutes", "0.02", "--jobs", "2", "--budget", "1",
                        "--batch", "6", "--save-dir", str(tmp_path), "--inject", "3:loop", "--inject", "5:c",
                        "--inject", "7:raise", "--inject", "9:exit"],
                       capture_output=True, text=True, cwd=root, timeout=300)
    out = r.stdout + r.stderr
    assert r.returncode == 1, out
    assert "crashes 2, internal errors 0, hangs 2, generated programs rejected 0, temp files left 0" in out, out
    # the projection for idle cores is cases per CPU-second x cores x 600 s, from the CPU a case printed
    per_case = float(re.search(r"CPU ([\d.]+) ms a case over all processes", out).group(1))
    projected = int(re.search(r"projected for 2 idle cores \(2 x 600 s / [\d.]+ ms\) ([\d,]+)", out)
                    .group(1).replace(",", ""))
    assert abs(projected - 1200 / (per_case / 1000)) <= 0.01 * projected, out
    saved = sorted(p.name.split("-")[0] for p in tmp_path.glob("*.cg"))
    assert saved == ["crash", "crash", "hang", "hang"], out
    infos = "".join(p.read_text() for p in tmp_path.glob("*.txt"))
    assert "ValueError: injected" in infos and "the worker was killed" in infos and "died" in infos, infos


def test_mutation_is_deterministic():
    base = CORPUS[0][3]
    assert mutate(base, random.Random(7)) == mutate(base, random.Random(7))
    assert program(RandomChooser(3), "fragment") == program(RandomChooser(3), "fragment")
