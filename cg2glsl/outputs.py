"""Writing a command's outputs: all of them or none, never a half-written file.

    from cg2glsl.outputs import Outputs, OutputError
    try:
        with Outputs(create_under=out_dir) as out:     # create_under: None for -o/--reflect style paths
            out.add("a.frag", glsl)                     # str or bytes; "-" is stdout
            out.add("a.json", reflection_json)
    except OutputError as e:                            # nothing was written; e.path, e.reason, e.exit_code
        print(e, file=sys.stderr)                       # "a.json: error: cannot write: Permission denied"
        sys.exit(e.exit_code)

`add` only records. Leaving the `with` block normally commits in two phases:
every regular-file output is first written whole to a temporary file beside
its destination and fsync'ed (any error here removes every temporary file and
nothing at all has changed), then each is renamed over its destination.
Only after that are the outputs that cannot be staged written: character
devices, FIFOs and sockets (opened and written directly, as a C compiler
does) and stdout. Leaving the block by an exception (Ctrl-C included)
removes the temporary files and folders it made and writes nothing.

What a destination is decides how it is written:
  - missing or a regular file: atomic replace; a new file gets the mode
    open() would give under the umask, a replaced one keeps its mode;
  - a symlink: the same, through the link to its final target (the link stays);
  - a character device, FIFO or socket: written in place;
  - a folder: an error.
Missing parent folders are an error unless the path lies under
`create_under` (an --out-dir), whose tree is created (and removed again on
failure, as far as it is still empty).

Only the standard library's os/stat/errno/sys: cheap to import on the translate path.
"""
from __future__ import annotations

import errno
import os
import stat
import sys

# errno -> exit status: the path named cannot be an output (usage, 2) or the
# system refused to write it (environment, 3).
USAGE_ERRNOS = {errno.ENOENT, errno.ENOTDIR, errno.EISDIR, errno.ENAMETOOLONG, errno.ELOOP}
TEMP_TAG = ".cg2glsl-tmp"
# From SYNC_MIN outputs on, staging fsyncs SYNC_WINDOW temporary files at a time from SYNC_THREADS
# threads (a window bounds the files held open); fewer are staged one by one without a thread.
SYNC_MIN, SYNC_WINDOW, SYNC_THREADS = 8, 64, 8


class OutputError(Exception):
    """An output that cannot be written; str() is the one-line diagnostic."""

    def __init__(self, path: str, reason: str, exit_code: int = 3):
        super().__init__(f"{path}: error: {reason}")
        self.path, self.reason, self.exit_code = path, reason, exit_code

    @classmethod
    def from_os(cls, path: str, e: OSError, what: str = "cannot write") -> "OutputError":
        code = 2 if e.errno in USAGE_ERRNOS else 3
        name = errno.errorcode.get(e.errno or 0, "")
        detail = e.strerror or str(e)
        return cls(path, f"{what}: {detail}" + (f" ({name})" if name else ""), code)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class _Entry:
    __slots__ = ("path", "data", "origin", "dest", "kind", "mode", "tmp")

    def __init__(self, path: str, data: bytes, origin: str | None):
        self.path, self.data, self.origin = path, data, origin
        self.dest = path          # where the bytes go (a symlink's final target)
        self.kind = "file"        # "file" (atomic), "direct" (device/FIFO/socket) or "stdout"
        self.mode = 0o666
        self.tmp: str | None = None


