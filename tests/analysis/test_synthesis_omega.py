"""Realisability cross-checked against an independent GR(1) solver: omega (by dd's author), on random games.

The LTS game is encoded in omega's form: the environment owns the state `s`, the system (controller)
owns `c`, the controllable action it offers (0: none). Each round the system, seeing `s`, offers
`c`; the environment then moves along one of its own actions or along the offered one (it must take
the offer when it has no move of its own, and with neither the play is stuck in DEAD). ERROR and DEAD
are losing for the system. Mealy semantics, `env => sys` causality (omega's plus_one = False).
"""

from __future__ import annotations

import contextlib
import io

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.ltl import Atom
from fsmlang.analysis.synthesis import Goal, Proposition, synthesise
from fsmlang.analysis.synthesis.explicit import ExplicitArena
from fsmlang.analysis.synthesis.solve import _fluent_vectors, _proposition_set, game_components
from fsmlang.model.lts import lts_from_labelled

ACTIONS = ["a", "b", "c", "u", "v"]


def _any_of(var: str, values) -> str:
    values = sorted(values)
    return "(" + " \\/ ".join(f"{var} = {v}" for v in values) + ")" if values else "FALSE"


def omega_realisable(arena: ExplicitArena, assumptions, goals) -> bool:
    """omega's verdict on the arena's GR(1) game (assumption and goal sets as boolean vectors)."""
    import omega.symbolic.temporal as trl
    from omega.games import gr1

    n = arena.n
    error, dead = n, n + 1
    offers = sorted({int(a) for a, c in zip(arena.act, arena.is_ctrl) if c})
    code = {a: i + 1 for i, a in enumerate(offers)}
    env_succ: dict[int, set[int]] = {k: set() for k in range(n)}
    offer_succ: dict[int, dict[int, set[int]]] = {k: {} for k in range(n)}
    for s, a, d, c in zip(arena.src.tolist(), arena.act.tolist(), arena.dst.tolist(),
                          arena.is_ctrl.tolist()):
        (offer_succ[s].setdefault(code[a], set()) if c else env_succ[s]).add(d)
    aut = trl.default_streett_automaton()
    aut.declare_variables(s=(0, n + 1), c=(0, max(1, len(offers))))
    aut.varlist["env"], aut.varlist["sys"] = ["s"], ["c"]
    aut.moore, aut.plus_one, aut.qinit = False, False, r"\A \E"
    env = [f"(s = {error} /\\ s' = {error})", f"(s = {dead} /\\ s' = {dead})"]
    sys_moves = []
    for k in range(n):
        own = env_succ[k]
        nxt = "s'"
        stay = _any_of(nxt, own) if own else f"s' = {dead}"
        options = [f"(c = 0 /\\ {stay})"] + [f"(c = {cid} /\\ {_any_of(nxt, own | ds)})"
                                              for cid, ds in offer_succ[k].items()]
        env.append(f"(s = {k} /\\ (" + " \\/ ".join(options) + "))")
        offered = _any_of("c'", {0, *offer_succ[k]})
        sys_moves.append(f"(s' = {k} /\\ {offered})")
    e = aut.add_expr
    aut.init["env"] = e("s = 0")
    aut.init["sys"] = e(_any_of("c", {0, *offer_succ[0]}))
    aut.action["env"] = e(" \\/ ".join(env))
    aut.action["sys"] = e(" \\/ ".join(sys_moves))
    aut.win["[]<>"] = [e(_any_of("s", np.flatnonzero(g[:n]).tolist())) for g in goals]
    aut.win["<>[]"] = [e(_any_of("s", np.flatnonzero(~a[:n]).tolist())) for a in assumptions] \
        or [aut.false]
    aut.build()
    z, _, _ = gr1.solve_streett_game(aut)
    with contextlib.redirect_stdout(io.StringIO()):  # is_realizable prints why when it is not
        return bool(gr1.is_realizable(z, aut))


@st.composite
def gr1_games(draw):
    n = draw(st.integers(2, 6))
    moves = draw(st.dictionaries(st.tuples(st.integers(0, n - 1), st.sampled_from(ACTIONS)),
                                 st.integers(-1, n - 1), min_size=1, max_size=14))  # deterministic
    rows = sorted((src, a, d) for (src, a), d in moves.items())
    env = lts_from_labelled("ENV", [f"S{i}" for i in range(n)], rows, extra_actions=ACTIONS)
    goal = Goal("G", controllable=frozenset(draw(st.sets(st.sampled_from(ACTIONS)))),
                liveness=tuple(Proposition(a, Atom(a)) for a in draw(st.sampled_from([("a",), ("a", "u")]))),
                assumptions=tuple(Proposition(a, Atom(a)) for a in draw(st.sampled_from([(), ("v",)]))))
    return env, goal


@settings(max_examples=150, deadline=None)
@given(gr1_games())
def test_realisability_agrees_with_omega(game):
    env, goal = game
    components, fluents = game_components([env], goal)
    arena = ExplicitArena(components, goal.controllable, "G")
    values = _fluent_vectors(arena, len(components) - len(fluents), fluents)
    assumptions = [_proposition_set(arena, p.formula, values) for p in goal.assumptions]
    goals = [_proposition_set(arena, p.formula, values) for p in goal.liveness]
    assert synthesise([env], goal).realisable == omega_realisable(arena, assumptions, goals)
