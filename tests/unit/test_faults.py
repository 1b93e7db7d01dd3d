"""Fault tests of writing: each asserts the exit status, the one-line message, and that nothing
outside the intended outputs changed (helpers.tree before and after).

Read-only folder, a file where a folder should be, a full disk (simulated, and a real small tmpfs
where mounting is allowed), symlinked outputs, a FIFO and a character device as -o, two `check` runs
writing one --out-dir at once, and SIGINT in the middle of a batch; `preset` and `render-preset` too
(an --out-dir or -o under a file, a missing folder, a symlinked and a FIFO PNG).
"""
from __future__ import annotations

import contextlib
import errno
import os
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from cg2glsl import outputs
from cg2glsl.cli import main

from helpers import tree

ROOT = Path(__file__).resolve().parents[2]
FRAG = "float4 main(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 0, 1); }\n"
VERT = ("float4 main(float4 p : POSITION, out float2 uv : TEXCOORD0, uniform float4x4 mvp) : POSITION\n"
        "{ uv = p.xy; return mul(mvp, p); }\n")


@pytest.fixture
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.cg").write_text(FRAG)
    (tmp_path / "v.cg").write_text(VERT)
    return tmp_path


def cli(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def changed(before, after):
    return {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)}


@contextlib.contextmanager
def mounted_tmpfs(where: Path, options: str):
    where.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)], capture_output=True)
    if r.returncode:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True)


# ---- a read-only folder ---------------------------------------------------------------------------

def test_read_only_folder(work):
    if os.geteuid() == 0:
        cm = mounted_tmpfs(work / "ro", "ro,size=64k")        # root ignores permission bits
        expect_reason = "Read-only file system (EROFS)"
    else:
        (work / "ro").mkdir()
        (work / "ro").chmod(0o555)
        cm = contextlib.nullcontext(work / "ro")
        expect_reason = "Permission denied (EACCES)"
    with cm as ro:
        before = tree(work)
        r = cli("translate", "f.cg", "--no-validate", "-o", ro / "x.frag", "--reflect", "x.json")
        assert r.exit_code == 3
        assert r.stderr.strip() == f"{ro / 'x.frag'}: error: cannot write: {expect_reason}"
        assert tree(work) == before                      # not even x.json, which could have been written
        r = cli("check", "f.cg", "--no-validate", "-o", ro / "r.txt")
        assert r.exit_code == 3 and f"{ro / 'r.txt'}: error: cannot write: {expect_reason}" in r.stderr
        assert tree(work) == before


# ---- a file where a folder should be ---------------------------------------------------------------

@pytest.mark.parametrize("args, bad", [
    (["translate", "f.cg", "--no-validate", "-o", "afile/x.frag"], "afile/x.frag"),
    (["translate", "f.cg", "--no-validate", "-o", "x.frag", "--reflect", "afile/x.json"], "afile/x.json"),
    (["translate", "f.cg", "v.cg", "--no-validate", "--out-dir", "afile/out"], "afile/out/f.main.frag"),
    (["check", "f.cg", "--no-validate", "-o", "afile/r.txt"], "afile/r.txt"),
])
def test_a_file_where_a_folder_should_be(work, args, bad):
    (work / "afile").write_text("in the way\n")
    before = tree(work)
    r = cli(*args)
    assert r.exit_code == 2, r.output
    assert r.stderr.strip().splitlines()[-1].startswith(f"{bad}: error: ")
    assert "Not a directory (ENOTDIR)" in r.stderr or "is not a folder" in r.stderr or \
        "a file is in the way" in r.stderr
    assert "Traceback" not in r.output
    assert tree(work) == before


def test_missing_parent_folder_is_an_error_except_under_out_dir(work):
    before = tree(work)
    r = cli("translate", "f.cg", "--no-validate", "-o", "nowhere/x.frag")
    assert r.exit_code == 2
    assert r.stderr.strip() == "nowhere/x.frag: error: cannot write: folder nowhere does not exist"
    assert tree(work) == before
    r = cli("translate", "f.cg", "--no-validate", "--out-dir", "new/tree")
    assert r.exit_code == 0 and (work / "new/tree/f.main.frag").is_file()


def test_a_folder_as_output(work):
    (work / "adir").mkdir()
    before = tree(work)
    r = cli("check", "f.cg", "--no-validate", "-o", "adir")
    assert r.exit_code == 2 and "'adir' is a directory" in r.output
    r = cli("translate", "f.cg", "--no-validate", "-o", "x.frag", "--reflect", "adir")
    assert r.exit_code == 2 and "is a directory" in r.output
    assert tree(work) == before


