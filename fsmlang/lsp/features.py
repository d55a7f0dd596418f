"""The LSP methods the server answers, each a thin adapter from params to a feature module."""

from __future__ import annotations

import functools
import traceback

from lsprotocol import types as T
from pygls.uris import to_fs_path

from ..diagnostics import FsmlangError
from . import actions, completion, formatting, hover, navigation, tokens
from .positions import offset

TARGETS_COMMAND = "fsmlang.targets"


def _guarded(default=None):
    """A handler whose failure is logged and answered with `default`: one bad request, on any text,
    never ends the session."""
    def wrap(f):
        @functools.wraps(f)
        async def handler(ls, params):
            try:
                return await f(ls, params)
            except FsmlangError:  # fmt refuses the text (it does not parse): nothing to do here
                return default
            except Exception as e:  # noqa: BLE001 - the session outlives any one request
                ls.note(f"fsmlang: {f.__name__} failed: {type(e).__name__}: {e}\n"
                        + "".join(traceback.format_exc(limit=6)), T.MessageType.Error)
                return default
        return handler
    return wrap


def register(server) -> None:
    """Register every feature on `server` (an FspServer)."""
    # each part registers its own methods; no method is registered twice
    _register_lifecycle(server)
    _register_document_sync(server)
    _register_queries(server)
    _register_edits(server)
    _register_commands(server)


def _register_lifecycle(server) -> None:
    """The session's own methods: initialize (workspace roots, settings), shutdown, configuration."""
    feature = server.feature

    @feature(T.INITIALIZE)
    async def initialize(ls, params: T.InitializeParams):
        for warning in ls.settings.update(params.initialization_options):
            ls.note(warning, T.MessageType.Warning)
        roots = [to_fs_path(f.uri) for f in params.workspace_folders or []]
        if not roots and params.root_uri:
            roots = [to_fs_path(params.root_uri)]
        elif not roots and params.root_path:
            roots = [params.root_path]
        ls.files.set_roots([r for r in roots if r])

    @feature(T.SHUTDOWN)
    async def shutdown(ls, *args):
        await ls.stop_checks()

    @feature(T.WORKSPACE_DID_CHANGE_CONFIGURATION)
    async def did_change_configuration(ls, params: T.DidChangeConfigurationParams):
        for warning in ls.settings.update(params.settings):
            ls.note(warning, T.MessageType.Warning)


def _register_document_sync(server) -> None:
    """The open documents' text kept current: open, change and close (which clears its diagnostics)."""
    feature = server.feature

    @feature(T.TEXT_DOCUMENT_DID_OPEN)
    async def did_open(ls, params: T.DidOpenTextDocumentParams):
        d = params.text_document
        ls.changed(d.uri, d.version, ls.workspace.get_text_document(d.uri).source)

    @feature(T.TEXT_DOCUMENT_DID_CHANGE)
    async def did_change(ls, params: T.DidChangeTextDocumentParams):
        d = params.text_document
        ls.changed(d.uri, d.version, ls.workspace.get_text_document(d.uri).source)

    @feature(T.TEXT_DOCUMENT_DID_CLOSE)
    async def did_close(ls, params: T.DidCloseTextDocumentParams):
        doc = ls.docs.pop(params.text_document.uri, None)
        if doc is not None and doc.task is not None:
            doc.task.cancel()
        ls.text_document_publish_diagnostics(T.PublishDiagnosticsParams(params.text_document.uri, []))


def _register_queries(server) -> None:
    """The read-only answers (hover, navigation, symbols, completion, semantic tokens); each is
    guarded: a failing request is logged and answered with its empty value."""
    feature, guarded = server.feature, _guarded

    @feature(T.TEXT_DOCUMENT_HOVER)
    @guarded()
    async def on_hover(ls, params: T.HoverParams):
        a = await ls.analysis(params.text_document.uri)
        doc = ls.docs.get(params.text_document.uri)
        return hover.hover(a, offset(a.index, params.position), doc.sizes if doc else {})

    @feature(T.TEXT_DOCUMENT_DEFINITION)
    @guarded([])
    async def on_definition(ls, params: T.DefinitionParams):
        a = await ls.analysis(params.text_document.uri)
        return navigation.definitions(a.path, a.index, offset(a.index, params.position), ls.files)

    @feature(T.TEXT_DOCUMENT_REFERENCES)
    @guarded([])
    async def on_references(ls, params: T.ReferenceParams):
        a = await ls.analysis(params.text_document.uri)
        return navigation.references(a.path, a.index, offset(a.index, params.position), ls.files,
                                     params.context.include_declaration)

    @feature(T.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    @guarded([])
    async def on_document_symbol(ls, params: T.DocumentSymbolParams):
        a = await ls.analysis(params.text_document.uri)
        return navigation.document_symbols(a.index)

    @feature(T.WORKSPACE_SYMBOL)
    @guarded([])
    async def on_workspace_symbol(ls, params: T.WorkspaceSymbolParams):
        return navigation.workspace_symbols(params.query, ls.files)

    @feature(T.TEXT_DOCUMENT_COMPLETION, T.CompletionOptions(trigger_characters=[".", "|"]))
    @guarded(None)
    async def on_completion(ls, params: T.CompletionParams):
        a = await ls.analysis(params.text_document.uri)
        return completion.completions(a, offset(a.index, params.position))

    @feature(T.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL, tokens.LEGEND)
    @guarded(None)
    async def on_semantic_tokens(ls, params: T.SemanticTokensParams):
        a = await ls.analysis(params.text_document.uri)
        return tokens.semantic_tokens(a.index)


def _register_edits(server) -> None:
    """The answers that change a document: formatting (whole or a range) and quick fixes."""
    feature, guarded = server.feature, _guarded

    @feature(T.TEXT_DOCUMENT_FORMATTING)
    @guarded(None)
    async def on_formatting(ls, params: T.DocumentFormattingParams):
        a = await ls.analysis(params.text_document.uri)
        return formatting.format_edits(a.index, a.path)

    @feature(T.TEXT_DOCUMENT_RANGE_FORMATTING)
    @guarded(None)
    async def on_range_formatting(ls, params: T.DocumentRangeFormattingParams):
        a = await ls.analysis(params.text_document.uri)
        return formatting.format_edits(a.index, a.path, offset(a.index, params.range.start),
                                       offset(a.index, params.range.end))

    @feature(T.TEXT_DOCUMENT_CODE_ACTION,
             T.CodeActionOptions(code_action_kinds=[T.CodeActionKind.QuickFix]))
    @guarded([])
    async def on_code_action(ls, params: T.CodeActionParams):
        a = await ls.analysis(params.text_document.uri)
        return actions.code_actions(params.text_document.uri, a.index, params.context.diagnostics)


def _register_commands(server) -> None:
    """The workspace commands an editor calls: the check targets of a document."""

    @server.command(TARGETS_COMMAND)
    async def targets(ls, *args):
        """The processes and composites of a document, for an editor's "check target" picker."""
        uri = _first_uri(args)
        if uri is None:
            return []
        a = await ls.analysis(uri)
        return [s.name for s in a.index.top_level() if s.kind in ("process", "composite", "property")]


def _first_uri(args) -> str | None:
    """The document URI among a command's arguments (clients nest them in a list or not)."""
    for a in args:
        if isinstance(a, str):
            return a
        if isinstance(a, (list, tuple)):
            found = _first_uri(a)
            if found:
                return found
    return None

