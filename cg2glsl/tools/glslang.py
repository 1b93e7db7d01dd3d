"""Run glslangValidator on generated GLSL and parse its messages.

Many shaders go through one process: starting glslangValidator costs more
than validating a shader, so batch translation validates everything in one
call. Messages come back as (line, severity, text) for the writer's line map
to turn into Cg source positions.

`validate_one` is the cold start's path (`cg2glsl translate FILE`): one shader
on glslangValidator's stdin, through `os.posix_spawn` and a pipe, because
subprocess, tempfile and shutil (with threading, selectors, random, bz2, lzma)
cost ~10 ms to import, a third of our own share of such a run.
"""
from __future__ import annotations

import os
import re
from ..records import dataclass, field

DEFAULT_TIMEOUT = 30.0
UNVALIDATED_EXTENSION = "#extension GL_EXT_geometry_shader4"
STAGE_EXT = {"vertex": "vert", "fragment": "frag", "geometry": "geom", "tess_control": "tesc", "tess_eval": "tese"}
_MSG = re.compile(r"^(ERROR|WARNING): (?:(\d+):(\d+): )?(.*)$")


class ValidatorMissing(Exception):
    pass


@dataclass
class Message:
    severity: str            # "error" | "warning"
    line: int | None         # 1-based line in the GLSL text
    text: str


@dataclass
class Validation:
    ok: bool
    messages: list[Message] = field(default_factory=list)
    failure: str | None = None     # the tool itself failed (timeout, crash)


def find_validator() -> str | None:
    """The validator to run: $CG2GLSL_GLSLANG if set (it must be an executable), else PATH's."""
    env = os.environ.get("CG2GLSL_GLSLANG")
    if env:
        if not (os.path.isfile(env) and os.access(env, os.X_OK)):
            raise ValidatorMissing(f"CG2GLSL_GLSLANG={env} does not exist or is not executable")
        return env
    return _which("glslangValidator")


def _which(name: str) -> str | None:
    """shutil.which(name) for a plain command name on POSIX (shutil costs ~2 ms to import)."""
    path = os.environ.get("PATH")
    if path is None:
        path = os.confstr("CS_PATH") if hasattr(os, "confstr") else None
        path = path or os.defpath
    for folder in path.split(os.pathsep) if path else ():
        candidate = os.path.join(folder, name)
        if os.path.exists(candidate) and os.access(candidate, os.X_OK) and not os.path.isdir(candidate):
            return candidate
    return None


def validate(stage: str, text: str, *, timeout: float = DEFAULT_TIMEOUT) -> Validation:
    return validate_many([(stage, text)], timeout=timeout)[0]


BATCH = 64          # shaders per glslangValidator process when several run side by side


