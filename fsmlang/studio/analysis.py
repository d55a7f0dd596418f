"""What the studio page asks about a spec's text, answered with the project's public functions as JSON.

Every function takes the editor's text (never a path: the text is checked as `<string>`), returns
plain JSON-ready data, and turns fsmlang's own errors into positioned diagnostics instead of raising.
"""

from __future__ import annotations

from collections.abc import Callable

from ..diagnostics import FsmlangError, Span

DRAW_LIMIT = 150  # [states] drawn whole up to this; past it the size guard offers smaller views
MODEL_LIMIT = 50_000  # [states] the animator and table hold the whole LTS (as JSON) up to this
NEIGHBOURHOOD_LIMIT = 120  # [states] of a trace's neighbourhood drawn for a big LTS
CHECK_MAX_STATES = 5_000_000  # [states] a check in the studio stops here with the limit message


def as_text(text: str) -> str:
    """The editor's text such that fsmlang reads it as FSP text, never as a file name.

    `fsmlang.loading` takes a one-line string without '=' for a path; a trailing newline keeps
    whatever the editor holds (even an empty buffer or one word) text.
    """
    return text if "\n" in text else text + "\n"


def _diagnostics_json(diagnostics) -> list[dict]:
    return [d.to_json() for d in diagnostics]


def _unknown_target(name: str, prog) -> dict:
    """The diagnostic of a target the text does not define (as `fsmlang check --target` says it)."""
    from ..diagnostics import did_you_mean, error

    return error("unknown_target", f"no process or composite named '{name}'", Span(0, 0, 0, 0),
                 did_you_mean(name, prog.target_names())).to_json()


def diagnose(text: str) -> dict:
    """The front end's diagnostics (parse, names, ranges, warnings) and the targets of the text.

    Quick enough for every keystroke: nothing is composed or searched here.
    """
    from ..loading import load

    try:
        loaded = load(as_text(text))
    except FsmlangError as e:
        return {"ok": False, "diagnostics": _diagnostics_json(e.diagnostics), "targets": [],
                "processes": []}
    prog = loaded.program
    found = list(loaded.warnings)
    for name in prog.processes:  # elaboration errors (bad indices, undefined states) show here too
        try:
            prog.compile_process(name)
        except FsmlangError as e:
            found.extend(d for d in e.diagnostics if d not in found)
    found.extend(w for w in prog.warnings if w not in found)
    return {"ok": not any(d.severity == "error" for d in found),
            "diagnostics": _diagnostics_json(found),
            "targets": [t.name for t in prog.targets()],
            "processes": list(prog.processes),
            "names": prog.target_names(),
            "assertions": [a.name for a in prog.assertions if a.kind == "assert"]}


def check(text: str, max_states: int = CHECK_MAX_STATES) -> dict:
    """`fsmlang check` on the text: the file entry of the `fsmlang.check/1` JSON report, and for
    every finding with a trace, the source places of each step."""
    from ..check import check_file
    from ..loading import load
    from ..report.jsonreport import report

    source = as_text(text)
    result = check_file(source, max_states=max_states)
    entry = report([result])["files"][0]
    entry.pop("path", None)
    if result.targets:
        prog = load(source).program
        for t in entry["targets"]:
            for f in t["findings"]:
                f["places"] = trace_places(prog, t["name"], f["trace"] + f["cycle"])
    return entry


def _components(prog, target: str):
    """The machines whose transitions a trace of `target` moves: the components of a composition
    (each with the spans of its prefixes), or the target's own LTS."""
    try:
        system = prog.system(target)
    except (FsmlangError, KeyError):
        return []
    return list(getattr(system, "components", None) or [system])


def trace_places(prog, target: str, trace: list[str]) -> list[list[list[int]]]:
    """For each step of `trace`, the [line, column, end_line, end_column] places in the source of
    the prefixes that made it: every component sharing the action is replayed alongside."""
    comps = _components(prog, target)
    current = [{0} for _ in comps]
    tables = [c.out_table() for c in comps]
    out: list[list[list[int]]] = []
    for action in trace:
        places: list[list[int]] = []
        for k, comp in enumerate(comps):
            if action not in comp.actions:
                continue  # this component does not take part in the step
            spans = comp.transition_spans or {}
            nxt: set[int] = set()
            for s in current[k]:
                if s < 0:
                    continue
                for a, d in tables[k][s]:
                    if comp.actions[a] == action:
                        nxt.add(d)
                        span = spans.get((s, a, d))
                        if span is not None and span.line > 0:
                            p = [span.line, span.column, span.end_line, span.end_column]
                            if p not in places:
                                places.append(p)
            if nxt:
                current[k] = nxt
        out.append(places)
    return out


