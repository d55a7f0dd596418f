"""Experiments: grids of simulations on Dask and the behavioural diversity of the teams they run.

    >>> from fsmlang.experiments import run_sweep                      # doctest: +SKIP
    >>> result = run_sweep("foraging", "out/", specs=["specs/hom_for.fsp"], robots="2,4", seeds=2)
    >>> result.results_path, result.plot_path                          # doctest: +SKIP

`diversity` holds Balch's simple and hierarchic social entropy, over the controllers (social_entropy)
and over state-occupancy traces (occupancy_entropy).
"""

from .diversity import (
    behavioural_differences,
    entropy_profile,
    hierarchic_social_entropy,
    occupancy_from_trace,
    policy_differences,
    simple_social_entropy,
    team_diversity,
)
from .sweep import SweepResult, run_sweep

__all__ = [
    "SweepResult",
    "behavioural_differences",
    "entropy_profile",
    "hierarchic_social_entropy",
    "occupancy_from_trace",
    "policy_differences",
    "run_sweep",
    "simple_social_entropy",
    "team_diversity",
]
