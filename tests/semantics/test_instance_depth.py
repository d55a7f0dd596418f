"""Instances whose arguments never repeat (P(N) -> P(N+1)) stop with a positioned error, never a
RecursionError: sequential processes, composites and mutual recursion alike."""

import pytest

from fsmlang.diagnostics import FsmlangError
from fsmlang.loading import load

UNBOUNDED = {
    "process": ("P(N=3) = (a -> P(N+1)).\n", "P", (1, 16)),
    "mutual": ("P(N=1) = (a -> Q(N+1)).\nQ(N=1) = (b -> P(N+1)).\n", "P", (2, 16)),
    "composite": ("P = (a -> P).\n||C(N=1) = (P || C(N+1)).\n", "C", (2, 18)),
}


@pytest.mark.parametrize("name", UNBOUNDED)
def test_unbounded_instantiation_is_a_positioned_error(name):
    text, target, (line, col) = UNBOUNDED[name]
    with pytest.raises(FsmlangError) as e:
        load(text).program.compile(target)
    d = e.value.diagnostics[0]
    assert d.code == "recursion"
    assert (d.span.line, d.span.column) == (line, col)
    assert d.message.startswith("process instances nested more than 200 levels deep: ")
    assert "its arguments never repeat" in d.message


def test_the_message_names_the_first_instances():
    with pytest.raises(FsmlangError) as e:
        load("P(N=3) = (a -> P(N+1)).\n").program.compile("P")
    assert e.value.diagnostics[0].message.startswith(
        "process instances nested more than 200 levels deep: P(203) is inside P(4), P(5), P(6), ...")


@pytest.mark.parametrize("depth", [5, 199])
def test_bounded_recursion_through_parameters_still_compiles(depth):
    lts = load(f"P(N=0) = (when (N<{depth}) a -> P(N+1) | b -> END).\n").program.compile("P")
    assert lts.n_states == depth + 2


def test_a_bounded_composite_recursion_still_composes():
    spec = "P = (a -> P).\n||C(N=1) = if (N<199) then (P || C(N+1)) else (P).\n"
    assert load(spec).program.compile("C").n_states == 1


def test_the_cli_exits_2_not_3(tmp_path):
    from fsmlang.cli import main

    f = tmp_path / "r.fsp"
    f.write_text("P(N=3) = (a -> P(N+1)).\n")
    assert main(["check", str(f)]) == 2


@pytest.mark.parametrize("depth, fits", [(199, True), (201, False)])
def test_a_forced_composite_nested_to_the_bound_compiles_and_past_it_is_positioned(depth, fits):
    """A composite that is composed at each level (`minimal`, a modifier) nested 199 deep fits the
    default recursion limit; past the bound it is the positioned error (the fuzzer found exit 3)."""
    spec = ("B = (a -> B).\nminimal\n||PORT(N=1) = if N==" + str(depth)
            + " then B else (PORT(N+1) || B).\n")
    if fits:
        assert load(spec).program.compile("PORT").n_states == 1
        return
    with pytest.raises(FsmlangError) as e:
        load(spec).program.compile("PORT")
    assert e.value.diagnostics[0].message.startswith("process instances nested more than 200 levels")
