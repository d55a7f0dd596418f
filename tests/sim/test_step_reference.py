"""The simulator's results at fixed seeds, pinned: a faster step must reproduce them bit for bit.

REFERENCE was computed by this file's `__main__` (`python tests/sim/test_step_reference.py`) on the
step as it was before the small-team speed work (issue 17, goal 6; main at 5f07e7d). Each entry holds
sha256 digests of a short run's final arrays (positions, velocities, headings, and the task's own:
attractors, ball) and of its discrete records (trace, history, metrics), so any changed bit fails.
Float bits depend on numpy's version and the SIMD kernels it dispatches to, so the digests are
compared where those equal the ones they were made with (FLOAT_PLATFORM); everywhere the numpy
and the compiled paths must give the same digests as each other.
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np
import pytest

from fsmlang.sim import dense
from fsmlang.sim.env import make_task
from fsmlang.sim.tasks.foraging import Foraging

# name -> (how the world is built, steps run)
CASES = {
    "foraging-10": (lambda: make_task("foraging", robots=10, seed=1,
                                      attractors_per_colour_per_robot=2.5), 300),
    "foraging-10-dense": (lambda: Foraging(None, 10, np.random.default_rng(4), area_per_robot=1.25,
                                           attractors_per_colour_per_robot=2.5), 300),
    "foraging-120-dense": (lambda: Foraging(None, 120, np.random.default_rng(5),
                                            area_per_robot=1.25,
                                            attractors_per_colour_per_robot=2.5), 40),
    "foraging-options": (lambda: make_task(
        "foraging", robots=8, seed=6, attractors_per_colour_per_robot=2.5, policy="fair",
        kinematics="unicycle", fov=200.0, sensor_noise=0.02, obstacles=2), 200),
    "soccer": (lambda: make_task("soccer", seed=2), 400),
    "soccer-paper": (lambda: make_task("soccer", seed=3, opponent="paper", fov=270.0), 300),
    "formation-wedge": (lambda: make_task("formation", robots=4, seed=1), 300),
    "formation-line-leader": (lambda: make_task("formation", robots=5, seed=2, shape="line",
                                                reference="leader"), 300),
    "formation-diamond-neighbour": (lambda: make_task(
        "formation", robots=4, seed=3, shape="diamond", reference="neighbour", obstacles=1), 300),
}


def _digest(*parts: bytes) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p)
    return h.hexdigest()[:24]


def fingerprint(name: str) -> tuple[str, str]:
    """(digest of the final float arrays, digest of trace + history + metrics) of case `name`."""
    build, steps = CASES[name]
    sim = build()
    for _ in range(steps):
        sim.step()
    arrays = [sim.pos, sim.vel, sim.heading]
    for extra in ("ball", "ball_vel"):
        if hasattr(sim, extra):
            arrays.append(np.asarray(getattr(sim, extra), float))
    for pts in getattr(sim, "attractors", {}).values():
        arrays.append(pts)
    floats = _digest(*(np.ascontiguousarray(a, dtype=np.float64).tobytes() for a in arrays))
    records = json.dumps([sim.trace, sim.history, sim.metrics()], sort_keys=True, default=str)
    return floats, _digest(records.encode())


# The float environment REFERENCE was made in: numpy's version and its SIMD dispatch.
FLOAT_PLATFORM = ("2.4.6", ("AVX2", "AVX512F", "AVX512_SKX", "FMA3"))


def float_platform() -> tuple[str, tuple[str, ...]]:
    """This process's numpy version and the SIMD targets (of FLOAT_PLATFORM's) it dispatches to."""
    from numpy._core._multiarray_umath import __cpu_features__ as features

    return np.__version__, tuple(f for f in FLOAT_PLATFORM[1] if features.get(f))


REFERENCE = {
    'foraging-10': ('34759ec5d5b16c8b36118c77', '2126d0a5b9b8f2ec4d611440'),
    'foraging-10-dense': ('874c47647ce8ea9b4aa15c3d', '921a944ac536d02a6a56e1ed'),
    'foraging-120-dense': ('daa07b98409d74581c1173fe', 'e8d1a440d2c3c4e258b79202'),
    'foraging-options': ('5f4d539ee7b5b0c8920c3b00', '72b482ac5aa91319154d8a26'),
    'soccer': ('af1c7049644d53d51a3c6bf1', 'a84a8cda32bc2a1016be3ae1'),
    'soccer-paper': ('d5826197c604be574f883534', 'a495a5990071ac970197f5b3'),
    'formation-wedge': ('f821aad9f634136e5b0139a3', 'f8affcf376479d5bf0df6d6d'),
    'formation-line-leader': ('21d4d858aa0d1c6929102f89', '87fa6a15ae27c2d578021699'),
    'formation-diamond-neighbour': ('ffaa86c55f53e22e7bdf1fd0', 'd63f9a6dd7a0447feefca9ab'),
}


def fingerprint_on(name: str, compiled: bool, monkeypatch) -> tuple[str, str]:
    """`fingerprint(name)` with the compiled loops loaded from the first step, or never."""
    monkeypatch.setattr(dense, "COMPILE_AFTER", 0 if compiled else 10**12)
    if not compiled:
        monkeypatch.setattr(dense, "_compiled", None)
    result = fingerprint(name)
    assert (dense.compiled_kernels() is not None) == compiled
    return result


@pytest.mark.parametrize("name", sorted(CASES))
def test_step_reproduces_the_pinned_run(name, monkeypatch):
    """Both small-team paths, numpy alone and the compiled loops, give the same bits; and the
    pinned ones wherever numpy computes floats as where they were made."""
    plain = fingerprint_on(name, False, monkeypatch)
    assert fingerprint_on(name, True, monkeypatch) == plain
    if float_platform() == FLOAT_PLATFORM:
        assert plain == REFERENCE[name]


if __name__ == "__main__":
    for case in CASES if len(sys.argv) < 2 else sys.argv[1:]:
        print(f"    {case!r}: {fingerprint(case)!r},")