class Outputs:
    """A staged set of outputs, committed together (see the module docstring)."""

    def __init__(self, *, create_under: str | None = None, stdout=None):
        self.create_under = os.path.abspath(create_under) if create_under else None
        self.stdout = stdout
        self._entries: list[_Entry] = []
        self._made_dirs: list[str] = []
        self._done = False

    # ---- recording
    def add(self, path: str, data: str | bytes, *, origin: str | None = None) -> None:
        """Stage `data` for `path`; `origin` (the input it comes from) names both sides of a collision."""
        if isinstance(data, str):
            data = data.encode("utf-8", "surrogateescape")
        self._entries.append(_Entry(os.fspath(path), data, origin))

    def __len__(self) -> int:
        return len(self._entries)

    def __enter__(self) -> "Outputs":
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc_type is None:
            self.commit()
        else:
            self.abort()
        return False

    # ---- committing
    def commit(self) -> None:
        if self._done:
            return
        self._done = True
        try:
            self._resolve()
            self._stage_all([e for e in self._entries if e.kind == "file"])
            for e in self._entries:
                if e.kind == "file":
                    try:
                        os.replace(e.tmp, e.dest)
                    except OSError as err:
                        raise OutputError.from_os(e.path, err) from None
                    e.tmp = None
            for e in self._entries:
                if e.kind == "direct":
                    self._write_direct(e)
                elif e.kind == "stdout":
                    self._write_stdout(e)
        except BaseException:
            self._cleanup()
            raise
        self._made_dirs = []

    def abort(self) -> None:
        self._done = True
        self._cleanup()

    def _cleanup(self) -> None:
        for e in self._entries:
            if e.tmp:
                try:
                    os.unlink(e.tmp)
                except OSError:
                    pass
                e.tmp = None
        for d in reversed(self._made_dirs):
            try:
                os.rmdir(d)           # only if still empty: a concurrent run may be using it
            except OSError:
                pass
        self._made_dirs = []

    def _resolve(self) -> None:
        """Classify every destination and reject collisions, before anything is written."""
        seen: dict[str, _Entry] = {}
        mask = None
        for e in self._entries:
            if e.path == "-":
                e.kind = "stdout"
                continue
            if not e.path:
                raise OutputError("''", "empty output path", 2)
            try:
                e.dest = os.path.realpath(e.path)      # a symlink (chain) writes through to its target
                st = os.stat(e.dest)
            except FileNotFoundError:
                st = None
            except OSError as err:
                raise OutputError.from_os(e.path, err) from None
            if st is not None:
                if stat.S_ISDIR(st.st_mode):
                    raise OutputError(e.path, "is a folder, not a file", 2)
                if stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode) or stat.S_ISSOCK(st.st_mode):
                    e.kind = "direct"
                elif stat.S_ISBLK(st.st_mode):
                    raise OutputError(e.path, "is a block device; refusing to write it", 2)
                else:
                    e.mode = stat.S_IMODE(st.st_mode)
            else:
                if mask is None:
                    mask = _umask()
                e.mode = 0o666 & ~mask
            key = os.path.normcase(e.dest)
            if key in seen and e.kind != "direct":
                other = seen[key]
                both = (f" (from {other.origin} and {e.origin})" if other.origin and e.origin
                        and other.origin != e.origin else "")
                raise OutputError(e.path, f"two outputs of this command collide here{both}; nothing written", 2)
            seen[key] = e
            if e.kind == "file":
                self._parent(e)

    def _parent(self, e: _Entry) -> None:
        folder = os.path.dirname(e.dest) or "."
        if os.path.isdir(folder):
            return
        under = self.create_under
        if under and (folder == under or folder.startswith(under.rstrip(os.sep) + os.sep)):
            missing = []
            d = folder
            while not os.path.isdir(d) and d != os.path.dirname(d):
                missing.append(d)
                d = os.path.dirname(d)
            for d in reversed(missing):
                try:
                    os.mkdir(d)
                except FileExistsError:
                    if not os.path.isdir(d):
                        raise OutputError(e.path, f"cannot create folder {d}: a file is in the way", 2) from None
                    continue
                except OSError as err:
                    raise OutputError.from_os(e.path, err, f"cannot create folder {d}") from None
                self._made_dirs.append(d)
            return
        if os.path.lexists(folder) or _file_on_the_way(folder):
            raise OutputError(e.path, f"cannot write: {_first_non_folder(folder)} is not a folder", 2)
        raise OutputError(e.path, f"cannot write: folder {os.path.dirname(e.path) or folder} does not exist", 2)

    def _stage_all(self, entries: list[_Entry]) -> None:
        """Stage every entry, in order; many at once are written in windows whose fsyncs run side by side.

        One fsync after another waits for one journal commit after another (168 outputs: 65 ms on
        a quiet disk, 1.1 s while other processes write); issued together, the filesystem commits
        them in a few. The error raised is the one a one-by-one staging would meet first."""
        if len(entries) < SYNC_MIN:
            for e in entries:
                self._stage(e)
            return
        for at in range(0, len(entries), SYNC_WINDOW):
            opened: list[tuple[_Entry, int]] = []
            errors: list[OSError | None] = []
            failed = None
            try:
                for e in entries[at:at + SYNC_WINDOW]:
                    try:
                        opened.append((e, self._write_tmp(e)))
                    except OutputError as err:
                        failed = err
                        break
                errors = _sync_all([fd for _e, fd in opened])
            finally:
                for i, (_e, fd) in enumerate(opened):
                    try:
                        os.close(fd)
                    except OSError as err:    # as in _stage, a failing close is what is reported
                        if i < len(errors):
                            errors[i] = err
            for (e, _fd), err in zip(opened, errors):
                if err is not None:
                    raise OutputError.from_os(e.path, err) from None
            if failed is not None:
                raise failed

    def _stage(self, e: _Entry) -> None:
        fd = self._write_tmp(e)
        try:
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
        except OSError as err:
            raise OutputError.from_os(e.path, err) from None

    def _write_tmp(self, e: _Entry) -> int:
        """A temporary file beside e's destination with its data and mode, still open (e.tmp names it)."""
        folder = os.path.dirname(e.dest) or "."
        base = os.path.basename(e.dest)
        flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
        for n in range(100):
            tmp = os.path.join(folder, f".{base[:64]}.{os.getpid()}.{n}{TEMP_TAG}")
            try:
                fd = os.open(tmp, flags, 0o600)
                break
            except FileExistsError:
                continue
            except OSError as err:
                raise OutputError.from_os(e.path, err) from None
        else:
            raise OutputError(e.path, "cannot create a temporary file beside it")
        e.tmp = tmp
        try:
            _write_all(fd, e.data)
            os.fchmod(fd, e.mode)
        except OSError as err:
            os.close(fd)
            raise OutputError.from_os(e.path, err) from None
        return fd

    def _write_direct(self, e: _Entry) -> None:
        try:
            if stat.S_ISSOCK(os.stat(e.dest).st_mode):
                import socket
                with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
                    sock.connect(e.dest)
                    sock.sendall(e.data)
                return
            fd = os.open(e.dest, os.O_WRONLY | getattr(os, "O_CLOEXEC", 0))
            try:
                _write_all(fd, e.data)
            finally:
                os.close(fd)
        except OSError as err:
            raise OutputError.from_os(e.path, err) from None

    def _write_stdout(self, e: _Entry) -> None:
        out = self.stdout or sys.stdout
        buf = getattr(out, "buffer", None)
        if buf is not None:
            out.flush()
            buf.write(e.data)
            buf.flush()
        else:
            out.write(e.data.decode("utf-8", "replace"))
            out.flush()


