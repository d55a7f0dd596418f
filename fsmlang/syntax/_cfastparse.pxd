# Types for the compiled copy of fastparse.py (setup.py): the driver's counters and table entries
# are C integers, so the LALR loop runs without boxing them.
import cython

@cython.locals(nt=cython.Py_ssize_t, nn=cython.Py_ssize_t, line=cython.Py_ssize_t,
               line_start=cython.Py_ssize_t, pos=cython.Py_ssize_t, n=cython.Py_ssize_t,
               start=cython.Py_ssize_t, pos_end=cython.Py_ssize_t, tid=cython.Py_ssize_t,
               k=cython.Py_ssize_t, breaks=cython.Py_ssize_t, state=cython.Py_ssize_t,
               act=cython.Py_ssize_t, rule=cython.Py_ssize_t, size=cython.Py_ssize_t,
               key=cython.Py_ssize_t, ns=cython.Py_ssize_t, error_action=cython.Py_ssize_t,
               none_child=cython.Py_ssize_t, top=cython.Py_ssize_t, below=cython.Py_ssize_t, code=cython.Py_ssize_t, lexers=list, lexer=tuple, end_state=cython.Py_ssize_t, end_id=cython.Py_ssize_t,
               actions=cython.int[:], gotos=cython.int[:], rule_lhs=cython.int[:], rule_size=cython.int[:], kind=list,
               keywords=list, states=cython.int[:], sp=cython.Py_ssize_t, line_box=object, value=str, retype=dict, values=list, callbacks=list, units=dict, text=str, entry=tuple, ops=object, children=list, found=cython.Py_ssize_t, base=cython.Py_ssize_t, _popped=cython.Py_ssize_t,
               plan=cython.int[:], members=cython.uchar[:])
cpdef parse_with(builder, str text)

@cython.locals(k=cython.Py_ssize_t, j=cython.Py_ssize_t, op=cython.Py_ssize_t, f=list)
cdef list _children(tuple ops, list c, Py_ssize_t base, Py_ssize_t none_child)

@cython.locals(last=cython.Py_ssize_t, at=cython.Py_ssize_t, p=cython.Py_ssize_t, q=cython.Py_ssize_t,
               j=cython.Py_ssize_t, f=cython.Py_ssize_t, matched=cython.bint)
cdef Py_ssize_t _scan(str text, Py_ssize_t pos, Py_ssize_t n, Py_ssize_t code, int[:] plan,
                      unsigned char[:] members)

@cython.locals(c=cython.Py_ssize_t)
cdef inline bint _in_class(str text, Py_ssize_t q, Py_ssize_t n, Py_ssize_t f,
                           unsigned char[:] members)

cdef inline Py_ssize_t _run_end(str text, Py_ssize_t q, Py_ssize_t n, Py_ssize_t f,
                                unsigned char[:] members)

# The scan plan's layout and _scan's codes: C constants, so _scan's arithmetic stays in C.
cdef Py_ssize_t PLAN_HEADER, STEP_SIZE, KIND, TID, SINGLES, N_SINGLES, FINAL, LEAST
cdef Py_ssize_t AHEAD_KIND, AHEAD_SKIP, AHEAD_CLASS, NO_AHEAD, AHEAD, NOT_AHEAD
cdef Py_ssize_t SHAPE_STEP, REGEX_STEP, SCAN_REGEX, SCAN_NONE, TID_BASE

@cython.locals(q=cython.Py_ssize_t, skip=cython.Py_ssize_t)
cdef bint _ahead_holds(str text, Py_ssize_t p, Py_ssize_t n, int[:] plan, Py_ssize_t at,
                       unsigned char[:] members)
