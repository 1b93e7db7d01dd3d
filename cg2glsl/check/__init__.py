"""`cg2glsl check`: translate and validate every Cg program of a project, for CI.

    config.py    [tool.cg2glsl] in pyproject.toml or cg2glsl.toml -> per-file Job settings
    discover.py  .cg files under the given paths; entry points of a parsed module
    runner.py    one Job (a file) -> FileReport; a pool of worker processes with a per-file time limit
    report.py    FileReports -> text, JSON, JUnit XML or GitHub workflow commands
    command.py   the click command object `check`

Nothing is written except the report (stdout or an atomically written --output file).
"""
__all__ = ["check"]


def __getattr__(name):
    # The command (click, config, report, runner) is imported only when asked for: translate
    # --entry auto imports discover.py, which must not cost every worker's first file ~15 ms.
    if name == "check":
        from .command import check
        return check
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
