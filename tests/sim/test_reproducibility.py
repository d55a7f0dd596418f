"""The simulator's reproducibility contract (docs/simulator.md, "Reproducibility"): one test a promise.

1. On one machine a run is bit-exact: the same task, specs, seed and parameters give the same bits
   of every array and the same records, run after run in one process, on the numpy and the compiled
   small-team paths alike.
2. numpy's SIMD dispatch changes no bit: a run with every dispatched SIMD target switched off
   (NPY_DISABLE_CPU_FEATURES, as on a CPU with only numpy's baseline) gives the same bits.
3. On any machine a short, uncrowded run gives the pinned discrete outcomes exactly (its trace of
   state changes) and its final positions within POSITION_TOL.
4. Why 3 holds: a change in the last bit (what another libm, numpy or compiler may make) changes no
   discrete outcome of those runs and moves no robot by POSITION_TOL; a crowded run is chaotic
   (CHAOTIC), so of it only statistics are promised:
5. A study's statistics on any machine lie within their pinned 95 % confidence intervals, and a study
   whose every run is perturbed in the last bit stays within the unperturbed one's.

A digest of float bits is a per-machine cache, never pinned here; the pins below are discrete
(digests of traces, which hold integers and state names) or floats with a stated tolerance.
`python tests/sim/test_reproducibility.py` prints the pins afresh.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from fsmlang.sim import kernels
from fsmlang.sim.env import make_task
from fsmlang.sim.tasks.foraging import Foraging

ROOT = Path(__file__).resolve().parents[2]
POSITION_TOL = 1e-6  # [m] final positions of a short run on any machine (last-bit changes: < 1e-11)

# name -> (how the world is built, steps run)
CASES = {
    "foraging-10": (lambda: make_task("foraging", robots=10, seed=1,
                                      attractors_per_colour_per_robot=2.5), 300),
    "foraging-10-dense": (lambda: Foraging(None, 10, np.random.default_rng(4), area_per_robot=1.25,
                                           attractors_per_colour_per_robot=2.5), 300),
    "foraging-120-dense": (lambda: Foraging(None, 120, np.random.default_rng(5),
                                            area_per_robot=1.25, attractors_per_colour_per_robot=2.5), 40),
    "foraging-options": (lambda: make_task(
        "foraging", robots=8, seed=6, attractors_per_colour_per_robot=2.5, policy="fair",
        kinematics="unicycle",
        fov=200.0, sensor_noise=0.02, obstacles=2), 200),
    "soccer": (lambda: make_task("soccer", seed=2), 400),
    "soccer-paper": (lambda: make_task("soccer", seed=3, opponent="paper", fov=270.0), 300),
    "formation-wedge": (lambda: make_task("formation", robots=4, seed=1), 300),
    "formation-line-leader": (lambda: make_task("formation", robots=5, seed=2, shape="line",
                                                reference="leader"), 300),
    "formation-diamond-neighbour": (lambda: make_task(
        "formation", robots=4, seed=3, shape="diamond", reference="neighbour", obstacles=1), 300),
}
CHAOTIC = {"foraging-120-dense"}  # 120 robots at 1.25 m² each: a last-bit change alters the trace
SIMD_CASES = ("foraging-options", "soccer-paper")  # turning and field-of-view code on vectors


def _digest(*parts: bytes) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p)
    return h.hexdigest()[:24]


def run_case(name: str, perturb: bool = False):
    """The world of case `name` after its steps; `perturb`: start positions moved by one ulp."""
    build, steps = CASES[name]
    sim = build()
    if perturb:
        sim.pos = np.nextafter(sim.pos, np.inf)
    for _ in range(steps):
        sim.step()
    return sim


@cache
def reference_run(name: str):
    """`run_case(name)`, run once per process for the tests that only read it."""
    return run_case(name)


def float_bits(sim) -> str:
    """A digest of the world's final float arrays: equal only within one machine (a cache key)."""
    arrays = [sim.pos, sim.vel, sim.facing]
    for extra in ("ball", "ball_vel"):
        if hasattr(sim, extra):
            arrays.append(np.asarray(getattr(sim, extra), float))
    arrays.extend(getattr(sim, "attractors", {}).values())
    return _digest(*(np.ascontiguousarray(a, dtype=np.float64).tobytes() for a in arrays))


def records(sim) -> str:
    """Trace, history and metrics as canonical JSON text."""
    return json.dumps([sim.trace, sim.history, sim.metrics()], sort_keys=True, default=str)


def position_summary(sim) -> tuple[float, float, float]:
    """Centroid x, y of the final positions and their RMS distance from it [m]."""
    centre = sim.pos.mean(axis=0)
    spread = np.sqrt(np.mean(np.sum((sim.pos - centre) ** 2, axis=1)))
    return float(centre[0]), float(centre[1]), float(spread)


def trace_digest(sim) -> str:
    """A digest of the trace: (step, robot, from, to, action) of every state change, all discrete."""
    return _digest(json.dumps(sim.trace, sort_keys=True).encode())


