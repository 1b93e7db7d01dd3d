import gc
import os
import shutil

import pytest


def pytest_addoption(parser):
    parser.addoption("--update-snapshots", action="store_true",
                     help="rewrite tests/out/ and tests/errors/*.stderr from the current compiler")
    parser.addoption("--update-goldens", action="store_true",
                     help="rewrite the golden images under tests/golden/ from the current renders")


@pytest.fixture
def update_snapshots(request):
    return request.config.getoption("--update-snapshots")


@pytest.fixture
def update_goldens(request):
    return request.config.getoption("--update-goldens")


_GC_THRESHOLD = gc.get_threshold()


@pytest.fixture(autouse=True)
def _batch_caches_as_a_new_process():
    """A test that runs `check` or a multi-file `translate` in-process turns the include cache and the
    declaration memo on for the process, and makes young collections rarer (compiler.for_files); the
    tests after it start with all three as a new process has them (off unless the environment says)."""
    yield
    import sys
    gc.set_threshold(*_GC_THRESHOLD)
    for name, env in (("cg2glsl.include_cache", "CG2GLSL_INCLUDE_CACHE"),
                      ("cg2glsl.syntax.decl_memo", "CG2GLSL_DECL_MEMO")):
        module = sys.modules.get(name)
        if module is not None:
            module.enable(os.environ.get(env) == "1")
            module.clear()


needs_glslang = pytest.mark.skipif(shutil.which("glslangValidator") is None,
                                   reason="glslangValidator not installed (apt-get install glslang-tools)")


@pytest.fixture(scope="module")
def ctx():
    """The shared EGL context of the render tests (test_harness.py makes and releases its own)."""
    from cg2glsl.render import harness
    try:
        return harness.get_context()
    except harness.RenderUnavailable as exc:
        pytest.skip(f"no OpenGL context: {exc}")


# ---- the preset corpus test (tests/preset/test_render_corpus.py) leaves one JSON per chunk;
# the controller prints what they add up to (xdist workers' prints would be lost)

def _preset_results_dir():
    from pathlib import Path
    return Path(__file__).resolve().parents[1] / "build" / "presets" / "test-results"


def pytest_sessionstart(session):
    if not hasattr(session.config, "workerinput"):        # the controller, or a run without xdist
        d = _preset_results_dir()
        if d.is_dir():
            for f in d.glob("chunk-*.json"):
                f.unlink()


def _preset_summary(terminalreporter):
    import collections
    import json
    files = sorted(_preset_results_dir().glob("chunk-*.json")) if _preset_results_dir().is_dir() else []
    if not files:
        return
    rows = [r for f in files for r in json.loads(f.read_text())]
    counts = collections.Counter(r["status"] for r in rows)
    tr = terminalreporter
    tr.section("RetroArch presets: cg2glsl's .glslp vs cgc's passes")
    tr.write_line(f"{len(rows)} presets: " + ", ".join(f"{n} {s}" for s, n in counts.most_common()))
    kinds = collections.Counter()
    import re
    for r in rows:
        if r["status"] != "agree":
            why = re.sub(r"\S+\.(cgp|cg|glslp|glsl|png)\b", "FILE", r["reason"])
            kinds[(r["status"], re.sub(r"(?<![A-Za-z_])\d+(\.\d+)?", "N", why).split("\n")[0][:150])] += 1
    for (st, why), n in kinds.most_common():
        tr.write_line(f"  {n:4d}  {st}: {why}")
    tr.write_line(f"per preset: {files[0].parent}/chunk-*.json")


# ---- corpus counts: tests record them (record_property), the summary adds them up,
# under xdist too (user_properties travel with the reports to the controller)
_CORPUS_COUNTS: dict[str, dict[str, int]] = {}


def pytest_runtest_logreport(report):
    if report.when != "call":
        return
    for name, value in getattr(report, "user_properties", ()):
        if name.endswith("_counts") and isinstance(value, dict):
            total = _CORPUS_COUNTS.setdefault(name[:-7], {})
            for k, v in value.items():
                total[k] = total.get(k, 0) + v


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    _preset_summary(terminalreporter)
    for name, counts in sorted(_CORPUS_COUNTS.items()):
        # "kind: reason" keys (a counted list: cgc faults, known gaps) get a line each
        plain = {k: v for k, v in counts.items() if ": " not in k}
        terminalreporter.write_line(f"{name} corpus: " + ", ".join(f"{k} {v}" for k, v in plain.items()))
        for k, v in sorted(counts.items()):
            if ": " in k:
                terminalreporter.write_line(f"  {v:4d}  {k}")