# ---- a full disk -----------------------------------------------------------------------------------

def test_full_disk_simulated(work, monkeypatch):
    real = outputs._write_all
    n = []

    def fill(fd, data):            # the fourth file staged finds the disk full half-way
        n.append(1)
        if len(n) == 4:
            os.write(fd, data[: len(data) // 2])
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd, data)
    monkeypatch.setattr(outputs, "_write_all", fill)
    (work / "out").mkdir()
    (work / "out/330").mkdir()
    (work / "out/330/f.main.frag").write_text("previous\n")
    before = tree(work)
    r = cli("translate", "f.cg", "v.cg", "-t", "110,330", "--no-validate", "--out-dir", "out", "--reflect-all")
    assert r.exit_code == 3
    assert r.stderr.strip().endswith(": error: cannot write: No space left on device (ENOSPC)")
    assert len(r.stderr.strip().splitlines()) == 1
    assert tree(work) == before                 # no new folder, no temporary, the old file untouched


def test_full_disk_for_real(work):
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    with mounted_tmpfs(work / "small", "size=64k") as small:
        fd = os.open(small / "filler", os.O_WRONLY | os.O_CREAT)      # fill it up
        with contextlib.suppress(OSError):
            while True:
                os.write(fd, b"\0" * 4096)
        os.close(fd)
        before = tree(work)
        r = cli("translate", "f.cg", "--no-validate", "-o", small / "x.frag")
        assert r.exit_code == 3
        assert r.stderr.strip() == f"{small / 'x.frag'}: error: cannot write: No space left on device (ENOSPC)"
        assert tree(work) == before


# ---- symlinks, FIFOs, devices ------------------------------------------------------------------------

def test_symlinked_outputs_are_written_through(work):
    (work / "real").mkdir()
    (work / "real/x.frag").write_text("old\n")
    (work / "real/x.frag").chmod(0o640)
    os.symlink("real/x.frag", work / "x.frag")
    os.symlink("real/x.json", work / "x.json")       # dangling: its target is created
    before = tree(work)
    r = cli("translate", "f.cg", "--no-validate", "-o", "x.frag", "--reflect", "x.json")
    assert r.exit_code == 0, r.output
    assert changed(before, tree(work)) == {"real/x.frag", "real/x.json"}
    assert os.readlink(work / "x.frag") == "real/x.frag" and os.readlink(work / "x.json") == "real/x.json"
    assert (work / "real/x.frag").read_text().startswith("#version 330 core")
    assert stat.S_IMODE(os.stat(work / "real/x.frag").st_mode) == 0o640


def test_fifo_output_is_written_not_replaced(work):
    os.mkfifo(work / "pipe.frag")
    got = []
    reader = threading.Thread(target=lambda: got.append((work / "pipe.frag").read_bytes()))
    reader.start()
    before = tree(work)
    r = cli("translate", "f.cg", "--no-validate", "-o", "pipe.frag")
    reader.join(20)
    assert r.exit_code == 0, r.output
    assert got and got[0].startswith(b"#version 330 core")
    assert tree(work) == before                       # still a FIFO, nothing beside it


def test_char_device_output_is_written_not_replaced(work):
    try:
        os.mknod(work / "null", 0o666 | stat.S_IFCHR, os.makedev(1, 3))      # what /dev/null is
    except OSError as e:
        pytest.skip(f"cannot make a character device here: {e}")
    before = tree(work)
    r = cli("translate", "f.cg", "--no-validate", "-o", "null", "--reflect", "null")
    assert r.exit_code == 0, r.output
    assert tree(work) == before
    assert stat.S_ISCHR(os.lstat(work / "null").st_mode)


# ---- the preset commands: a converted library and a rendered PNG -------------------------------------

PASS = ("void main_vertex(float4 p : POSITION, float2 t : TEXCOORD0, uniform float4x4 modelViewProj,\n"
        "    out float4 oP : POSITION, out float2 oT : TEXCOORD0) { oP = mul(modelViewProj, p); oT = t; }\n"
        "float4 main_fragment(float2 t : TEXCOORD0, uniform sampler2D s0 : TEXUNIT0) : COLOR { return tex2D(s0, t); }\n")


@pytest.fixture
def preset_work(work):
    (work / "pass.cg").write_text(PASS)
    (work / "p.cgp").write_text("shaders = 1\nshader0 = pass.cg\nfilter_linear0 = false\n")
    (work / "in.png").write_bytes((ROOT / "tests" / "data" / "pixelart.png").read_bytes())
    return work


def test_preset_out_dir_under_a_file(preset_work):
    work = preset_work
    (work / "afile").write_text("in the way\n")
    before = tree(work)
    r = cli("preset", "p.cgp", "--no-validate", "--out-dir", "afile/out")
    assert r.exit_code == 2, r.output
    assert r.stderr.strip().splitlines()[-1] == \
        f"{work / 'afile/out/pass.glsl'}: error: cannot write: Not a directory (ENOTDIR)"
    assert tree(work) == before


def test_render_preset_output_faults(preset_work, ctx):
    work = preset_work
    (work / "afile").write_text("in the way\n")
    before = tree(work)
    r = cli("render-preset", "p.cgp", "--input", "in.png", "-o", "afile/o.png")
    assert r.exit_code == 2 and r.stderr.strip() == "afile/o.png: error: cannot write: Not a directory (ENOTDIR)"
    r = cli("render-preset", "p.cgp", "--input", "in.png", "-o", "nowhere/o.png")
    assert r.exit_code == 2 and r.stderr.strip() == "nowhere/o.png: error: cannot write: folder nowhere does not exist"
    assert tree(work) == before and not _temps(work)
    # a symlink is written through (the link stays), a FIFO is written in place
    (work / "real").mkdir()
    os.symlink("real/o.png", work / "link.png")
    os.mkfifo(work / "pipe.png")
    got = []
    reader = threading.Thread(target=lambda: got.append((work / "pipe.png").read_bytes()))
    reader.start()
    before = tree(work)
    r = cli("render-preset", "p.cgp", "--input", "in.png", "-o", "link.png")
    assert r.exit_code == 0, r.output
    r = cli("render-preset", "p.cgp", "--input", "in.png", "-o", "pipe.png")
    reader.join(20)
    assert r.exit_code == 0, r.output
    assert changed(before, tree(work)) == {"real/o.png"}
    assert os.readlink(work / "link.png") == "real/o.png" and stat.S_ISFIFO(os.lstat(work / "pipe.png").st_mode)
    assert got and got[0] == (work / "real/o.png").read_bytes() and got[0].startswith(b"\x89PNG")


# ---- concurrency and interruption (real processes) ----------------------------------------------------

def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def _temps(root):
    return [p for p in tree(root) if outputs.TEMP_TAG in p or ".tmp" in p]


def test_two_check_runs_write_one_out_dir_at_once(work):
    for i in range(6):
        (work / f"src/d{i % 2}").mkdir(parents=True, exist_ok=True)
        (work / f"src/d{i % 2}/s{i}.cg").write_text(FRAG if i % 3 else VERT)
    cmd = [sys.executable, "-m", "cg2glsl", "check", "src", "--no-validate", "--no-config", "--out-dir"]
    ref = subprocess.run(cmd + ["ref"], cwd=work, env=_env(), capture_output=True, text=True)
    assert ref.returncode == 0, ref.stderr
    procs = [subprocess.Popen(cmd + ["shared"], cwd=work, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    res = [p.communicate(timeout=120) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], res
    assert all("cg2glsl check passed: 6 files" in out for out, _ in res)
    expect = {k: v[1] for k, v in tree(work / "ref").items() if v[0] == "file"}
    got = {k: v[1] for k, v in tree(work / "shared").items() if v[0] == "file"}
    assert got == expect and len(got) == 18           # 6 files x 3 targets, each whole
    assert _temps(work) == []


def _wait_until_reading(fifo: Path, proc, timeout=60.0) -> int:
    """Open the FIFO's write end once the command has opened it for reading; keep it open, silent."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        assert proc.poll() is None, proc.communicate()
        try:
            return os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as e:
            if e.errno != errno.ENXIO:
                raise
            time.sleep(0.05)
    pytest.fail("the command never opened its input")


def _descendants(pid: int) -> list[int]:
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        for task in os.listdir(f"/proc/{p}/task"):
            with contextlib.suppress(OSError):
                kids = [int(k) for k in Path(f"/proc/{p}/task/{task}/children").read_text().split()]
                out += kids
                todo += kids
    return out


def _holding(pids, path: Path) -> list[int]:
    """Those of `pids` with `path` open."""
    found = []
    for pid in pids:
        with contextlib.suppress(OSError):
            if any(os.readlink(f"/proc/{pid}/fd/{fd}") == str(path) for fd in os.listdir(f"/proc/{pid}/fd")):
                found.append(pid)
    return found


def test_a_check_worker_killed_from_outside_is_reported_as_the_systems_and_exits_3(work):
    """check's worker for a file ended by SIGKILL (the OOM killer): that file's issue says so, with no
    "please report" (it is no cg2glsl bug), the summary counts it apart, the exit status is 3 and the
    other files are still checked."""
    (work / "a.cg").write_text(FRAG)
    (work / "b.cg").write_text(VERT)
    os.mkfifo(work / "z-stuck.cg")
    proc = subprocess.Popen([sys.executable, "-m", "cg2glsl", "check", "a.cg", "b.cg", "z-stuck.cg", "--no-validate",
                             "--no-config", "--jobs", "2", "--format", "json"], cwd=work, env=_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    fd = _wait_until_reading(work / "z-stuck.cg", proc)
    try:
        end = time.monotonic() + 30
        while not (held := _holding(_descendants(proc.pid), work / "z-stuck.cg")) and time.monotonic() < end:
            time.sleep(0.05)
        assert held
        for pid in held:
            os.kill(pid, signal.SIGKILL)
        out, err = proc.communicate(timeout=60)
    finally:
        os.close(fd)
    assert proc.returncode == 3, (out, err)
    assert "Traceback" not in err
    import json
    doc = json.loads(out[out.index("{"):])
    assert doc["summary"]["killed"] == 1 and doc["summary"]["internal_errors"] == 0
    stuck = [f for f in doc["files"] if f["path"].endswith("z-stuck.cg")][0]
    issue = stuck["issues"][0]
    assert issue["code"] == "killed" and "killed (out of memory?)" in issue["message"]
    assert not any("please report" in n for n in issue["notes"])
    assert all(f["ok"] for f in doc["files"] if not f["path"].endswith("z-stuck.cg"))


def test_a_jobs_worker_killed_from_outside_is_an_environment_error_and_writes_nothing(work):
    """The OOM killer (or a container's memory limit) ending a forked worker: exit status 3, one line,
    no traceback, nothing written. Both processes block on a FIFO each, so the forked one is mid-file."""
    (work / "a.cg").write_text(FRAG)
    (work / "b.cg").write_text(VERT)
    os.mkfifo(work / "y-stuck.cg")
    os.mkfifo(work / "z-stuck.cg")
    before = tree(work)
    proc = subprocess.Popen([sys.executable, "-m", "cg2glsl", "translate", "a.cg", "b.cg", "y-stuck.cg",
                             "z-stuck.cg", "--no-validate", "--out-dir", "out", "--jobs", "2"], cwd=work,
                            env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    fds = [_wait_until_reading(work / "y-stuck.cg", proc), _wait_until_reading(work / "z-stuck.cg", proc)]
    try:
        children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children").read_text().split()
        assert children
        for pid in children:
            os.kill(int(pid), signal.SIGKILL)
        time.sleep(0.2)
    finally:
        for fd in fds:
            os.close(fd)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 3, err
    assert err.strip().splitlines()[-1] == "error: a --jobs worker process was killed (out of memory?); nothing was written"
    assert "Traceback" not in err
    assert tree(work) == before


@pytest.mark.parametrize("command", [
    ["translate", "a.cg", "b.cg", "z-stuck.cg", "-t", "110,330", "--no-validate", "--out-dir", "out"],
    ["translate", "a.cg", "b.cg", "z-stuck.cg", "-t", "110,330", "--no-validate", "--out-dir", "out", "--jobs", "2"],
    ["check", "a.cg", "b.cg", "z-stuck.cg", "--no-validate", "--no-config", "--jobs", "2", "--out-dir", "out",
     "-o", "r.txt"],
])
def test_sigint_during_a_batch_writes_nothing_and_leaves_no_temporary(work, command):
    (work / "a.cg").write_text(FRAG)
    (work / "b.cg").write_text(VERT)
    os.mkfifo(work / "z-stuck.cg")          # the batch blocks reading it: a deterministic "mid-run"
    before = tree(work)
    proc = subprocess.Popen([sys.executable, "-m", "cg2glsl", *command], cwd=work, env=_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    fd = _wait_until_reading(work / "z-stuck.cg", proc)
    try:
        time.sleep(0.2)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        os.close(fd)
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "interrupted"
    assert "Traceback" not in err
    assert tree(work) == before