def run_on(name: str, compiled: bool, monkeypatch):
    """`run_case(name)` with the compiled loops loaded from the first step, or never."""
    monkeypatch.setattr(kernels, "COMPILE_AFTER", 0 if compiled else 10**12)
    if not compiled:
        monkeypatch.setattr(kernels, "_compiled", None)
    sim = run_case(name)
    assert (kernels.compiled_kernels() is not None) == compiled
    return sim


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_run_is_bit_exact_on_one_machine(name, monkeypatch):
    plain = run_on(name, False, monkeypatch)
    first, again = run_on(name, True, monkeypatch), run_on(name, True, monkeypatch)
    for sim in (first, again):
        assert float_bits(sim) == float_bits(plain)
        assert records(sim) == records(plain)


def test_numpy_simd_dispatch_changes_no_bit():
    found = np.show_config(mode="dicts")["SIMD Extensions"].get("found", [])
    child = (
        "import sys, json, numpy as np; sys.path.insert(0, 'tests/sim');"
        "import test_reproducibility as t;"
        "print(json.dumps([np.show_config(mode='dicts')['SIMD Extensions'].get('found', []),"
        f" [t.float_bits(t.run_case(n)) for n in {SIMD_CASES!r}]]))")
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(found)}
    out = subprocess.run([sys.executable, "-c", child], cwd=ROOT, env=env, capture_output=True,
                         text=True, timeout=300, check=True).stdout
    left, bits = json.loads(out)
    assert left == []  # the child computed with numpy's baseline kernels only
    assert bits == [float_bits(reference_run(n)) for n in SIMD_CASES]


# name -> (len(trace), trace_digest, position_summary): `python THIS_FILE` prints them afresh
PINNED = {
    'foraging-10': (43, 'c6f02823f52677015c471ce4', (6.295417587, 6.622614244, 8.150661007)),
    'foraging-10-dense': (69, '5f56a9c2ff6892022b613cf3', (2.716457519, 2.676034331, 2.062360566)),
    'foraging-options': (62, 'cd454f26e3f4e1c45ad9f054', (5.959824642, 6.162346074, 6.788644561)),
    'formation-diamond-neighbour': (8, '7eaf29b2241402a750952d20',
                                    (6.409513463, 7.206486511, 0.706238473)),
    'formation-line-leader': (15, '8ff7884b91b44ec385245c0d', (9.606290416, 6.931718403, 1.471156574)),
    'formation-wedge': (12, '18d30856b20f0dd6868afc20', (9.581522732, 8.268619191, 1.023942200)),
    'soccer': (87, 'cdece5d9b86db07f767421dd', (-0.262327263, 0.141415843, 0.843182646)),
    'soccer-paper': (45, 'fb52800f2854f0aee643ca60', (0.233527758, -0.150886848, 0.706782634)),
}


@pytest.mark.parametrize("name", sorted(set(CASES) - CHAOTIC))
def test_a_short_run_gives_the_pinned_outcome_on_any_machine(name):
    sim = reference_run(name)
    count, digest, summary = PINNED[name]
    assert (len(sim.trace), trace_digest(sim)) == (count, digest)
    assert np.allclose(position_summary(sim), summary, rtol=0.0, atol=POSITION_TOL)


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_last_bit_change_changes_no_outcome_of_a_short_run(name):
    sim, moved = reference_run(name), run_case(name, perturb=True)
    if name in CHAOTIC:  # the premise of the contract's line: crowds amplify the last bit
        assert trace_digest(moved) != trace_digest(sim)
        return
    assert trace_digest(moved) == trace_digest(sim)
    assert np.max(np.abs(moved.pos - sim.pos)) < POSITION_TOL


# The study: crowded foraging (40 robots, 1.25 m² each, 60 steps), STUDY_SEEDS seeds; its statistic
# is the number of state changes a run makes. Pinned: its mean and the 95 % interval's half-width.
STUDY_SEEDS = 12
STUDY_PINNED = (111.417, 1.47)


def study(perturb: bool) -> np.ndarray:
    """State changes per run of the study, one a seed; `perturb`: positions moved by one ulp."""
    out = []
    for seed in range(STUDY_SEEDS):
        sim = Foraging(None, 40, np.random.default_rng(seed), area_per_robot=1.25,
                       attractors_per_colour_per_robot=2.5)
        if perturb:
            sim.pos = np.nextafter(sim.pos, np.inf)
        for _ in range(60):
            sim.step()
        out.append(len(sim.trace))
    return np.array(out, float)


def interval(values: np.ndarray) -> tuple[float, float]:
    """(mean, half-width of its 95 % confidence interval), Student's t."""
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / np.sqrt(len(values))
    return float(values.mean()), float(half)


def test_a_study_s_statistics_hold_within_their_confidence_interval_on_any_machine():
    here, moved = study(False), study(True)
    assert not np.array_equal(here, moved)  # last-bit changes do change single crowded runs
    mean, half = interval(here)
    assert abs(interval(moved)[0] - mean) <= half
    pinned_mean, pinned_half = STUDY_PINNED
    assert abs(mean - pinned_mean) <= pinned_half


if __name__ == "__main__":
    for case in sorted(set(CASES) - CHAOTIC):
        s = run_case(case)
        summary = ", ".join(f"{v:.9f}" for v in position_summary(s))
        print(f"    {case!r}: ({len(s.trace)}, {trace_digest(s)!r}, ({summary})),")
    print("STUDY_PINNED =", tuple(round(v, 3) for v in interval(study(False))))
