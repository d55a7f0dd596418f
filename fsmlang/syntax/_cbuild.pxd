# Types for the compiled copy of build.py (setup.py): the span walk runs as C calls.
import cython

cdef object _edge(object x, bint last)

@cython.locals(i=cython.Py_ssize_t)
cdef object _span_of(object children, str path)
