# cg2glsl: every target sets itself up (system packages, .venv, the package).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: setup test demo bench bench-gpu fuzz compare-report preset-report update-goldens update-snapshots grammar clean

setup: $(STAMP)

# editable_mode=compat: a plain path entry (.pth) for the checkout. setuptools' default editable
# finder imports pathlib and urllib at every interpreter start (~18 ms of each cold `cg2glsl` run,
# docs/performance.md). The stamp depends on pyproject.toml: a changed entry point reinstalls the
# console script (tests/unit/test_cold_start.py fails on a stale one or on the finder).
$(STAMP): pyproject.toml scripts/setup-system.sh
	bash scripts/setup-system.sh
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]' --config-settings editable_mode=compat \
	  || $(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

test: setup
	$(PY) -m pytest -q -n 2

demo: setup
	$(PY) -m cg2glsl.demo

bench: setup
	$(PY) -m benchmarks

update-goldens: setup
	$(PY) -m pytest -q tests/render --update-goldens

compare-report: setup
	$(PY) -m cg2glsl.compare.report

preset-report: setup
	$(PY) -m cg2glsl.multipass.report --out-dir build/presets

# 10 minutes of generated and mutated (NVIDIA, original_cg/, libretro-dev) Cg through the whole compiler on
# 110/330/300es, every output validated and written; counts crashes, hangs, internal errors, temp files left.
fuzz: setup
	$(PY) -m tests.fuzz.run --minutes 10

bench-gpu: setup
	$(PY) -m benchmarks.gpu

update-snapshots: setup
	$(PY) -m pytest -q tests/test_snapshots.py --update-snapshots

# After editing cg2glsl/syntax/cg.lark: regenerate the parser tables (cg2glsl/syntax/cg_tables.py).
grammar: setup
	$(PY) -m cg2glsl.syntax.gen_tables

clean:
	rm -rf build .pytest_cache
