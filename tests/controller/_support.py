"""Test support: the paper's HOM_FOR built by hand, a loader for generated modules."""

from __future__ import annotations

import importlib.util
import itertools
import sys
from pathlib import Path

from fsmlang.model.lts import LTS, lts_from_labelled

REPO = Path(__file__).resolve().parents[2]

HOM_FOR_STATES = ["OFF", "WANDER", "ACQUIRE_RED", "DELIVER_RED", "ACQUIRE_BLUE", "DELIVER_BLUE"]
HOM_FOR_MOVES = [  # the paper's text, in its order (so actions are indexed in spec order)
    ("OFF", "on", "WANDER"),
    ("WANDER", "red_visible", "ACQUIRE_RED"),
    ("WANDER", "blue_visible", "ACQUIRE_BLUE"),
    ("WANDER", "off", "OFF"),
    ("ACQUIRE_RED", "red_in_gripper", "DELIVER_RED"),
    ("ACQUIRE_RED", "not_red_visible", "WANDER"),
    ("DELIVER_RED", "close_to_red_bin", "WANDER"),
    ("ACQUIRE_BLUE", "blue_in_gripper", "DELIVER_BLUE"),
    ("ACQUIRE_BLUE", "not_blue_visible", "WANDER"),
    ("DELIVER_BLUE", "close_to_blue_bin", "WANDER"),
]


def hom_for_by_hand() -> LTS:
    """HOM_FOR with the paper's states and actions, built without the parser."""
    ix = {n: i for i, n in enumerate(HOM_FOR_STATES)}
    return lts_from_labelled("HOM_FOR", HOM_FOR_STATES,
                             [(ix[s], a, ix[d]) for s, a, d in HOM_FOR_MOVES])


def hom_for_from_spec() -> LTS | None:
    """HOM_FOR compiled from specs/hom_for.fsp by the front end, or None while either is missing."""
    import fsmlang

    spec = REPO / "specs" / "hom_for.fsp"
    if not hasattr(fsmlang, "compile_lts") or not spec.exists():
        return None
    return fsmlang.compile_lts(spec, "HOM_FOR")




_counter = itertools.count()


def import_generated(path: Path):
    """Import a generated module from a file under a fresh name (no sys.path change)."""
    name = f"_fsmlang_generated_{next(_counter)}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclass-free module, but keep import semantics standard
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules[name]
    return module
