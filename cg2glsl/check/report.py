"""FileReports -> the output formats of `cg2glsl check`.

    text    the compiler's own diagnostics (file:line:col, source line, caret), then one summary line
    json    {"version": 1, "summary": {...}, "files": [{"path", "ok", "issues", "cases": [...]}]}
    junit   JUnit XML: one <testcase> per entry x target (and link / render case), classname = the file
    github  GitHub Actions workflow commands (::error file=..,line=..,col=..::message), then the summary
    sarif   SARIF 2.1.0 (GitHub code scanning, editors), through diagformat.as_sarif

Each formatter is a pure function returning the whole text.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

from .runner import FileReport, Issue

FORMATS = ("text", "json", "junit", "github", "sarif")


@dataclass
class Summary:
    files: int = 0
    files_failed: int = 0
    files_untranslated: int = 0     # failed before any translation: unreadable, preprocessor or parse errors
    cases: int = 0
    failed: int = 0
    errors: int = 0
    warnings: int = 0
    internal: int = 0
    timeouts: int = 0
    killed: int = 0           # files whose worker the system killed (out of memory?)
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return self.errors == 0 and self.failed == 0 and self.files_failed == 0


def summarize(reports: list[FileReport], seconds: float = 0.0) -> Summary:
    s = Summary(files=len(reports), seconds=seconds)
    for rep in reports:
        s.files_failed += not rep.ok
        s.files_untranslated += any(i.is_error and i.code not in ("timeout", "internal", "killed")
                                    for i in rep.issues)
        s.cases += len(rep.cases)
        s.failed += sum(not c.ok for c in rep.cases)
        for i in rep.all_issues():
            s.errors += i.is_error
            s.warnings += i.severity == "warning"
            s.internal += i.internal
            s.timeouts += i.code == "timeout"
            s.killed += i.code == "killed"
    return s


def summary_line(s: Summary) -> str:
    parts = [f"{s.cases - s.failed} ok", f"{s.failed} failed"]
    if s.files_untranslated:
        n = s.files_untranslated
        parts.append(f"{n} file{'s' * (n != 1)} failed before translation (unreadable, preprocessor or "
                     "parse errors)")
    if s.warnings:
        parts.append(f"{s.warnings} warning{'s' * (s.warnings != 1)}")
    if s.internal:
        parts.append(f"{s.internal} internal error{'s' * (s.internal != 1)} (cg2glsl bugs: please report)")
    if s.timeouts:
        parts.append(f"{s.timeouts} timed out")
    if s.killed:
        parts.append(f"{s.killed} killed by the system (out of memory?)")
    verdict = "passed" if s.ok else "FAILED"
    return (f"cg2glsl check {verdict}: {s.files} file{'s' * (s.files != 1)}, {s.cases} "
            f"check{'s' * (s.cases != 1)}: {', '.join(parts)} ({s.seconds:.1f} s)")


def _shown(i: Issue, warnings: bool) -> bool:
    return i.is_error or (warnings and i.severity in ("warning", "note"))


def text(reports: list[FileReport], s: Summary, *, warnings: bool = True, verbose: bool = False) -> str:
    """Diagnostics as the compiler prints them; one reported by every target of an entry prints once."""
    out = []
    for rep in reports:
        out.extend(i.rendered for i in rep.issues if _shown(i, warnings))
        per_entry: dict[str, list] = {}
        for c in rep.cases:
            if c.kind == "translate":
                per_entry.setdefault(c.entry, []).append(c)
        printed = set()
        for c in rep.cases:
            group = per_entry.get(c.entry, [c]) if c.kind == "translate" else [c]
            for i in c.issues:
                if not _shown(i, warnings) or (c.entry, i.rendered) in printed:
                    continue
                if len(group) > 1 and all(any(j.rendered == i.rendered for j in g.issues) for g in group):
                    printed.add((c.entry, i.rendered))
                    out.append(i.rendered)
                else:
                    out.append(f"{i.rendered}\n{i.file}: note: for GLSL {c.target}" if c.kind == "translate"
                               else i.rendered)
            if verbose and c.ok:
                out.append(f"{rep.path}: {c.name}: ok")
    out.append(summary_line(s))
    return "\n".join(out) + "\n"


def _issue_json(i: Issue) -> dict:
    return {"severity": i.severity, "message": i.message, "file": i.file, "line": i.line, "column": i.column,
            "code": i.code, "notes": i.notes, "includes": i.includes, "rendered": i.rendered}


def to_json(reports: list[FileReport], s: Summary) -> str:
    doc = {
        "version": 1,
        "ok": s.ok,
        "summary": {"files": s.files, "files_failed": s.files_failed,
                    "files_failed_before_translation": s.files_untranslated, "checks": s.cases, "failed": s.failed,
                    "errors": s.errors, "warnings": s.warnings, "internal_errors": s.internal,
                    "timeouts": s.timeouts, "killed": s.killed, "seconds": round(s.seconds, 3)},
        "files": [{
            "path": rep.path, "ok": rep.ok, "seconds": round(rep.seconds, 3),
            "entries": [{"name": n, "stage": st} for n, st in rep.entries],
            "issues": [_issue_json(i) for i in rep.issues],
            "cases": [{"kind": c.kind, "entry": c.entry, "stage": c.stage, "target": c.target, "ok": c.ok,
                       "seconds": round(c.seconds, 3), "issues": [_issue_json(i) for i in c.issues]}
                      for c in rep.cases],
        } for rep in reports],
    }
    return json.dumps(doc, indent=2) + "\n"


def _xml_text(s: str) -> str:
    from xml.sax.saxutils import escape      # here: it imports urllib and http.client (~10 ms) for every format
    # XML 1.0 cannot carry most control characters, whatever the escaping
    return escape("".join(ch if ch in "\t\n\r" or ord(ch) >= 32 else f"\\x{ord(ch):02x}" for ch in s))


def junit(reports: list[FileReport], s: Summary) -> str:
    from xml.sax.saxutils import quoteattr
    cases = []
    failures = errors = 0
    for rep in reports:
        rows = [(c.name, c.ok, c.issues, c.seconds) for c in rep.cases]
        if rep.issues or not rep.cases:
            rows.insert(0, ("(file)", not any(i.is_error for i in rep.issues), rep.issues, rep.seconds))
        for name, ok, issues, secs in rows:
            body = ""
            bad = [i for i in issues if i.is_error]
            if not ok:
                internal = any(i.internal or i.code in ("timeout", "killed") for i in bad)
                tag = "error" if internal else "failure"
                errors += internal
                failures += not internal
                msg = bad[0].message if bad else "failed"
                body = (f'<{tag} message={quoteattr(_xml_text(msg))} type={quoteattr(bad[0].code if bad else "check")}>'
                        f"{_xml_text(chr(10).join(i.rendered for i in bad))}</{tag}>")
            other = [i.rendered for i in issues if not i.is_error]
            if other:
                body += f"<system-out>{_xml_text(chr(10).join(other))}</system-out>"
            cases.append(f'    <testcase classname={quoteattr(_xml_text(rep.path))} name={quoteattr(_xml_text(name))} '
                         f'time="{secs:.3f}">{body}</testcase>')
    head = (f'<testsuite name="cg2glsl check" tests="{len(cases)}" failures="{failures}" errors="{errors}" '
            f'skipped="0" time="{s.seconds:.3f}">')
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<testsuites>\n  ' + head + "\n" + "\n".join(cases)
            + "\n  </testsuite>\n</testsuites>\n")


def _gh_data(s: str) -> str:
    return s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _gh_prop(s: str) -> str:
    return _gh_data(s).replace(":", "%3A").replace(",", "%2C")


def _relative(path: str) -> str:
    """GitHub resolves annotation paths against the checkout: report paths below it relatively."""
    import os
    if path and os.path.isabs(path):
        rel = os.path.relpath(path)
        if not rel.startswith(".."):
            return rel
    return path


def github(reports: list[FileReport], s: Summary, *, warnings: bool = True) -> str:
    out = []
    seen = set()
    for rep in reports:
        for i in rep.all_issues():
            if i.severity == "note" or not _shown(i, warnings):
                continue
            props = [f"file={_gh_prop(_relative(i.file))}"]
            if i.line:
                props.append(f"line={i.line}")
            if i.column:
                props.append(f"col={i.column}")
            props.append(f"title={_gh_prop('cg2glsl ' + (i.code or i.severity))}")
            line = f"::{i.severity} {','.join(props)}::{_gh_data(i.message)}"
            if line not in seen:      # one per place, not one per target
                seen.add(line)
                out.append(line)
    out.append(summary_line(s))
    return "\n".join(out) + "\n"


def sarif(reports: list[FileReport], s: Summary, *, warnings: bool = True) -> str:
    """SARIF 2.1.0 (diagformat.as_sarif): one result per issue and place, not one per target."""
    from ..diagformat import as_sarif
    records, seen = [], set()
    for rep in reports:
        for i in rep.all_issues():
            if not _shown(i, warnings):
                continue
            key = (i.severity, i.message, i.file, i.line, i.column)
            if key in seen:
                continue
            seen.add(key)
            records.append({"severity": i.severity, "code": i.code, "message": i.message, "file": i.file,
                            "line": i.line, "column": i.column, "end_column": i.end_column, "notes": i.notes,
                            "includes": i.includes, "rendered": i.rendered})
    return as_sarif(records)


def format_reports(fmt: str, reports: list[FileReport], s: Summary, *, warnings=True, verbose=False) -> str:
    if fmt == "sarif":
        return sarif(reports, s, warnings=warnings)
    if fmt == "json":
        return to_json(reports, s)
    if fmt == "junit":
        return junit(reports, s)
    if fmt == "github":
        return github(reports, s, warnings=warnings)
    return text(reports, s, warnings=warnings, verbose=verbose)
