"""The language server: LSP requests and notifications wired to the feature modules, on pygls.

Each change of a document starts one check task for it (the previous one is cancelled): after a short
pause the static checks run in a thread, and their diagnostics are published; after a longer pause the
explored checks run in a worker process within the state budget, which is killed if the text changes
first. A request that fails answers with an error (or nothing) and the session goes on.
"""

from __future__ import annotations

import asyncio
import json
import logging
import math
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from lsprotocol import types as T
from pygls.exceptions import JsonRpcException
from pygls.lsp.server import LanguageServer
from pygls.protocol import LanguageServerProtocol
from pygls.uris import to_fs_path

from .._version import __version__
from .analysis import Analysis, Superseded, analyse_static
from .compiled import CompiledProcesses
from .incremental import ChunkCache
from .index import Index, Lines, index_text, lines_of
from .problems import Problem
from .workspace import Files

log = logging.getLogger(__name__)

DEFAULT_MAX_STATES = 100_000  # states the explored checks may visit per target while editing
STATIC_DELAY = 0.15  # [s] typing pause before the static checks
EXPLORE_DELAY = 0.6  # [s] further pause before the explored checks
EXPLORE_TIMEOUT = 300.0  # [s] a worker still running after this is killed
WAIT_FOR_ANALYSIS = 5.0  # [s] a request waits this long for the current text's static checks
WAIT_FOR_INDEX = 120.0  # [s] and then this long for its index, rather than making a second one
_SEVERITY = {"error": T.DiagnosticSeverity.Error, "warning": T.DiagnosticSeverity.Warning,
             "note": T.DiagnosticSeverity.Information}


@dataclass
class Settings:
    """What the client may set (initializationOptions or the `fsmlang` configuration section)."""

    max_states: int = DEFAULT_MAX_STATES
    static_delay: float = STATIC_DELAY
    explore_delay: float = EXPLORE_DELAY
    explore: bool = True

    def update(self, options: object) -> list[str]:
        """Take the known keys of a client's options; an ill-typed or out-of-range value is ignored
        and a warning about it returned (and logged), the setting keeping its value."""
        if not isinstance(options, dict):
            return []
        nested = options.get("fsmlang")
        options = nested if isinstance(nested, dict) else options
        warnings = []
        for key, attr, read in _OPTIONS:
            if key not in options:
                continue
            value = read(options[key])
            if value is None:
                shown = repr(options[key])
                warnings.append(f"fsmlang: ignored the setting {key} = "
                                f"{shown if len(shown) <= 60 else shown[:60] + '...'}: "
                                f"{_OPTION_HELP[key]}")
                log.warning("%s", warnings[-1])
            else:
                setattr(self, attr, value)
        return warnings


def _count(value: object) -> int | None:
    """A state budget: a whole number from 1 to 10^9 (None when it is not one)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    if isinstance(value, float) and not (math.isfinite(value) and value.is_integer()):
        return None
    return int(value) if 1 <= value <= 10 ** 9 else None


def _delay(value: object) -> float | None:
    """A pause in seconds from 0 to 60 (None when it is not one)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) and 0 <= value <= 60 else None


def _switch(value: object) -> bool | None:
    return value if isinstance(value, bool) else None


_OPTIONS = (("maxStates", "max_states", _count), ("staticDelay", "static_delay", _delay),
            ("exploreDelay", "explore_delay", _delay), ("explore", "explore", _switch))
_OPTION_HELP = {"maxStates": "it must be a whole number from 1 to 1000000000",
                "staticDelay": "it must be a number of seconds from 0 to 60",
                "exploreDelay": "it must be a number of seconds from 0 to 60",
                "explore": "it must be true or false"}


@dataclass
class Document:
    """An open document: the text's version, its latest finished analysis and its check task."""

    uri: str
    path: str
    version: int
    text: str
    analysis: Analysis | None = None
    ready: asyncio.Future | None = None  # resolves to the analysis of `version`
    # (version, the future of its index being made in the index thread): shared by the check task,
    # which starts it once the static diagnostics are out, and the requests, which start it sooner
    index_job: tuple[int, asyncio.Future] | None = None
    task: asyncio.Task | None = None
    sizes: dict[str, tuple[int, int]] = field(default_factory=dict)
    chunks: ChunkCache = field(default_factory=ChunkCache)  # used by the check thread only
    compiled: CompiledProcesses = field(default_factory=CompiledProcesses)  # (likewise)
    # (version, index) of the newest text indexed: made once per version, by the check thread or a
    # request, and shared, so a large file is not indexed again for every request while it is checked
    indexed: tuple[int, Index] | None = None

    def index_of(self, version: int) -> Index | None:
        """The index of `version` if it has been made."""
        return self.indexed[1] if self.indexed is not None and self.indexed[0] == version else None


