"""outputs.Outputs: what each kind of destination gets, all-or-nothing commits, errors as one line."""
from __future__ import annotations

import errno
import os
import stat
import threading

import pytest

from cg2glsl import outputs
from cg2glsl.outputs import OutputError, Outputs, write_all

from helpers import tree


def test_new_file_gets_the_umask_mode(tmp_path):
    old = os.umask(0o027)
    try:
        write_all({tmp_path / "a.frag": "x"})
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "a.frag").st_mode) == 0o640
    assert (tmp_path / "a.frag").read_text() == "x"


def test_replaced_file_keeps_its_mode(tmp_path):
    p = tmp_path / "a.frag"
    p.write_text("old")
    p.chmod(0o604)
    write_all({p: "new"})
    assert p.read_text() == "new" and stat.S_IMODE(p.stat().st_mode) == 0o604


def test_symlink_is_written_through(tmp_path):
    (tmp_path / "real").mkdir()
    target = tmp_path / "real/t.frag"
    target.write_text("old")
    link = tmp_path / "link.frag"
    link.symlink_to("real/t.frag")
    write_all({link: "new"})
    assert link.is_symlink() and os.readlink(link) == "real/t.frag"
    assert target.read_text() == "new"
    assert sorted(os.listdir(tmp_path / "real")) == ["t.frag"]


def test_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.frag"
    link.symlink_to("made.frag")
    write_all({link: "new"})
    assert link.is_symlink() and (tmp_path / "made.frag").read_text() == "new"


def test_fifo_is_written_not_replaced(tmp_path):
    fifo = tmp_path / "p.frag"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "rb").read()))
    reader.start()
    write_all({fifo: "through the pipe"})
    reader.join(10)
    assert got == [b"through the pipe"]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_char_device_is_written_not_replaced(tmp_path):
    dev = tmp_path / "null"
    try:
        os.mknod(dev, 0o666 | stat.S_IFCHR, os.makedev(1, 3))     # the same device as /dev/null
    except (PermissionError, OSError) as e:
        pytest.skip(f"cannot make a character device here: {e}")
    write_all({dev: "gone"})
    assert stat.S_ISCHR(os.lstat(dev).st_mode)
    assert sorted(os.listdir(tmp_path)) == ["null"]


def test_socket_is_written_directly(tmp_path):
    import socket
    path = str(tmp_path / "s.sock")
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    srv.bind(path)
    srv.listen(1)
    got = []

    def serve():
        conn, _ = srv.accept()
        with conn:
            got.append(b"".join(iter(lambda: conn.recv(4096), b"")))
    t = threading.Thread(target=serve)
    t.start()
    write_all({path: "socketed"})
    t.join(10)
    srv.close()
    assert got == [b"socketed"]


@pytest.mark.parametrize("case, expect, code", [
    ("folder", "{p}: error: is a folder, not a file", 2),
    ("missing-parent", "{p}: error: cannot write: folder {d} does not exist", 2),
    ("file-as-folder", "{p}: error: cannot write: Not a directory (ENOTDIR)", 2),
])
def test_path_errors_are_one_line_and_write_nothing(tmp_path, case, expect, code):
    (tmp_path / "afile").write_text("keep")
    (tmp_path / "adir").mkdir()
    p = {"folder": tmp_path / "adir", "missing-parent": tmp_path / "nope/x.frag",
         "file-as-folder": tmp_path / "afile/x.frag"}[case]
    before = tree(tmp_path)
    with pytest.raises(OutputError) as ei:
        write_all({tmp_path / "first.frag": "a", p: "b"})
    assert str(ei.value) == expect.format(p=p, d=tmp_path / "nope")
    assert ei.value.exit_code == code and "\n" not in str(ei.value)
    assert tree(tmp_path) == before


def test_create_under_makes_the_tree_and_removes_it_on_failure(tmp_path):
    root = tmp_path / "out"
    write_all({root / "a/b/x.frag": "x"}, create_under=root)
    assert (root / "a/b/x.frag").read_text() == "x"
    before = tree(tmp_path)
    (tmp_path / "blocker").write_text("")
    before = tree(tmp_path)
    with pytest.raises(OutputError):
        write_all({root / "c/d/y.frag": "y", tmp_path / "blocker/z": "z"}, create_under=root)
    assert tree(tmp_path) == before


def test_collision_is_an_error_before_anything_is_written(tmp_path):
    with pytest.raises(OutputError) as ei:
        with Outputs() as out:
            out.add(tmp_path / "x.frag", "1", origin="a/x.cg")
            out.add(tmp_path / "sub/../x.frag", "2", origin="b/x.cg")
    assert "collide here (from a/x.cg and b/x.cg)" in str(ei.value) and ei.value.exit_code == 2
    assert os.listdir(tmp_path) == []


