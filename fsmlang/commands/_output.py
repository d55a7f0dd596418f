"""Writing a large LTS as text: the memory its rendering takes, checked against --max-memory first.

The state-space search stops at the memory budget (fsmlang.model.budget); an LTS that fits can still
be too large to render as one string (JSON, DOT, Mermaid, .aut), which would then take the machine's
memory instead of stopping with a message. The figures are the measured peaks of each renderer.
"""

from __future__ import annotations

from ..model.lts import LTS

# [bytes] peak memory of rendering one transition (or one state) in each format, measured with
# tracemalloc on a 229,376-transition composite (json 419, dot 289, mermaid 282, aut 125), rounded up
RENDER_BYTES = {"json": 450, "dot": 320, "mermaid": 320, "aut": 140}


def check_render_memory(lts: LTS, fmt: str, path: str = "<string>") -> None:
    """Raise the state-explosion error when rendering `lts` as `fmt` would pass the memory budget."""
    from ..diagnostics import Span, StateExplosionError, error
    from ..fileio import size_text
    from ..model import budget

    need = RENDER_BYTES[fmt] * (len(lts.transitions) + lts.n_states)
    limit, used = budget.max_memory(), budget.resident()
    if used + need <= limit:
        return
    raise StateExplosionError([error(
        "state_explosion",
        f"{lts.name}: writing its {lts.n_states:,} states and {len(lts.transitions):,} transitions as "
        f"{fmt} needs about {size_text(need)} more, past the memory budget of {size_text(limit)} "
        f"({size_text(used)} in use)",
        Span.unknown(path), hint="raise --max-memory, write --format aut (the smallest), or reduce the LTS "
                             "first (--minimise weak)")])
