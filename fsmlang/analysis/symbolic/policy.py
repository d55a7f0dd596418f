"""The `--engine auto` policy: which engine, explicit or symbolic, to check a composition with."""

from __future__ import annotations

import math
from collections.abc import Sequence

from ...model.lts import LTS

# Above this bound on the product state space the explicit search is expected to take longer
# than the symbolic one (and to need more memory than a shared machine has): at ~5e6 states an
# explicit BFS in Python takes tens of seconds and gigabytes, the BDD search seconds.
SYMBOLIC_THRESHOLD = 5_000_000


def product_bound(components: Sequence[LTS]) -> int:
    """The product of the components' state counts: an upper bound on the composite's states."""
    return math.prod(c.n_states for c in components)


def choose_engine(components: Sequence[LTS]) -> str:
    """"explicit" when the product of component sizes is at most SYMBOLIC_THRESHOLD, else "symbolic"."""
    return "symbolic" if product_bound(components) > SYMBOLIC_THRESHOLD else "explicit"
