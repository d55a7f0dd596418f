"""Go to definition, find references, the outline and workspace symbols, from the indexes."""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types as T

from .index import LOCAL_KINDS, Index, Occurrence, Symbol
from .positions import offsets_range
from .workspace import Files

SYMBOL_KINDS = {
    "process": T.SymbolKind.Class, "local": T.SymbolKind.Method, "composite": T.SymbolKind.Module,
    "property": T.SymbolKind.Interface, "const": T.SymbolKind.Constant, "range": T.SymbolKind.Enum,
    "set": T.SymbolKind.Array, "fluent": T.SymbolKind.Boolean, "assertion": T.SymbolKind.Event,
    "progress": T.SymbolKind.Event, "parameter": T.SymbolKind.TypeParameter,
    "constraint": T.SymbolKind.Event, "ltl_property": T.SymbolKind.Interface,
    "menu": T.SymbolKind.Object, "animation": T.SymbolKind.Object,
}


def uri_of(path: str) -> str:
    """The file URI of a path."""
    return Path(path).resolve().as_uri()


def _location(path: str, index: Index, start: int, end: int) -> T.Location:
    return T.Location(uri_of(path), offsets_range(index, start, end))


def definitions(path: str, index: Index, offset: int, files: Files) -> list[T.Location]:
    """Where the name at `offset` is defined: in this file, else in the workspace's other files."""
    occ = index.occurrence_at(offset)
    if occ is None:
        return []
    if occ.symbol is not None:
        s = occ.symbol
        return [_location(path, index, s.start, s.end)]
    out = []
    for other, idx in files.indexes():
        if _same(other, path):
            continue
        out.extend(_location(other, idx, s.start, s.end) for s in idx.defined(occ.name))
    return out


def _same(a: str, b: str) -> bool:
    return Path(a).resolve() == Path(b).resolve()


def references(path: str, index: Index, offset: int, files: Files,
               include_declaration: bool = True) -> list[T.Location]:
    """Every use of the name at `offset`: a local name in its process; a top-level name in the file
    that defines it and in every file that uses it without a definition of its own."""
    occ = index.occurrence_at(offset)
    if occ is None:
        return []
    if occ.symbol is not None and occ.symbol.kind in LOCAL_KINDS:
        uses = [(path, index, o) for o in index.references(occ.symbol)]
    else:
        owner = path if occ.symbol is not None else None  # the file whose definition is meant
        uses = []
        for other, idx in files.indexes(first=path):
            defs = idx.defined(occ.name)
            if defs and owner is None:
                owner = other
            if defs and _same(other, owner or ""):
                uses.extend((other, idx, o) for o in idx.references(_top(idx, occ, defs)))
            elif not defs:
                uses.extend((other, idx, o) for o in idx.occurrences
                            if o.name == occ.name and o.symbol is None)
    return [_location(p, idx, o.start, o.end) for p, idx, o in uses
            if include_declaration or not o.is_definition]


def _top(idx: Index, occ: Occurrence, defs: list[Symbol]) -> Symbol:
    """The definition of the asked-for name in its own file (the one the occurrence resolved to)."""
    return occ.symbol if occ.symbol in defs else defs[0]


def document_symbols(index: Index) -> list[T.DocumentSymbol]:
    """The outline: each definition, its local processes and parameters beneath it."""
    groups: list[tuple[Symbol, list[Symbol]]] = []
    for s in index.symbols:  # in text order: a definition's parameters and locals follow it
        if s.kind not in LOCAL_KINDS:
            groups.append((s, []))
        elif groups and s.container == groups[-1][0].name:
            groups[-1][1].append(s)
    return [_doc_symbol(index, s, [_doc_symbol(index, c, []) for c in children])
            for s, children in groups]


def _doc_symbol(index: Index, s: Symbol, children: list[T.DocumentSymbol]) -> T.DocumentSymbol:
    full = offsets_range(index, min(s.def_start, s.start), max(s.def_end, s.end))
    return T.DocumentSymbol(name=s.name, detail=s.kind.replace("_", " "),
                            kind=SYMBOL_KINDS.get(s.kind, T.SymbolKind.Object), range=full,
                            selection_range=offsets_range(index, s.start, s.end),
                            children=children or None)


def _matches(query: str, name: str) -> bool:
    """Case-insensitive subsequence match, as editors filter symbol lists."""
    q, n = query.lower(), name.lower()
    k = 0
    for ch in n:
        if k < len(q) and ch == q[k]:
            k += 1
    return k == len(q)


def workspace_symbols(query: str, files: Files, limit: int = 2000) -> list[T.SymbolInformation]:
    """The top-level definitions of every spec file in the folder whose name matches `query`."""
    out = []
    for path, idx in files.indexes():
        for s in idx.top_level():
            if _matches(query, s.name):
                out.append(T.SymbolInformation(
                    name=s.name, kind=SYMBOL_KINDS.get(s.kind, T.SymbolKind.Object),
                    location=_location(path, idx, s.start, s.end), container_name=Path(path).name))
                if len(out) >= limit:
                    return out
    return out
