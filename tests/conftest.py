"""Test-wide set-up."""

# C extensions cannot be loaded twice in one process, and pytester's in-process runs (the plugin
# tests) drop modules first imported inside them: import the compiled dependencies up front.
import numpy  # noqa: F401
import scipy.sparse.csgraph  # noqa: F401
