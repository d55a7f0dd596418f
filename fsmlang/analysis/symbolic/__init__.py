"""The symbolic (BDD) verification engine: `fsmlang check --engine symbolic` and the `auto` policy.

    result = symbolic_check([phil0, fork0, phil1, fork1])
    result.states, result.deadlock_trace, result.error_trace

Local states are binary-encoded, current and next bits interleaved, components in composition order;
the transition relation is partitioned by action and clustered by participant set; images are
relational products (CUDD's and-abstract) followed by a rename.
"""

from .policy import SYMBOLIC_THRESHOLD, choose_engine, product_bound
from .reach import SymbolicResult, symbolic_check

__all__ = ["SYMBOLIC_THRESHOLD", "SymbolicResult", "choose_engine", "product_bound", "symbolic_check"]