class _Protocol(LanguageServerProtocol):
    """pygls's protocol, but a request whose params cannot be read is answered with the error
    (pygls only logs it, and the client would wait for an answer forever)."""

    def structure_message(self, data: dict):
        try:
            return super().structure_message(data)
        except JsonRpcException as e:
            if isinstance(data, dict) and "id" in data and "method" in data:
                self._send_response(data["id"], error=T.ResponseError(
                    code=e.code, message=f"{data['method']}: {e.message or 'unreadable params'}"))
            raise


class FspServer(LanguageServer):
    """pygls's server with the open documents, the workspace's files and the check tasks."""

    def __init__(self, settings: Settings | None = None):
        super().__init__("fsmlang", __version__, text_document_sync_kind=T.TextDocumentSyncKind.Incremental,
                         protocol_cls=_Protocol)
        self.settings = settings or Settings()
        self.docs: dict[str, Document] = {}
        self.files = Files(self._live_index)
        self.pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="fsmlang-check")
        self.index_pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="fsmlang-index")
        self.closing = False  # the client asked to shut down: no more checks, no more messages
        self._reporting = False

    def _live_index(self, path: str):
        from pathlib import Path

        want = Path(path).resolve()
        for d in self.docs.values():
            if d.analysis is not None and d.analysis.text == d.text and Path(d.path).resolve() == want:
                return d.analysis.index
        return None

    def note(self, message: str, kind: T.MessageType = T.MessageType.Log) -> None:
        """A line in the client's log of this server (none once the client asked to shut down)."""
        if not self.closing:
            self.window_log_message(T.LogMessageParams(type=kind, message=message))

    def start_io(self, stdin=None, stdout=None) -> None:
        """pygls's stdio server, but reading with `framing.run_framed`: a framing error is
        logged (or answered) and the session goes on from the next header."""
        from pygls.io_ import StdoutWriter

        from .framing import CHUNK, FrameReader, run_framed

        self._stop_event = threading.Event()
        source = stdin or sys.stdin.buffer
        read = getattr(source, "read1", source.read)
        self.protocol.set_writer(StdoutWriter(stdout or sys.stdout.buffer))

        async def main() -> None:
            loop = asyncio.get_running_loop()
            reader = FrameReader(lambda: loop.run_in_executor(self.thread_pool, read, CHUNK))
            await run_framed(self._stop_event, reader, self.protocol, self.report_server_error)

        try:
            asyncio.run(main())
        except BrokenPipeError:
            log.error("the connection to the client is lost: shutting down")
        except (KeyboardInterrupt, SystemExit):
            pass
        finally:
            self.shutdown()

    def report_server_error(self, error: Exception, source) -> None:
        """pygls's report (a message to the user), but never while reporting or shutting down:
        a report that fails to send would report itself again."""
        if self.closing or self._reporting:
            log.error("%s", error)
            return
        self._reporting = True
        try:
            super().report_server_error(error, source)
        finally:
            self._reporting = False

    async def stop_checks(self) -> None:
        """Cancel every check task and wait for them (their worker processes are killed)."""
        self.closing = True
        tasks = [d.task for d in self.docs.values() if d.task is not None and not d.task.done()]
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)

    # ---- checking ----------------------------------------------------------------------------
    def changed(self, uri: str, version: int, text: str) -> None:
        """A document's text is new: cancel its running check, start the next."""
        if self.closing:
            return
        doc = self.docs.get(uri)
        if doc is None:
            doc = self.docs[uri] = Document(uri, to_fs_path(uri) or uri, version, text)
        elif doc.task is not None and not doc.task.done():
            doc.task.cancel()
        doc.version, doc.text = version, text
        loop = asyncio.get_running_loop()
        doc.ready = loop.create_future()
        doc.task = loop.create_task(self._check(doc, version, text, doc.ready))

    async def _check(self, doc: Document, version: int, text: str, ready: asyncio.Future) -> None:
        loop = asyncio.get_running_loop()
        try:
            await asyncio.sleep(self.settings.static_delay)
            analysis = await loop.run_in_executor(self.pool, analyse_static, text, doc.path,
                                                  lambda: self.closing or doc.version != version,
                                                  doc.chunks, doc.compiled)
        except Superseded:
            return
        except asyncio.CancelledError:
            raise
        if doc.version != version:
            return
        self.publish(doc, analysis.problems, analysis.lines)  # before the index: it takes longer
        index = doc.index_of(version)
        if index is not None:
            self._install(doc, version, analysis, index, ready)
        else:  # made beside the explored checks (their worker is a process of its own)
            job = self._index_job(doc)
            job.add_done_callback(lambda job: job.cancelled() or job.exception() is not None
                                  or self._install(doc, version, analysis, job.result(), ready))
        if analysis.has_errors or analysis.loaded is None or not self.settings.explore:
            return
        await asyncio.sleep(self.settings.explore_delay)
        explored = await self._explore(doc, version, text)
        if explored is not None and doc.version == version:
            problems, doc.sizes = explored
            self.publish(doc, problems, analysis.lines)

    @staticmethod
    def _install(doc: Document, version: int, analysis: Analysis, index: Index,
                 ready: asyncio.Future) -> None:
        """The analysis of `version`, its index made, is what requests get (unless the text moved on)."""
        if doc.version != version:
            return
        doc.indexed, analysis.index = (version, index), index
        doc.analysis = analysis
        if not ready.done():
            ready.set_result(analysis)

    async def _explore(self, doc: Document, version: int, text: str):
        """(problems, sizes) from a worker process; None when it failed (logged) or was cancelled."""
        request = json.dumps({"text": text, "path": doc.path, "max_states": self.settings.max_states})
        proc = await asyncio.create_subprocess_exec(
            sys.executable, "-m", "fsmlang.lsp.worker", stdin=asyncio.subprocess.PIPE,
            stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE)
        self.note(f"exploring {doc.uri} version {version} in process {proc.pid}")
        try:
            out, err = await asyncio.wait_for(proc.communicate(request.encode()), EXPLORE_TIMEOUT)
        except (asyncio.CancelledError, asyncio.TimeoutError) as e:
            if proc.returncode is None:
                proc.kill()
                await proc.wait()
            self.note(f"explore of {doc.uri} version {version} in process {proc.pid} cancelled")
            if isinstance(e, asyncio.CancelledError):
                raise
            return None
        try:
            answer = json.loads(out)
            problems = [Problem.from_json(p) for p in answer["problems"]]
            sizes = {k: (v[0], v[1]) for k, v in answer["sizes"].items()}
        except (ValueError, KeyError, TypeError):
            self.note(f"explore of {doc.uri} failed (exit {proc.returncode}): {err.decode(errors='replace')}",
                      T.MessageType.Warning)
            return None
        self.note(f"explored {doc.uri} version {version}: {len(problems)} problems")
        return problems, sizes

    def publish(self, doc: Document, problems: list[Problem], lines: Lines | None = None) -> None:
        """Send the problems of `doc` as LSP diagnostics, placed on the analysed text (`lines`)."""
        if lines is None:
            lines = doc.analysis.lines if doc.analysis else lines_of(doc.text)
        self.text_document_publish_diagnostics(T.PublishDiagnosticsParams(
            uri=doc.uri, version=doc.version, diagnostics=[to_lsp(lines, p) for p in problems]))

    def _index_job(self, doc: Document) -> asyncio.Future:
        """The index of the document's current version, made in a thread of its own (so that the
        next version's checks need not wait for it); started now unless it is already."""
        job = doc.index_job
        if job is None or job[0] != doc.version:
            future = asyncio.get_running_loop().run_in_executor(self.index_pool, index_text, doc.text)
            job = doc.index_job = (doc.version, future)
        return job[1]

    async def analysis(self, uri: str) -> Analysis:
        """The analysis of the document's current text: waits briefly for the static checks,
        else an index of the text alone (navigation still works while a large file is checked)."""
        doc = self.docs.get(uri)
        if doc is None:  # not open: the file on disk (size-capped), or nothing when unreadable
            path = to_fs_path(uri) or uri
            index = self.files.index(path) or index_text("")
            return Analysis(path, index.text, index)
        if doc.analysis is not None and doc.analysis.text == doc.text:
            return doc.analysis
        version, text, index = doc.version, doc.text, doc.index_of(doc.version)
        if index is not None:
            return Analysis(doc.path, text, index)
        job = self._index_job(doc)  # (made beside the static checks, which may take long)
        if doc.ready is not None:
            try:
                return await asyncio.wait_for(asyncio.shield(doc.ready), WAIT_FOR_ANALYSIS)
            except (asyncio.TimeoutError, asyncio.CancelledError):
                pass
        try:
            index = await asyncio.wait_for(asyncio.shield(job), WAIT_FOR_INDEX)
        except (asyncio.TimeoutError, asyncio.CancelledError):
            index = index_text(text)
        if doc.version == version:
            doc.indexed = (version, index)
        return Analysis(doc.path, text, index)


def to_lsp(index, p: Problem) -> T.Diagnostic:
    """A problem as an LSP diagnostic; the hint is shown in the message and kept in `data`."""
    from .positions import span_range

    message = p.message + (f"\nhint: {p.hint}" if p.hint else "")
    return T.Diagnostic(range=span_range(index, p.line, p.column, p.end_line, p.end_column),
                        message=message, severity=_SEVERITY.get(p.severity, T.DiagnosticSeverity.Error),
                        code=p.code or None, source="fsmlang",
                        data={"hint": p.hint} if p.hint else None)


def build(settings: Settings | None = None) -> FspServer:
    """A server with every feature registered."""
    from .features import register

    server = FspServer(settings)
    register(server)
    return server


def serve(settings: Settings | None = None) -> int:
    """Run the server on stdin/stdout until the client says exit."""
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr)
    build(settings).start_io()
    return 0
