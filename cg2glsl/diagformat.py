"""Diagnostics for people, editors and CI: text (optionally coloured), JSON and SARIF 2.1.0.

    records = [record(d, line_map, default_file=path) for d in result.diagnostics]
    print(as_json(records)) / print(as_sarif(records)) / colorize(rendered_text)

A record is a plain dict: severity, code, message, file, line, column,
end_column, notes, includes (the "In file included from" chain, innermost
first, as [{"file", "line"}]) and rendered (the text form, exactly as the
text format prints it). `check` builds the same records from its Issues.

Standard library only, imported lazily by the commands that need it.
"""
from __future__ import annotations

import json
import os
import re

FORMATS = ("text", "json", "sarif")
COLORS = ("auto", "always", "never")
SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"


def record(diag, line_map, *, default_file: str = "<input>", rendered: str | None = None) -> dict:
    """One Diagnostic (diagnostics.py) -> a record."""
    from .diagnostics import render
    file, line, col, end_col = diag.file or default_file, diag.line, None, None
    if diag.span is not None and line_map is not None:
        loc = line_map.locate(diag.span.start)
        file, line, col = loc.file, loc.line, loc.column
        width = max(1, min(diag.span.end - diag.span.start, len(loc.text) - loc.column + 1))
        end_col = col + width
    return {
        "severity": diag.severity.value,
        "code": diag.code or diag.severity.value,
        "message": diag.message,
        "file": file,
        "line": line,
        "column": col,
        "end_column": end_col,
        "notes": list(diag.notes),
        "includes": include_chain(diag, line_map),
        "rendered": rendered if rendered is not None else render(diag, line_map, default_file=default_file),
    }


def include_chain(diag, line_map) -> list[dict]:
    """The #include directives that brought the diagnostic's file in, innermost first (the order
    of "In file included from"), from the LineMap or, for span-less diagnostics, the diagnostic."""
    chain = getattr(diag, "included_from", ()) or ()
    if diag.span is not None and line_map is not None and hasattr(line_map, "included_from"):
        chain = line_map.included_from(diag.span.start)
    return [{"file": f, "line": n} for f, n in reversed(tuple(chain))]


def plain_record(severity: str, message: str, *, file: str | None = None, line: int | None = None,
                 column: int | None = None, code: str = "", notes=(), rendered: str | None = None,
                 includes=()) -> dict:
    where = f"{file}:{line}:{column}" if file and line and column else f"{file}:{line}" if file and line \
        else file or "cg2glsl"
    text = rendered or "\n".join([f"{where}: {severity}: {message}"] + [f"{where}: note: {n}" for n in notes])
    return {"severity": severity, "code": code or severity, "message": message, "file": file, "line": line,
            "column": column, "end_column": None, "notes": list(notes), "includes": list(includes),
            "rendered": text}


# ---------------------------------------------------------------------------- JSON

def as_json(records: list[dict], **extra) -> str:
    """{"version": 1, "tool": "cg2glsl", "diagnostics": [...], **extra}"""
    return json.dumps({"version": 1, "tool": "cg2glsl", **extra, "diagnostics": records}, indent=2) + "\n"


# ---------------------------------------------------------------------------- SARIF

_LEVEL = {"error": "error", "warning": "warning", "note": "note"}


def _uri(path: str) -> str:
    """A path as a SARIF artifact URI: relative (to the working directory, what GitHub resolves
    against the checkout) when below it, else an absolute file:// URI."""
    from urllib.parse import quote
    from pathlib import Path
    p = os.path.abspath(path)
    rel = os.path.relpath(p)
    if not rel.startswith(os.pardir):
        return quote(Path(rel).as_posix())
    return Path(p).as_uri()