def _lts_json(lts) -> dict:
    return {"name": lts.name, "states": list(lts.state_names), "actions": list(lts.actions),
            "transitions": [list(t) for t in lts.transitions], "end_states": sorted(lts.end_states),
            "has_error": lts.has_error}


def model(text: str, target: str | None, max_states: int = MODEL_LIMIT) -> dict:
    """The LTS of `target` for the animator, the table and the drawing (DOT text when small)."""
    from ..loading import load
    from ..report.dot import lts_to_dot

    try:
        loaded = load(as_text(text))
        name = target or loaded.program.targets()[0].name
        if name not in loaded.program.target_names():
            return {"ok": False, "diagnostics": [_unknown_target(name, loaded.program)]}
        lts = loaded.program.compile(name, max_states=max_states)  # DEFAULT too, within the limit
    except FsmlangError as e:
        return {"ok": False, "diagnostics": _diagnostics_json(e.diagnostics)}
    out = {"ok": True, "target": name, "lts": _lts_json(lts), "draw_limit": DRAW_LIMIT}
    out["dot"] = lts_to_dot(lts) if lts.n_states <= DRAW_LIMIT else None
    return out


def minimised_dot(text: str, target: str, max_states: int = MODEL_LIMIT) -> dict:
    """The size guard's second view: the target minimised by weak bisimulation, as DOT when small."""
    from ..loading import load
    from ..model.minimise import weak
    from ..report.dot import lts_to_dot

    try:
        prog = load(as_text(text)).program
        if target not in prog.target_names():
            return {"ok": False, "diagnostics": [_unknown_target(target, prog)]}
        lts = weak(prog.compile(target, max_states=max_states))
    except FsmlangError as e:
        return {"ok": False, "diagnostics": _diagnostics_json(e.diagnostics)}
    if lts.n_states > DRAW_LIMIT:
        return {"ok": True, "dot": None, "states": lts.n_states}
    return {"ok": True, "dot": lts_to_dot(lts), "states": lts.n_states}


def neighbourhood_dot(lts_json: dict, focus: list[int]) -> dict:
    """The size guard's third view: the states of a path and their successors, as DOT.

    Returns the DOT text and `ids`, the original number of each drawn state (drawn ids are s0..,
    and the page puts the original numbers back into the labels).
    """
    from ..model.lts import ERROR, LTS
    from ..report.dot import lts_to_dot

    names = lts_json["states"]
    keep: list[int] = []
    for s in [0, *focus]:
        if 0 <= s < len(names) and s not in keep:
            keep.append(s)
    succ: dict[int, list[tuple[int, int]]] = {}
    for s, a, d in lts_json["transitions"]:
        succ.setdefault(s, []).append((a, d))
    for s in list(keep):
        for _, d in succ.get(s, []):
            if len(keep) >= NEIGHBOURHOOD_LIMIT:
                break
            if d != ERROR and d not in keep:
                keep.append(d)
    index = {s: i for i, s in enumerate(keep)}
    transitions = sorted({(index[s], a, index.get(d, ERROR) if d != ERROR else ERROR)
                          for s, a, d in lts_json["transitions"]
                          if s in index and (d in index or d == ERROR)})
    sub = LTS(lts_json["name"], tuple(names[s] for s in keep), tuple(lts_json["actions"]),
              tuple(transitions), frozenset(index[e] for e in lts_json["end_states"] if e in index))
    return {"dot": lts_to_dot(sub), "ids": keep}


def format_text(text: str) -> dict:
    """`fsmlang fmt` of the text (its very code path: the same layout, the same refusals), or the
    diagnostics that stop it."""
    from ..syntax.layout import layout

    try:
        return {"ok": True, "text": layout(text.encode("utf-8"), "<studio>")[1]}
    except FsmlangError as e:
        return {"ok": False, "diagnostics": _diagnostics_json(e.diagnostics)}


