"""A JSON-RPC client of our own that drives `fsmlang lsp` over its real stdin/stdout, as editors do."""

from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
import time
from pathlib import Path

TIMEOUT = 60.0  # [s] the longest any test waits for one answer (the machine is shared and slow)


class LspClient:
    """One server process; requests wait for their answer, notifications are collected."""

    def __init__(self, *args: str, cwd: str | Path | None = None):
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.proc = subprocess.Popen([sys.executable, "-m", "fsmlang.cli", "lsp", *args],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, cwd=cwd, env=env)
        self.messages: queue.Queue = queue.Queue()
        self.notifications: list[dict] = []
        self.next_id = 0
        self._lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        out = self.proc.stdout
        while True:
            length = None
            while True:
                line = out.readline()
                if not line:
                    self.messages.put(None)
                    return
                line = line.strip()
                if not line:
                    break
                name, _, value = line.decode().partition(":")
                if name.lower() == "content-length":
                    length = int(value)
            body = out.read(length)
            self.messages.put(json.loads(body))

    def send(self, message: dict) -> None:
        body = json.dumps(message).encode()
        with self._lock:
            self.proc.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
            self.proc.stdin.flush()

    def notify(self, method: str, params: dict | None = None) -> None:
        self.send({"jsonrpc": "2.0", "method": method, "params": params or {}})

    def request(self, method: str, params: dict | None = None, timeout: float = TIMEOUT) -> dict:
        """The whole response message (with "result" or "error")."""
        self.next_id += 1
        rid = self.next_id
        self.send({"jsonrpc": "2.0", "id": rid, "method": method, "params": params or {}})
        return self._until(lambda m: m.get("id") == rid and "method" not in m, timeout)

    def result(self, method: str, params: dict | None = None):
        response = self.request(method, params)
        assert "error" not in response, response
        return response["result"]

    def _until(self, pred, timeout: float) -> dict:
        deadline = time.monotonic() + timeout
        for m in self.notifications:
            if pred(m):
                self.notifications.remove(m)
                return m
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("no answer from the server")
            try:
                m = self.messages.get(timeout=left)
            except queue.Empty as e:
                raise TimeoutError("no answer from the server") from e
            if m is None:
                raise EOFError("the server ended: " + self.proc.stderr.read().decode(errors="replace"))
            if "method" in m and "id" in m:  # a request from the server (e.g. registerCapability)
                self.send({"jsonrpc": "2.0", "id": m["id"], "result": None})
                continue
            if pred(m):
                return m
            if "method" in m:
                self.notifications.append(m)

    def wait_notification(self, method: str, pred=lambda p: True, timeout: float = TIMEOUT) -> dict:
        """The params of the first notification `method` whose params satisfy `pred`."""
        m = self._until(lambda m: m.get("method") == method and pred(m.get("params")), timeout)
        return m["params"]

    def diagnostics(self, uri: str, version: int | None = None, pred=lambda ds: True,
                    timeout: float = TIMEOUT) -> list[dict]:
        """The next diagnostics published for `uri` (of `version`) that satisfy `pred`."""
        params = self.wait_notification(
            "textDocument/publishDiagnostics",
            lambda p: p["uri"] == uri and (version is None or p.get("version") == version)
            and pred(p["diagnostics"]), timeout)
        return params["diagnostics"]

    def initialize(self, root: Path | None = None, options: dict | None = None) -> dict:
        params = {"processId": os.getpid(), "capabilities": {},
                  "initializationOptions": {"staticDelay": 0.0, "exploreDelay": 0.05, **(options or {})}}
        if root is not None:
            params["rootUri"] = root.resolve().as_uri()
            params["workspaceFolders"] = [{"uri": root.resolve().as_uri(), "name": root.name}]
        result = self.result("initialize", params)
        self.notify("initialized")
        return result

    def open(self, path: Path, text: str | None = None, version: int = 1) -> str:
        uri = path.resolve().as_uri()
        self.notify("textDocument/didOpen", {"textDocument": {
            "uri": uri, "languageId": "fsp", "version": version,
            "text": path.read_text() if text is None else text}})
        return uri

    def change(self, uri: str, text: str, version: int) -> None:
        self.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": version},
                                               "contentChanges": [{"text": text}]})

    def close(self) -> int:
        """shutdown + exit; the server's exit code."""
        try:
            self.request("shutdown", timeout=20)
            self.notify("exit")
            return self.proc.wait(timeout=20)
        except Exception:
            self.proc.kill()
            self.proc.wait()
            raise
        finally:
            for f in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
                f.close()