def test_full_disk_leaves_nothing(tmp_path, monkeypatch):
    keep = tmp_path / "keep.frag"
    keep.write_text("previous")
    real = outputs._write_all
    calls = []

    def full(fd, data):
        calls.append(fd)
        if len(calls) == 2:
            os.write(fd, data[: len(data) // 2])
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd, data)
    monkeypatch.setattr(outputs, "_write_all", full)
    before = tree(tmp_path)
    with pytest.raises(OutputError) as ei:
        write_all({tmp_path / "a.frag": "a" * 1000, keep: "b" * 1000})
    assert str(ei.value) == f"{keep}: error: cannot write: No space left on device (ENOSPC)"
    assert ei.value.exit_code == 3
    assert tree(tmp_path) == before


def test_interrupt_inside_the_block_writes_nothing(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with Outputs() as out:
            out.add(tmp_path / "a.frag", "a")
            raise KeyboardInterrupt
    assert os.listdir(tmp_path) == []


def test_interrupt_while_staging_removes_the_temporaries(tmp_path, monkeypatch):
    real = outputs._write_all
    n = []

    def interrupted(fd, data):
        n.append(1)
        if len(n) == 3:
            raise KeyboardInterrupt
        real(fd, data)
    monkeypatch.setattr(outputs, "_write_all", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_all({tmp_path / f"{i}.frag": "x" for i in range(5)})
    assert os.listdir(tmp_path) == []


def test_read_only_folder(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders (the CLI fault test uses a read-only mount instead)")
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o555)
    try:
        with pytest.raises(OutputError) as ei:
            write_all({d / "x.frag": "x"})
        assert str(ei.value) == f"{d / 'x.frag'}: error: cannot write: Permission denied (EACCES)"
        assert ei.value.exit_code == 3
    finally:
        d.chmod(0o755)


# ---- many outputs: fsyncs side by side, windowed, errors as a one-by-one staging meets them -----------

def _many(tmp_path, n):
    return {tmp_path / f"{i:03}.frag": f"out {i}\n" for i in range(n)}


def test_many_outputs_are_each_fsynced_before_any_rename_and_at_most_a_window_open(tmp_path, monkeypatch):
    real_fsync, real_replace = os.fsync, os.replace
    synced, open_at_once = set(), []

    def fsync(fd):
        synced.add(os.readlink(f"/proc/self/fd/{fd}"))
        open_at_once.append(len(os.listdir("/proc/self/fd")))
        real_fsync(fd)

    def replace(src, dst):
        assert len(synced) == n and os.path.abspath(src) in synced     # every temporary synced first
        real_replace(src, dst)
    n = 2 * outputs.SYNC_WINDOW + 5
    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", replace)
    before = len(os.listdir("/proc/self/fd"))
    files = _many(tmp_path, n)
    write_all(files)
    assert all(p.read_text() == text for p, text in files.items())
    assert sorted(os.listdir(tmp_path)) == sorted(p.name for p in files)
    assert max(open_at_once) <= before + outputs.SYNC_WINDOW + outputs.SYNC_THREADS


def test_many_outputs_fsync_side_by_side(tmp_path, monkeypatch):
    # How many fsyncs are in flight at once, each held long enough for the others to start. (A barrier
    # of two was flaky, ~1 run in 20: the last thread's first fsync could be left waiting for a partner
    # that only its own second one would have been.)
    import threading
    import time
    real_fsync = os.fsync
    lock = threading.Lock()
    active = [0, 0]                               # in flight now, the most at once

    def fsync(fd):
        with lock:
            active[0] += 1
            active[1] = max(active)
        time.sleep(0.02)
        real_fsync(fd)
        with lock:
            active[0] -= 1
    monkeypatch.setattr(os, "fsync", fsync)
    write_all(_many(tmp_path, 16))
    assert len(os.listdir(tmp_path)) == 16
    assert active[1] >= 2, active


@pytest.mark.parametrize("sync_fails,write_fails,expected", [
    (5, 9, 5),         # an fsync fails before a later write does: one by one, the fsync is met first
    (9, 5, 5),         # a write fails first: the later fsync would never have run
    (70, None, 70),    # in the second window
])
def test_many_outputs_report_the_error_met_first_and_write_nothing(tmp_path, monkeypatch, sync_fails,
                                                                   write_fails, expected):
    real_fsync, real_write = os.fsync, outputs._write_all
    names = {}

    def fsync(fd):
        if os.readlink(f"/proc/self/fd/{fd}").split("/")[-1].startswith(f".{sync_fails:03}.frag"):
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        real_fsync(fd)

    def write(fd, data):
        if write_fails is not None and data == f"out {write_fails}\n".encode():
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_write(fd, data)
    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(outputs, "_write_all", write)
    with pytest.raises(OutputError) as ei:
        write_all(_many(tmp_path, 80))
    assert ei.value.path == str(tmp_path / f"{expected:03}.frag")
    reason = "Input/output error (EIO)" if expected == sync_fails else "No space left on device (ENOSPC)"
    assert str(ei.value).endswith(f"error: cannot write: {reason}")
    assert os.listdir(tmp_path) == []
