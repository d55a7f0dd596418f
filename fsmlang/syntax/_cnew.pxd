# The C interface of _cnew.pyx, for the compiled driver (_cparse.pyx): its tokens, the span over a
# run of the value stack, and the node makers of build.NODE_RULES.

cdef class Token:
    cdef readonly str value  # its text (an exact str)
    cdef readonly str type  # its terminal's name
    cdef readonly Py_ssize_t start_pos, end_pos, line, column, end_line, end_column

cdef object _span_over(list c, Py_ssize_t lo, Py_ssize_t hi, str path)

cdef enum:
    MAX_FIELDS = 4

cdef class NodeMaker:
    cdef type cls
    cdef str path
    cdef tuple consts
    cdef Py_ssize_t n
    cdef Py_ssize_t kind[MAX_FIELDS]
    cdef Py_ssize_t index[MAX_FIELDS]
    cdef Py_ssize_t at[MAX_FIELDS + 1]
    cdef Py_ssize_t raw[MAX_FIELDS]
    cdef tuple all_raw
    cdef object make(self, list c)
    cdef bint use_plan(self, object ops, Py_ssize_t none_child, Py_ssize_t size) except -1
    cdef object make_raw(self, list v, Py_ssize_t base, Py_ssize_t size)
    cdef object _node(self, list v, Py_ssize_t base, Py_ssize_t size, bint in_place)
    cdef tuple _all(self, list v, Py_ssize_t base, Py_ssize_t size)

cdef class RuleMaker:
    cdef int rule
    cdef object method
    cdef str path
    cdef object make(self, list c)
    cdef object _process_def(self, list c)
