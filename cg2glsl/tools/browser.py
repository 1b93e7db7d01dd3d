"""Open an HTML page in headless Chromium and report what a person would see go wrong.

``check_page(path, screenshot=PNG)`` loads ``file://path`` through the DevTools protocol over
``--remote-debugging-pipe`` (no network port, no extra Python package), and returns a
``PageCheck``: every ``<img>`` with whether it loaded, every console error, uncaught
exception, failed request and browser-log error, and the first screen as a PNG.
Raises ``BrowserMissing`` when no Chromium is installed.
"""
from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


class BrowserMissing(RuntimeError):
    """No headless Chromium on this machine."""


class BrowserError(RuntimeError):
    """Chromium started but the page could not be checked (crash, timeout ...)."""


def browser_path() -> str | None:
    env = os.environ.get("CG2GLSL_CHROMIUM")
    if env:
        return env if os.path.exists(env) else shutil.which(env)
    for c in CANDIDATES:
        p = shutil.which(c)
        if p:
            return p
    return None


@dataclass
class PageCheck:
    url: str
    images: list = field(default_factory=list)     # [{"src", "loaded", "width", "height"}]
    errors: list = field(default_factory=list)     # console errors, exceptions, failed loads
    title: str = ""

    @property
    def broken_images(self) -> list:
        return [i for i in self.images if not i["loaded"]]

    @property
    def ok(self) -> bool:
        return not self.errors and not self.broken_images


class _Pipe:
    """CDP over --remote-debugging-pipe: JSON messages separated by NUL bytes on fds 3 / 4."""

    def __init__(self, exe: str, profile: str):
        to_child_r, self._w = os.pipe()
        self._r, from_child_w = os.pipe()

        def fds():                       # runs in the child: its fds 3 and 4 become the pipe
            import fcntl
            a = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)
            os.set_inheritable(3, True)
            os.set_inheritable(4, True)

        args = [exe, "--headless=new", "--remote-debugging-pipe", "--no-first-run", "--no-default-browser-check",
                "--disable-gpu", "--disable-extensions", "--disable-background-networking", "--mute-audio",
                "--disable-features=Translate,MediaRouter", "--hide-scrollbars",
                f"--user-data-dir={profile}", "about:blank"]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            args.insert(1, "--no-sandbox")       # Chromium refuses to run as root with its sandbox
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, preexec_fn=fds, close_fds=False)
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        self._id = 0
        self.events: list = []

    def send(self, method: str, params: dict | None = None, session: str | None = None,
             timeout: float = 30.0) -> dict:
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        want = self._id
        deadline = time.monotonic() + timeout
        while True:
            m = self._read(deadline)
            if m.get("id") == want:
                if "error" in m:
                    raise BrowserError(f"{method}: {m['error'].get('message')}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method: str, timeout: float = 30.0) -> dict:
        deadline = time.monotonic() + timeout
        for i, m in enumerate(self.events):
            if m.get("method") == method:
                return self.events.pop(i)
        while True:
            m = self._read(deadline)
            if m.get("method") == method:
                return m
            self.events.append(m)

    def _read(self, deadline: float) -> dict:
        import select
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError("Chromium did not answer in time")
            ready, _, _ = select.select([self._r], [], [], left)
            if not ready:
                continue
            chunk = os.read(self._r, 1 << 16)
            if not chunk:
                raise BrowserError("Chromium exited")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except (BrowserError, OSError):
            pass
        for fd in (self._w, self._r):
            try:
                os.close(fd)
            except OSError:
                pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


_IMAGES_JS = ("JSON.stringify({title: document.title, images: Array.from(document.images).map(i => "
              "({src: i.getAttribute('src'), loaded: i.complete && i.naturalWidth > 0, "
              "width: i.naturalWidth, height: i.naturalHeight}))})")


def check_page(path: str, screenshot: str | None = None, *, width: int = 1280, height: int = 900,
               timeout: float = 60.0) -> PageCheck:
    exe = browser_path()
    if exe is None:
        raise BrowserMissing("no Chromium found (Debian: apt-get install chromium; or set CG2GLSL_CHROMIUM)")
    url = "file://" + os.path.abspath(path)
    with tempfile.TemporaryDirectory(prefix="cg2glsl-chromium-") as profile:
        pipe = _Pipe(exe, profile)
        try:
            target = pipe.send("Target.createTarget", {"url": "about:blank"}, timeout=timeout)["targetId"]
            sid = pipe.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                pipe.send(f"{domain}.enable", session=sid)
            pipe.send("Emulation.setDeviceMetricsOverride", {"width": width, "height": height,
                                                             "deviceScaleFactor": 1, "mobile": False}, session=sid)
            nav = pipe.send("Page.navigate", {"url": url}, session=sid)
            if nav.get("errorText"):
                raise BrowserError(f"{url}: {nav['errorText']}")
            pipe.wait_event("Page.loadEventFired", timeout=timeout)
            r = pipe.send("Runtime.evaluate", {"expression": _IMAGES_JS, "returnByValue": True}, session=sid)
            info = json.loads(r["result"]["value"])
            check = PageCheck(url, info["images"], [], info.get("title", ""))
            if screenshot:
                shot = pipe.send("Page.captureScreenshot", {"format": "png"}, session=sid)
                os.makedirs(os.path.dirname(os.path.abspath(screenshot)), exist_ok=True)
                with open(screenshot, "wb") as f:
                    f.write(base64.b64decode(shot["data"]))
            for m in pipe.events:
                check.errors.extend(_errors(m))
            return check
        finally:
            pipe.close()


def _errors(m: dict) -> list[str]:
    method, p = m.get("method"), m.get("params", {})
    if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
        return ["console: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))]
    if method == "Runtime.exceptionThrown":
        d = p.get("exceptionDetails", {})
        return ["exception: " + (d.get("exception", {}).get("description") or d.get("text", ""))]
    if method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
        e = p["entry"]
        return [f"log ({e.get('source')}): {e.get('text')} {e.get('url', '')}".strip()]
    if method == "Network.loadingFailed" and not p.get("canceled"):
        return [f"failed to load: {p.get('errorText')} ({p.get('type')})"]
    return []