def controller_module(text: str, target: str | None, path: str) -> tuple[str, str]:
    """(file name, source) of the standalone Python controller `fsmlang compile` writes for the text.

    Raises FsmlangError or UsageError when the target cannot be a controller.
    """
    from ..controller import generate
    from ..controller.codegen import SpecOrigin, sha256_of_bytes
    from ..loading import compile_target, load

    lts = compile_target(load(as_text(text)), target or None)
    code = generate(lts, "python", SpecOrigin(path, sha256_of_bytes(text.encode("utf-8"))))
    stem = "".join(c if c.isalnum() else "_" for c in lts.name.lower()) or "controller"
    return f"{stem}_ctrl.py", code


# LTL's U, W and X are keywords only inside a formula (the contextual lexer reads them as names
# elsewhere), so the highlighter does not colour every process named U as a keyword.
_CONTEXTUAL_WORDS = frozenset({"U", "W", "X"})


def grammar_keywords() -> list[str]:
    """The words the FSP grammar (fsp.lark) reserves: its literal terminals that look like names."""
    import re

    from ..syntax.parser import grammar_parser

    words = {t.pattern.value for t in grammar_parser().terminals
             if type(t.pattern).__name__ == "PatternStr"
             and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", t.pattern.value)}
    return sorted(words - _CONTEXTUAL_WORDS)


def syntax() -> dict:
    """The token classes of the highlighter: the grammar's keywords, and the operators of fsmlang's
    tokenizer (`fsmlang fmt`'s and the Pygments lexer's), longest first."""
    from ..syntax.format import OPERATORS

    return {"keywords": grammar_keywords(), "operators": list(OPERATORS),
            "constants": ["STOP", "END", "ERROR"]}


SIM_FRAME_EVERY = 5  # [steps] between two frames sent to the page


def _frame(sim) -> dict:
    from ..sim.render import snapshot

    snap = snapshot(sim)
    frame: dict = {"step": snap["step"], "t": round(snap["step"] * sim.dt, 2),
                   "pos": [[round(float(x), 3), round(float(y), 3)] for x, y in snap["pos"]],
                   "states": snap["states"]}
    if "attractors" in snap:
        frame["objects"] = {c: [[round(float(p[0]), 3), round(float(p[1]), 3), int(s)]
                                for p, s in zip(pts, status)]
                            for c, (pts, status) in snap["attractors"].items()}
        frame["delivered"] = snap["delivered"]
    if "ball" in snap:
        frame["ball"] = [round(float(v), 3) for v in snap["ball"]]
        frame["goals"] = snap["goals"]
    if "slots" in snap:
        frame["slots"] = [[round(float(x), 3), round(float(y), 3)] for x, y in snap["slots"]]
    if sim.history:
        frame["metrics"] = {k: float(v) for k, v in sim.history[-1].items()
                            if k != "step" and isinstance(v, (int, float))}
    return frame


def _scene(sim) -> dict:
    """What stays put in a run (arena, obstacles, bins, teams) and its colours: the CLI renders'
    palette (fsmlang.sim.palette), so a state has one colour in both."""
    from ..sim.palette import scene_colours

    a = sim.arena
    colours = scene_colours(sim)
    scene = {"task": sim.name, "bounds": [a.x_min, a.y_min, a.x_max, a.y_max],
             "obstacles": [[float(x), float(y), float(r)] for x, y, r in a.obstacles],
             "radius": float(sim.robot.radius), "dt": sim.dt,
             "state_names": list(colours["states"]), "colours": colours,
             "sensing_range": sim.sensing_range}
    if hasattr(sim, "bins"):
        scene["bins"] = {c: [float(v) for v in p] for c, p in sim.bins.items()}
    if hasattr(sim, "team"):
        scene["team"] = [int(t) for t in sim.team]
    return scene


def simulate(task: str, text: str | None, robots: int | None, steps: int, seed: int,
             emit: Callable[[dict], None]) -> dict:
    """Run `task` with the text's spec as the controller, emitting the scene then a frame every few
    steps; returns the final metrics."""
    from ..loading import compile_target, load
    from ..sim import make_task

    spec = None
    if text is not None and text.strip():
        spec = compile_target(load(as_text(text)), None)
    sim = make_task(task, spec, robots, seed)
    emit({"kind": "scene", "scene": _scene(sim), "steps": steps})
    emit({"kind": "frame", "frame": _frame(sim)})
    for k in range(1, steps + 1):
        sim.step()
        if k % SIM_FRAME_EVERY == 0 or k == steps:
            emit({"kind": "frame", "frame": _frame(sim)})
    metrics = {"task": task, **sim.metrics(), "steps": sim.step_count, "seed": seed}
    return {"metrics": metrics}
