"""Processes compiled for an earlier version are reused only while nothing they read has changed."""

from __future__ import annotations

from fsmlang.lsp.analysis import analyse_static
from fsmlang.lsp.compiled import CompiledProcesses, names_in
from fsmlang.lsp.incremental import ChunkCache

FILLER = "".join(f"F{k} = (f{k} -> F{k}).\n" for k in range(10))
SPEC = ("const N = 2\nrange R = 0..1\nset S = {x, y}\n" + FILLER
        + "P = (when (N > 2) a -> P | when (N > 2) a -> STOP | b -> P).\n"
        + "Q = Q[0], Q[i:R] = (when (i < 1) go -> Q[i+1] | when (i == 3) never -> Q[0]).\n"
        + "T = (s[S] -> T | s.x -> STOP).\n")


def session():
    """analyse(text) -> problems, through one document's caches, as the server edits it."""
    chunks, compiled = ChunkCache(), CompiledProcesses()
    return lambda text: analyse_static(text, "x.fsp", chunks=chunks, compiled=compiled).problems


def codes(problems) -> list[tuple[str, int]]:
    return sorted((p.code, p.line) for p in problems)


def test_an_edited_constant_re_diagnoses_the_processes_that_use_it():
    analyse = session()
    before = analyse(SPEC)
    assert codes(before) == [("nondeterminism", 16)]  # T's, and not P's while N is 2
    edited = SPEC.replace("const N = 2", "const N = 3")
    after = analyse(edited)
    assert codes(after) == [("nondeterminism", 14), ("nondeterminism", 16)]
    assert after == analyse_static(edited, "x.fsp").problems
    assert analyse(SPEC) == before  # and undone, as it was


def test_an_edited_range_or_set_re_diagnoses_its_users():
    analyse = session()
    analyse(SPEC)
    for edited, expected in ((SPEC.replace("range R = 0..1", "range R = 0..3"),
                              [("nondeterminism", 16), ("unreachable", 15)]),
                             (SPEC.replace("set S = {x, y}", "set S = {y, z}"), [])):
        warm = analyse(edited)
        assert warm == analyse_static(edited, "x.fsp").problems
        assert codes(warm) == expected
        assert codes(analyse(SPEC)) == [("nondeterminism", 16)]


def test_a_process_is_compiled_again_only_when_its_definition_or_names_change():
    compiled, chunks = CompiledProcesses(), ChunkCache()
    analyse_static(SPEC, "x.fsp", chunks=chunks, compiled=compiled)
    kept = {n: e.lts for n, e in compiled._entries.items()}
    assert {"P", "Q", "T", "F0"} <= set(kept)
    analyse_static(SPEC.replace("f3 ->", "g3 ->"), "x.fsp", chunks=chunks, compiled=compiled)
    again = {n: e.lts for n, e in compiled._entries.items()}
    assert [n for n in kept if again[n] is not kept[n]] == ["F3"]
    analyse_static(SPEC.replace("const N = 2", "const N = 5").replace("f3 ->", "g3 ->"), "x.fsp",
                   chunks=chunks, compiled=compiled)
    third = {n: e.lts for n, e in compiled._entries.items()}
    assert sorted(n for n in again if third[n] is not again[n]) == ["P"]


def test_names_in_lists_identifiers_and_refuses_sequential_composition():
    assert names_in("P = (a[K] -> P) + {b}") == ("K", "P", "a", "b")
    assert names_in("S = E;S") is None
