# Types for the compiled copy of build.py (setup.py): the span walk runs as C calls.
import cython

cdef object _edge(object x, bint last)

cdef bint _is_token(object x)