def _sync_all(fds: list[int]) -> list[OSError | None]:
    """fsync every fd, SYNC_THREADS at a time (fsync releases the GIL); each one's error or None.
    Anything else a thread meets is raised here (the first fd's in order)."""
    import threading
    errors: list[OSError | None] = [None] * len(fds)
    other: list[BaseException | None] = [None] * len(fds)

    def sync(first: int) -> None:
        for i in range(first, len(fds), SYNC_THREADS):
            try:
                os.fsync(fds[i])
            except OSError as err:
                errors[i] = err
            except BaseException as err:     # never lost in a thread: the commit must not go on
                other[i] = err
                return
    threads = [threading.Thread(target=sync, args=(k,), daemon=True) for k in range(min(SYNC_THREADS, len(fds)))]
    for t in threads:
        t.start()
    try:
        for t in threads:
            t.join()
    except BaseException:        # Ctrl-C: let the fsyncs end before their fds are closed under them
        for t in threads:
            t.join()
        raise
    for i, err in enumerate(other):
        if err is not None and all(e is None for e in errors[:i]):
            raise err
    return errors


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def _file_on_the_way(folder: str) -> bool:
    return _first_non_folder(folder) != folder


def _first_non_folder(folder: str) -> str:
    """The first existing component of `folder` that is not a folder (or `folder` itself)."""
    parts = []
    d = folder
    while d and d != os.path.dirname(d):
        parts.append(d)
        d = os.path.dirname(d)
    for p in reversed(parts):
        if os.path.lexists(p) and not os.path.isdir(p):
            return p
    return folder


def write_all(files: dict[str, str | bytes], *, create_under: str | None = None) -> None:
    """Write several outputs together (raises OutputError; nothing written then)."""
    with Outputs(create_under=create_under) as out:
        for path, data in files.items():
            out.add(path, data)