def _location(file: str | None, line: int | None, column: int | None = None, end_column: int | None = None,
              message: str | None = None) -> dict | None:
    if not file or file.startswith("<"):
        return None
    phys: dict = {"artifactLocation": {"uri": _uri(file)}}
    if line:
        region = {"startLine": line}
        if column:
            region["startColumn"] = column
            if end_column and end_column > column:
                region["endColumn"] = end_column
        phys["region"] = region
    loc = {"physicalLocation": phys}
    if message:
        loc["message"] = {"text": message}
    return loc


def as_sarif(records: list[dict], *, version: str = "", tool_name: str = "cg2glsl") -> str:
    """A SARIF 2.1.0 log with one run (GitHub code scanning, VS Code's SARIF viewer, ...)."""
    if not version:
        from . import __version__ as version
    rules: dict[str, int] = {}
    results = []
    for r in records:
        rule = r.get("code") or r["severity"]
        if rule not in rules:
            rules[rule] = len(rules)
        text = r["message"]
        if r.get("notes"):
            text += "\n" + "\n".join(f"note: {n}" for n in r["notes"])
        res: dict = {"ruleId": rule, "ruleIndex": rules[rule], "level": _LEVEL.get(r["severity"], "none"),
                     "message": {"text": text}}
        loc = _location(r.get("file"), r.get("line"), r.get("column"), r.get("end_column"))
        if loc is None and r.get("file"):
            # no real file (stdin): keep the name where a reader will see it
            res["message"]["text"] = f"{r['file']}: {text}"
        res["locations"] = [loc] if loc else []
        related = []
        for i, inc in enumerate(r.get("includes") or []):
            rl = _location(inc.get("file"), inc.get("line"), message="In file included from here")
            if rl:
                rl["id"] = i
                related.append(rl)
        if related:
            res["relatedLocations"] = related
        results.append(res)
    log = {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {
                "name": tool_name, "version": version,
                "rules": [{"id": rid, "name": _rule_name(rid), "shortDescription": {"text": _rule_text(rid)}}
                          for rid in rules],
            }},
            "columnKind": "unicodeCodePoints",
            "results": results,
        }],
    }
    return json.dumps(log, indent=2) + "\n"


def _rule_name(rid: str) -> str:
    return "".join(p.capitalize() for p in re.split(r"[^A-Za-z0-9]+", rid) if p) or "Diagnostic"


_RULE_TEXT = {
    "syntax": "Cg syntax error", "type": "Cg type error", "unsupported": "construct the target cannot express",
    "internal": "cg2glsl internal error (please report)", "validator": "glslangValidator failed to run",
    "io": "input cannot be read", "preprocess": "preprocessor error", "link": "stages do not link",
    "render": "render check", "timeout": "time limit exceeded", "limit": "input over a size limit",
}


def _rule_text(rid: str) -> str:
    return _RULE_TEXT.get(rid, f"cg2glsl {rid} diagnostic")


# ---------------------------------------------------------------------------- colour

_HEAD = re.compile(r"^(?P<where>[^\n]*?): (?P<sev>error|warning|note): ", re.M)
_CARET = re.compile(r"^(?P<pad> *\| [ \t]*)(?P<caret>\^~*)$", re.M)
_SGR = {"error": "1;31", "warning": "1;35", "note": "1;36"}


def use_color(choice: str, stream) -> bool:
    """--color: always / never, or auto: a terminal and no NO_COLOR (https://no-color.org)."""
    if choice == "always":
        return True
    if choice == "never" or os.environ.get("NO_COLOR"):
        return False
    try:
        return stream.isatty() and os.environ.get("TERM") != "dumb"
    except (AttributeError, ValueError):
        return False


def colorize(text: str) -> str:
    """GCC-style colours: bold location, coloured severity, green caret."""
    text = _HEAD.sub(lambda m: f"\x1b[1m{m['where']}:\x1b[0m \x1b[{_SGR[m['sev']]}m{m['sev']}:\x1b[0m ", text)
    return _CARET.sub(lambda m: f"{m['pad']}\x1b[1;32m{m['caret']}\x1b[0m", text)
