"""Project configuration for `cg2glsl check`.

Read from `cg2glsl.toml` (keys at the top level) or from the `[tool.cg2glsl]`
table of `pyproject.toml`, in the working directory unless `--config` names
a file. Paths and globs are relative to the configuration file's folder::

    targets = ["110", "330", "300es"]     # default for every file
    paths = ["shaders"]                   # what to check when no PATH is given
    exclude = ["shaders/vendor/*"]
    defines = { QUALITY = "2" }
    include-dirs = ["shaders/include"]
    include-root = "shaders"              # refuse any #include that resolves outside it
    uniform-defaults = "const"            # or "uniform": as translate's --uniform-defaults

    [[file]]                              # [[tool.cg2glsl.file]] in pyproject.toml
    match = "shaders/water*.cg"           # a glob; later tables override earlier ones
    entries = ["water_vs", "water_fs"]    # default: discovered
    stages = { water_vs = "vertex" }      # default: inferred from the outputs
    targets = ["330", "300es"]
    defines = { WAVES = "4" }             # merged over the global ones
    include-dirs = ["shaders/water"]
    link = [["water_vs", "water_fs"]]     # vertex/fragment pairs for --link
    skip = false

An unknown key, target or stage is a usage error (exit 2), so a typo never
silently checks less than intended.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib

from ..glsl.targets import TARGETS

STAGES = ("vertex", "fragment")
TOP_KEYS = {"targets", "paths", "exclude", "defines", "include-dirs", "include-root", "uniform-defaults", "file"}
FILE_KEYS = {"match", "entries", "stages", "targets", "defines", "include-dirs", "uniform-defaults", "link", "skip"}
UNIFORM_DEFAULTS = ("const", "uniform")     # translate's --uniform-defaults


class ConfigError(Exception):
    """A configuration the user must fix (reported as a usage error)."""


@dataclass
class FileRule:
    match: list[str]
    entries: list[str] | None = None
    stages: dict[str, str] = field(default_factory=dict)
    targets: list[str] | None = None
    defines: dict[str, str] = field(default_factory=dict)
    include_dirs: list[str] = field(default_factory=list)
    link: list[tuple[str, str]] | None = None
    uniform_defaults: str | None = None
    skip: bool = False


@dataclass
class Config:
    path: str | None = None          # the file it came from (None: defaults)
    root: str = "."
    targets: list[str] | None = None
    paths: list[str] = field(default_factory=list)
    exclude: list[str] = field(default_factory=list)
    defines: dict[str, str] = field(default_factory=dict)
    include_dirs: list[str] = field(default_factory=list)
    include_root: str | None = None
    uniform_defaults: str = "const"
    rules: list[FileRule] = field(default_factory=list)


def find_config(folder: str = ".") -> str | None:
    """cg2glsl.toml, else a pyproject.toml with a [tool.cg2glsl] table, in `folder`."""
    own = os.path.join(folder, "cg2glsl.toml")
    if os.path.isfile(own):
        return own
    py = os.path.join(folder, "pyproject.toml")
    if os.path.isfile(py):
        try:
            with open(py, "rb") as fh:
                data = tomllib.load(fh)
        except (OSError, tomllib.TOMLDecodeError):
            return None      # not ours to judge; it is simply not a cg2glsl config
        if "cg2glsl" in data.get("tool", {}):
            return py
    return None


def load(path: str | None) -> Config:
    if path is None:
        return Config()
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except OSError as e:
        raise ConfigError(f"{path}: {e.strerror or e}")
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}")
    where = path
    if os.path.basename(path) == "pyproject.toml":
        data = data.get("tool", {}).get("cg2glsl", {})
        where = f"{path} [tool.cg2glsl]"
    return parse(data, where, os.path.dirname(os.path.abspath(path)) or ".", path)


def parse(data: dict, where: str = "<config>", root: str = ".", path: str | None = None) -> Config:
    _keys(data, TOP_KEYS, where)
    cfg = Config(path=path, root=root)
    cfg.targets = _targets(data.get("targets"), where)
    cfg.paths = [os.path.join(root, p) for p in _strings(data.get("paths", []), "paths", where)]
    cfg.exclude = _strings(data.get("exclude", []), "exclude", where)
    cfg.defines = _defines(data.get("defines", {}), where)
    cfg.include_dirs = [os.path.join(root, d) for d in _strings(data.get("include-dirs", []), "include-dirs", where)]
    if "include-root" in data:
        if not isinstance(data["include-root"], str):
            raise ConfigError(f"{where}: 'include-root' must be a string (a folder)")
        cfg.include_root = os.path.join(root, data["include-root"])
    cfg.uniform_defaults = _uniform_defaults(data, where) or "const"
    files = data.get("file", [])
    if not isinstance(files, list):
        raise ConfigError(f"{where}: 'file' must be an array of tables ([[file]])")
    for i, t in enumerate(files):
        w = f"{where} file #{i + 1}"
        if not isinstance(t, dict):
            raise ConfigError(f"{w}: must be a table")
        _keys(t, FILE_KEYS, w)
        if "match" not in t:
            raise ConfigError(f"{w}: needs 'match' (a glob or a list of globs)")
        m = t["match"]
        rule = FileRule(match=[m] if isinstance(m, str) else _strings(m, "match", w))
        if "entries" in t:
            rule.entries = _strings(t["entries"], "entries", w)
        stages = t.get("stages", {})
        if not isinstance(stages, dict) or any(v not in STAGES for v in stages.values()):
            raise ConfigError(f"{w}: 'stages' maps entry names to \"vertex\" or \"fragment\"")
        rule.stages = dict(stages)
        rule.targets = _targets(t.get("targets"), w)
        rule.defines = _defines(t.get("defines", {}), w)
        rule.include_dirs = [os.path.join(root, d) for d in _strings(t.get("include-dirs", []), "include-dirs", w)]
        rule.uniform_defaults = _uniform_defaults(t, w)
        if "link" in t:
            pairs = t["link"]
            if not isinstance(pairs, list) or not all(
                    isinstance(p, list) and len(p) == 2 and all(isinstance(x, str) for x in p) for p in pairs):
                raise ConfigError(f"{w}: 'link' is a list of [vertex_entry, fragment_entry] pairs")
            rule.link = [(a, b) for a, b in pairs]
        rule.skip = bool(t.get("skip", False))
        cfg.rules.append(rule)
    return cfg


def _keys(data: dict, allowed: set[str], where: str) -> None:
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ConfigError(f"{where}: unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} "
                          f"(known: {', '.join(sorted(allowed))})")


def _strings(v, key: str, where: str) -> list[str]:
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        raise ConfigError(f"{where}: '{key}' must be a list of strings")
    return list(v)


def _targets(v, where: str) -> list[str] | None:
    if v is None:
        return None
    if isinstance(v, str):
        v = [t.strip() for t in v.split(",") if t.strip()]
    out = _strings(v, "targets", where)
    bad = [t for t in out if t not in TARGETS]
    if bad:
        raise ConfigError(f"{where}: unknown target {bad[0]!r} (choose from {', '.join(TARGETS)})")
    return out


def _defines(v, where: str) -> dict[str, str]:
    if not isinstance(v, dict):
        raise ConfigError(f"{where}: 'defines' must be a table of NAME = VALUE")
    return {str(k): ("1" if val is True else str(val)) for k, val in v.items()}


def _uniform_defaults(t: dict, where: str) -> str | None:
    v = t.get("uniform-defaults")
    if v is not None and v not in UNIFORM_DEFAULTS:
        raise ConfigError(f"{where}: 'uniform-defaults' must be \"const\" or \"uniform\"")
    return v
