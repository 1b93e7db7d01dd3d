"""`translate --jobs N`: the same outputs as one process, whatever the scheduling.

Eight inputs for nine targets are 72 validated shaders: more than one glslangValidator
batch (tools/glslang.BATCH), so the batches run side by side and their verdicts must come back
to the right outputs.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from conftest import needs_glslang

ROOT = Path(__file__).resolve().parents[2]
INPUTS = ["arrays.cg", "bitwise.cg", "builtins_geometric.cg", "builtins_math.cg", "builtins_trig.cg", "casts.cg",
          "annotations.cg", "builtins_predicates.cg"]
TARGETS = "110,120,150,330,400,450,300es,320es,100es"


def _translate(tmp_path, jobs: int, files) -> dict:
    out = tmp_path / f"out{jobs}"
    p = subprocess.run([sys.executable, "-m", "cg2glsl", "translate", *files, "-t", TARGETS, "--out-dir", str(out),
                        "-q", "--jobs", str(jobs)], capture_output=True, text=True, cwd=ROOT,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert p.returncode == 0, p.stderr
    return {str(f.relative_to(out)): f.read_text() for f in sorted(out.rglob("*")) if f.is_file()}


@needs_glslang
def test_jobs_write_what_one_process_writes(tmp_path):
    files = [str(ROOT / "tests/in" / n) for n in INPUTS]
    one = _translate(tmp_path, 1, files)
    two = _translate(tmp_path, 2, files)
    assert len(one) >= 64 and one == two


@needs_glslang
def test_jobs_report_a_failing_file_and_write_nothing(tmp_path):
    bad = tmp_path / "bad.cg"
    bad.write_text("float4 main() : COLOR { return undefined_name; }\n")
    files = [str(ROOT / "tests/in" / n) for n in INPUTS[:3]] + [str(bad)]
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "cg2glsl", "translate", *files, "--out-dir", str(out), "--jobs", "2"],
                       capture_output=True, text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert p.returncode == 1 and "bad.cg:1:" in p.stderr and "undefined_name" in p.stderr
    assert not out.exists() or not any(out.rglob("*.frag"))


@needs_glslang
def test_validation_batches_side_by_side_keep_each_verdict_with_its_shader():
    from cg2glsl.tools import glslang
    good = "#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
    bad = "#version 330\nout vec4 c;\nvoid main() { c = vec3(1.0); }\n"
    items = [("fragment", bad if i % 7 == 3 else good) for i in range(3 * glslang.BATCH + 5)]
    verdicts = glslang.validate_many(items, jobs=3)
    assert [not v.ok for v in verdicts] == [i % 7 == 3 for i in range(len(items))]
    assert all(v.messages for v in verdicts if not v.ok)


def test_jobs_render_diagnostics_as_one_process_does(tmp_path):
    """Workers send back only what the parent reads (a line map only with diagnostics): errors inside
    an included header, warnings and clean files must print the same, text and JSON."""
    (tmp_path / "h.h").write_text("float4 helper(float4 v) { return v; }\nfloat bad() { return nope; }\n")
    (tmp_path / "a.cg").write_text('#include "h.h"\nfloat4 main(float4 c : COLOR0) : COLOR { return helper(c) + bad(); }\n')
    (tmp_path / "b.cg").write_text("float4 main(float4 c : COLOR0) : COLOR { float3 t = c; return float4(t, 1); }\n")
    files = [str(tmp_path / "a.cg"), str(tmp_path / "b.cg")] + [str(ROOT / "tests/in" / n) for n in INPUTS[:3]]
    for fmt in ("text", "json"):
        seen = []
        for jobs in (1, 2):
            p = subprocess.run([sys.executable, "-m", "cg2glsl", "translate", *files, "--no-validate", "--diagnostics-format", fmt,
                                "--out-dir", str(tmp_path / "out"), "--jobs", str(jobs)], capture_output=True,
                               text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
            seen.append((p.returncode, p.stderr))
        assert seen[0] == seen[1]
        assert seen[0][0] == 1 and "h.h:2:22" in seen[0][1] and "a.cg:1" in seen[0][1]
        assert "bad() { return nope; }" in seen[0][1] and "truncation" in seen[0][1]
    assert not (tmp_path / "out").exists()


def test_each_translate_worker_turns_its_caches_on_and_loads_the_stages(tmp_path):
    """The parent of `translate --jobs` translates nothing and enables nothing: a worker does both
    itself (whatever the start method), in a fresh process here as in a forked one."""
    code = ("import multiprocessing as mp, sys\n"
            "from cg2glsl import cli, include_cache\n"
            "from cg2glsl.syntax import decl_memo\n"
            "ctx = mp.get_context('spawn')\n"
            "assert not include_cache.enabled() and not decl_memo.enabled()\n"
            "cli._pool_worker([('a.cg',)] * 3, [0, 1, 2], ctx.Array('i', [0, 3]), ctx.Lock(), ctx.Value('i', 0), False)\n"
            "assert include_cache.enabled() and decl_memo.enabled()\n"
            "assert 'cg2glsl.sema.check' in sys.modules and 'cg2glsl.glsl.writer' in sys.modules\n"
            "assert cli._POOL[-1] == 0\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert p.returncode == 0, p.stderr


def test_a_batch_run_as_the_program_ends_without_the_interpreter_teardown(tmp_path):
    """After a batch, translate ends the process at once (its caches and trees are not freed one by one):
    outputs and exit status as before, but nothing registered to run at exit runs any more."""
    (tmp_path / "bad.cg").write_text("float4 main() : COLOR { return undefined_name; }\n")
    good = [str(ROOT / "tests/in" / n) for n in INPUTS[:3]]
    for files, status in ((good, 0), (good + [str(tmp_path / "bad.cg")], 1)):
        out, marker = tmp_path / f"out{status}", tmp_path / f"teardown{status}"
        code = ("import atexit, sys\n"
                f"atexit.register(lambda: open({str(marker)!r}, 'w').close())\n"
                f"sys.argv = ['cg2glsl', 'translate', *{files!r}, '--no-validate', '-q', '--out-dir', {str(out)!r},"
                " '--jobs', '2']\n"
                "from cg2glsl.quick import main\n"
                "main()\n")
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
        assert p.returncode == status, p.stderr
        assert not marker.exists()
        assert len(list(out.rglob("*.frag"))) == (3 if status == 0 else 0)
        assert ("undefined_name" in p.stderr) == bool(status)