def validate_many(items: list[tuple[str, str]], *, timeout: float = DEFAULT_TIMEOUT, jobs: int = 1) -> list[Validation]:
    """Validate several (stage, GLSL text) pairs with one glslangValidator process;
    with `jobs` > 1, batches of BATCH in up to `jobs` processes at once (--jobs: the
    validation after a parallel translation must not be its serial tail)."""
    tool = find_validator()
    if tool is None:
        raise ValidatorMissing("glslangValidator not found: install it (Debian/Ubuntu: apt-get install "
                               "glslang-tools) or pass --no-validate")
    if not items:
        return []
    if jobs > 1 and len(items) > BATCH:
        from concurrent.futures import ThreadPoolExecutor
        size = max(BATCH // 4, min(BATCH, -(-len(items) // jobs)))
        chunks = [items[i:i + size] for i in range(0, len(items), size)]
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            return [v for done in pool.map(lambda c: validate_many(c, timeout=timeout), chunks) for v in done]
    # glslangValidator has no GL_EXT_geometry_shader4 (GLSL 1.x geometry shaders, as cgc's glslg
    # writes them): those are passed through unvalidated, with a warning that says so
    unknown = [i for i, (_, text) in enumerate(items) if UNVALIDATED_EXTENSION in text]
    if unknown:
        rest = [it for i, it in enumerate(items) if i not in unknown]
        done = iter(validate_many(rest, timeout=timeout) if rest else [])
        note = Validation(True, [Message("warning", None, "not validated: glslangValidator does not know "
                                         "GL_EXT_geometry_shader4 (GLSL 1.x geometry shaders)")])
        return [note if i in unknown else next(done) for i in range(len(items))]
    import subprocess
    import tempfile
    with tempfile.TemporaryDirectory(prefix="cg2glsl-") as tmp:
        names = []
        for i, (stage, text) in enumerate(items):
            name = os.path.join(tmp, f"s{i}.{STAGE_EXT[stage]}")
            with open(name, "w", encoding="utf-8") as fh:
                fh.write(text)
            names.append(name)
        try:
            code, out = _run([tool, *names], timeout)
        except subprocess.TimeoutExpired:
            return [Validation(False, failure=f"glslangValidator timed out after {timeout:g} s") for _ in items]
        except OSError as e:
            return [Validation(False, failure=f"glslangValidator could not run: {e}") for _ in items]
        return _split(out, names, code)


def validate_one(stage: str, text: str, *, timeout: float = DEFAULT_TIMEOUT) -> Validation:
    """validate(stage, text) without subprocess or a temporary file: the text goes to
    `glslangValidator --stdin -S STAGE` through a pipe (the same messages, under the name "stdin")."""
    tool = find_validator()
    if tool is None or UNVALIDATED_EXTENSION in text or not hasattr(os, "posix_spawn"):
        return validate(stage, text, timeout=timeout)
    try:
        code, out = _run_piped([tool, "--stdin", "-S", STAGE_EXT[stage]], text.encode("utf-8"), timeout)
    except NotImplementedError:          # posix_spawn without setsid on this system
        return validate(stage, text, timeout=timeout)
    except TimeoutError:
        return Validation(False, failure=f"glslangValidator timed out after {timeout:g} s")
    except OSError as e:
        return Validation(False, failure=f"glslangValidator could not run: {e}")
    return _split(out, ["stdin"], code)[0]


def _run_piped(cmd: list[str], data: bytes, timeout: float) -> tuple[int, str]:
    """`cmd` with `data` on its stdin, its stdout and stderr read back together, in a session of its
    own: past `timeout` seconds (TimeoutError) or on any exception the whole process group is killed."""
    import select
    import time
    in_r, in_w = os.pipe()          # close-on-exec; posix_spawn's dup2 onto 0/1/2 makes those inheritable
    out_r, out_w = os.pipe()
    try:
        pid = os.posix_spawn(cmd[0], cmd, os.environ, setsid=True, file_actions=[
            (os.POSIX_SPAWN_DUP2, in_r, 0), (os.POSIX_SPAWN_DUP2, out_w, 1), (os.POSIX_SPAWN_DUP2, out_w, 2)])
    finally:
        os.close(in_r)
        os.close(out_w)
    deadline = time.monotonic() + timeout
    chunks, view, status = [], memoryview(data), None
    poll = select.poll()
    os.set_blocking(in_w, False)
    poll.register(in_w, select.POLLOUT)
    poll.register(out_r, select.POLLIN)
    live = {in_w, out_r}
    try:
        while status is None:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError
            if out_r not in live:        # its output is closed: wait for it to exit
                done, st = os.waitpid(pid, os.WNOHANG)
                if done:
                    status = st
                else:
                    time.sleep(min(left, 0.002))
                continue
            for fd, _ in poll.poll(left * 1000):
                if fd == in_w:
                    try:
                        view = view[os.write(in_w, view[:65536]):]
                    except BrokenPipeError:        # it stopped reading: its messages say why
                        view = view[:0]
                    if not view:
                        poll.unregister(in_w)
                        os.close(in_w)
                        live.discard(in_w)
                else:
                    chunk = os.read(out_r, 65536)
                    if chunk:
                        chunks.append(chunk)
                    else:
                        poll.unregister(out_r)
                        os.close(out_r)
                        live.discard(out_r)
    finally:
        for fd in live:
            os.close(fd)
        if status is None:
            try:
                os.killpg(pid, 9)
            except OSError:
                pass
            os.waitpid(pid, 0)
    # glslang echoes source lines back: never trust them to be UTF-8
    return os.waitstatus_to_exitcode(status), b"".join(chunks).decode("utf-8", errors="replace")


def _run(cmd: list[str], timeout: float) -> tuple[int, str]:
    """Run with a timeout that kills the whole process group (a wrapper script's children too)."""
    import subprocess
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, 9)
        except OSError:
            pass
        proc.communicate()
        raise
    # glslang echoes source lines back: never trust them to be UTF-8
    return proc.returncode, out.decode("utf-8", errors="replace")


def _split(output: str, names: list[str], returncode: int) -> list[Validation]:
    results = {n: Validation(True) for n in names}
    current = None
    for raw in output.splitlines():
        line = raw.strip()
        if line in results:
            current = results[line]
            continue
        if current is None:
            continue
        m = _MSG.match(line)
        if m:
            sev = m.group(1).lower()
            text = m.group(4).strip()
            if sev == "error" and ("compilation terminated" in text or "compilation errors" in text):
                current.ok = False
                continue
            ln = int(m.group(3)) if m.group(3) else None
            current.messages.append(Message(sev, ln, text))
            if sev == "error":
                current.ok = False
    if returncode not in (0, 2) and all(r.ok for r in results.values()):
        for r in results.values():
            r.ok = False
            r.failure = f"glslangValidator exited with status {returncode}"
    return [results[n] for n in names]


def link(vertex: str, fragment: str, *, timeout: float = DEFAULT_TIMEOUT) -> Validation:
    """Compile and link a vertex and a fragment shader together (`glslangValidator -l`)."""
    import subprocess
    import tempfile
    tool = find_validator()
    if tool is None:
        raise ValidatorMissing("glslangValidator not found")
    with tempfile.TemporaryDirectory(prefix="cg2glsl-") as tmp:
        v = os.path.join(tmp, "s.vert")
        f = os.path.join(tmp, "s.frag")
        with open(v, "w") as fh:
            fh.write(vertex)
        with open(f, "w") as fh:
            fh.write(fragment)
        try:
            code, out = _run([tool, "-l", v, f], timeout)
        except subprocess.TimeoutExpired:
            return Validation(False, failure=f"glslangValidator timed out after {timeout:g} s")
        except OSError as e:
            return Validation(False, failure=f"glslangValidator could not run: {e}")
        msgs = []
        for raw in out.splitlines():
            m = _MSG.match(raw.strip())
            if m and "compilation terminated" not in m.group(4):
                msgs.append(Message(m.group(1).lower(), int(m.group(3)) if m.group(3) else None, m.group(4).strip()))
        return Validation(code == 0, msgs)
