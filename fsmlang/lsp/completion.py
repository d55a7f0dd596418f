"""Completion: FSP's keywords, the names defined in the file, and the actions in scope."""

from __future__ import annotations

from lsprotocol import types as T

from ..syntax.format import KEYWORDS
from .analysis import Analysis
from .navigation import SYMBOL_KINDS

_ITEM_KINDS = {
    T.SymbolKind.Class: T.CompletionItemKind.Class, T.SymbolKind.Method: T.CompletionItemKind.Method,
    T.SymbolKind.Module: T.CompletionItemKind.Module, T.SymbolKind.Interface: T.CompletionItemKind.Interface,
    T.SymbolKind.Constant: T.CompletionItemKind.Constant, T.SymbolKind.Enum: T.CompletionItemKind.Enum,
    T.SymbolKind.TypeParameter: T.CompletionItemKind.TypeParameter,
}


def _prefix(text: str, offset: int) -> str:
    start = offset
    while start > 0 and (text[start - 1].isalnum() or text[start - 1] == "_"):
        start -= 1
    return text[start:offset]


def completions(analysis: Analysis, offset: int) -> T.CompletionList:
    """Items for the word before `offset`: upper case asks for names, lower case for actions."""
    index = analysis.index
    prefix = _prefix(analysis.text, offset)
    here = index.enclosing_top(offset)
    items: dict[str, T.CompletionItem] = {}

    def add(label: str, kind: T.CompletionItemKind, detail: str, sort: str) -> None:
        if label not in items and label.startswith(prefix) and label != prefix:
            items[label] = T.CompletionItem(label=label, kind=kind, detail=detail, sort_text=sort + label)

    for s in index.symbols:
        if s.container is None or (here is not None and s.container == here.name):
            kind = _ITEM_KINDS.get(SYMBOL_KINDS.get(s.kind), T.CompletionItemKind.Variable)
            add(s.name, kind, s.kind.replace("_", " ") + (f" of {s.container}" if s.container else ""),
                "1" if s.container else "2")
    for label in _actions_in_scope(analysis, here.name if here else None):
        add(label, T.CompletionItemKind.Event, "action", "0")
    for kw in sorted(KEYWORDS):
        add(kw, T.CompletionItemKind.Keyword, "keyword", "3")
    return T.CompletionList(is_incomplete=False, items=list(items.values()))


def _actions_in_scope(analysis: Analysis, process: str | None) -> list[str]:
    """The enclosing process's alphabet when it compiles, else the labels written in it; then the
    labels written anywhere in the file (a composite relabels and shares any of them)."""
    from ..diagnostics import FsmlangError

    out: list[str] = []
    prog = analysis.loaded.program if analysis.loaded else None
    if prog is not None and process in prog.processes:
        try:
            out.extend(a for a in prog.compile_process(process).alphabet if a != "tau")
        except FsmlangError:
            pass
    written = [a for a in analysis.index.actions if a.label]
    out.extend(a.label for a in written if a.container == process)
    out.extend(a.label for a in written)
    return list(dict.fromkeys(out))
