# cython: language_level=3, boundscheck=False, wraparound=False, initializedcheck=False
"""The fast parse path: FSP text -> the AST lark's parser builds with the same AstBuilder, span for
span, from lark's own LALR tables and lexer (tables.py, scan.py), in C; lark's path is the
reference, and the path of every input this defers (Unsupported).

Every piece is lark's: the tokens those of its contextual lexer (the root lexer's token at each
place, read again by the parser state's own lexer where the state lexes by context); the parse its
LALR table; the children each callback receives its child filter of each rule (CHILD_PLANS); the
callbacks the AstBuilder's methods, the brace callback at the same point of the token stream (lark
lexes one token ahead of the parser, as this does). Any error (a syntax error, a character no
terminal matches, a shape error of the builder) raises Unsupported or BuildError, and the caller
parses again with lark, so every message and position stays lark's. What is C is only how values
are held: the state stack, tables and scan plans are C arrays; a token is made only for the tokens
a callback receives; the values a reduction consumes are dropped from the end of the stack.
"""

from cpython.ref cimport PyObject
from libc.stdlib cimport free, realloc

cdef extern from "Python.h":
    Py_ssize_t PyUnicode_GET_LENGTH(object)
    int PyUnicode_KIND(object)
    void* PyUnicode_DATA(object)
    Py_UCS4 PyUnicode_READ(int kind, void* data, Py_ssize_t i)
    object PyUnicode_Substring(object, Py_ssize_t, Py_ssize_t)
    PyObject* PyList_GET_ITEM(object, Py_ssize_t)
    Py_ssize_t PyList_GET_SIZE(object)

from . import scan as S
from . import tables as F
from .tables import Token

Unsupported = S.Unsupported

# A rule's recipe: a unit rule (no value of its own); its one child's value; its callback (or an
# inlined rule's list) called with its children.
cdef enum:
    R_UNIT, R_ONE, R_CALL
    MAX_TERMINALS = 256  # scan.TID_BASE

# ---- the tables, once per process (tables.prepared(), as C arrays) -------------------------------
cdef bint _ready = False
cdef object _keep  # the memoryviews that own the arrays below
cdef int* _actions
cdef int* _gotos
cdef int* _rule_lhs
cdef int* _rule_size
cdef int* _plan
cdef unsigned char* _members
cdef int _kind[MAX_TERMINALS]
cdef list _keywords, _lexers, _names
cdef Py_ssize_t _nt, _nn, _end_id, _start, _end_state, _error, _none_child
# scan.scan_plans' layout
cdef Py_ssize_t PLAN_HEADER, STEP_SIZE, KIND, TID, SINGLES, N_SINGLES, FINAL, LEAST
cdef Py_ssize_t AHEAD_KIND, AHEAD_SKIP, AHEAD_CLASS, NO_AHEAD, AHEAD, REGEX_STEP
cdef Py_ssize_t SCAN_REGEX, SCAN_NONE, TID_BASE


cdef void _load() except *:
    """Fill the tables from tables.prepared()."""
    global _ready, _keep, _actions, _gotos, _rule_lhs, _rule_size, _plan, _members
    global _keywords, _lexers, _names, _nt, _nn, _end_id, _start, _end_state, _error, _none_child
    global PLAN_HEADER, STEP_SIZE, KIND, TID, SINGLES, N_SINGLES, FINAL, LEAST
    global AHEAD_KIND, AHEAD_SKIP, AHEAD_CLASS, NO_AHEAD, AHEAD, REGEX_STEP
    global SCAN_REGEX, SCAN_NONE, TID_BASE
    cdef int[::1] actions, gotos, lhs, size, plan
    cdef unsigned char[::1] members
    cdef Py_ssize_t t
    T = F.data()
    lexers, keywords, kind, end_id, (a, g, l, s), (p, m) = F.prepared()
    actions, gotos, lhs, size, plan, members = a, g, l, s, p, m
    _keep = (actions, gotos, lhs, size, plan, members)
    _actions, _gotos, _rule_lhs, _rule_size = &actions[0], &gotos[0], &lhs[0], &size[0]
    _plan, _members = &plan[0], &members[0]
    assert len(T.TERMINALS) <= MAX_TERMINALS and S.TID_BASE == MAX_TERMINALS
    _nt, _nn = len(T.TERMINALS), len(T.NONTERMINALS)
    _end_id, _start, _end_state = end_id, T.START, T.END
    _error, _none_child = F.ERROR_ACTION, T.NONE_CHILD
    _keywords, _lexers, _names = keywords, lexers, list(T.TERMINALS)
    for t in range(_nt):
        _kind[t] = kind[t]
    PLAN_HEADER, STEP_SIZE, KIND, TID = S.PLAN_HEADER, S.STEP_SIZE, S.KIND, S.TID
    SINGLES, N_SINGLES, FINAL, LEAST = S.SINGLES, S.N_SINGLES, S.FINAL, S.LEAST
    AHEAD_KIND, AHEAD_SKIP, AHEAD_CLASS = S.AHEAD_KIND, S.AHEAD_SKIP, S.AHEAD_CLASS
    NO_AHEAD, AHEAD, REGEX_STEP = S.NO_AHEAD, S.AHEAD, S.REGEX_STEP
    SCAN_REGEX, SCAN_NONE, TID_BASE = S.SCAN_REGEX, S.SCAN_NONE, S.TID_BASE
    _ready = True


# ---- the root lexer's token at a place, by the scan plans (scan.py) ------------------------------------------
cdef inline bint _in_class(int kind, void* data, Py_ssize_t q, Py_ssize_t n, Py_ssize_t f):
    cdef Py_ssize_t c
    if q >= n:
        return False
    c = <Py_ssize_t>PyUnicode_READ(kind, data, q)
    return _members[f * 129 + (c if c < 128 else 128)] != 0


cdef Py_ssize_t _scan(int kind, void* data, Py_ssize_t pos, Py_ssize_t n, Py_ssize_t code):
    """The root lexer's token at `pos` (whose character's code, 128 for any non-ASCII one, is
    `code`) as end * TID_BASE + terminal id, where a shape decides; SCAN_REGEX where the regex
    engine must (an alternative of no shape is reached), SCAN_NONE where no alternative matches."""
    cdef Py_ssize_t at = PLAN_HEADER + STEP_SIZE * (_plan[2 * code] - 1)
    cdef Py_ssize_t last = at + STEP_SIZE * _plan[2 * code + 1]
    cdef Py_ssize_t p, q, j, f, skip
    cdef bint matched
    while at < last:
        at += STEP_SIZE
        if _plan[at + KIND] == REGEX_STEP:
            return SCAN_REGEX
        p = pos
        matched = True
        for j in range(_plan[at + SINGLES], _plan[at + SINGLES] + _plan[at + N_SINGLES]):
            if not _in_class(kind, data, p, n, _plan[j]):
                matched = False
                break
            p += 1
        if not matched:
            continue
        f = _plan[at + FINAL]
        if f >= 0:
            q = p
            while _in_class(kind, data, q, n, f):
                q += 1
            if q - p < _plan[at + LEAST]:
                continue
            p = q
        if _plan[at + AHEAD_KIND] != NO_AHEAD:
            skip = _plan[at + AHEAD_SKIP]
            q = p
            if skip >= 0:
                while _in_class(kind, data, q, n, skip):
                    q += 1
            if _in_class(kind, data, q, n, _plan[at + AHEAD_CLASS]) != (_plan[at + AHEAD_KIND] == AHEAD):
                continue
        return p * TID_BASE + _plan[at + TID]
    return SCAN_NONE


# ---- per-rule recipes ----------------------------------------------------------------------------
cdef class _Recipes:
    """Per rule (tables.callbacks of one builder): its recipe, the position of its one child
    (R_ONE; -1: None), its callback, its child plan and whether a lone child is its value."""

    cdef unsigned char* kind
    cdef Py_ssize_t* one
    cdef unsigned char* expand1
    cdef list call, ops

    def __dealloc__(self):
        free(self.kind)
        free(self.one)
        free(self.expand1)


cdef _Recipes _recipes(builder):
    """The recipe of every rule for `builder` (tables.callbacks' entries, sorted by kind)."""
    cdef Py_ssize_t r, n = len(F.data().RULES)
    cdef _Recipes rec = _Recipes.__new__(_Recipes)
    callbacks = F.callbacks(builder)
    rec.kind = <unsigned char*>realloc(NULL, n)
    rec.one = <Py_ssize_t*>realloc(NULL, n * sizeof(Py_ssize_t))
    rec.expand1 = <unsigned char*>realloc(NULL, n)
    if rec.kind == NULL or rec.one == NULL or rec.expand1 == NULL:
        raise MemoryError()
    rec.call, rec.ops = [None] * n, [None] * n
    for r in range(n):
        entry = callbacks[r]
        rec.one[r], rec.expand1[r] = -1, 0
        if entry is None:
            rec.kind[r] = R_UNIT
            continue
        call, ops, expand1 = entry
        rec.call[r], rec.ops[r], rec.expand1[r] = call, ops, bool(expand1)
        rec.kind[r] = R_CALL
        if ops is not None and expand1 and len(ops) == 1 and (ops[0] >= 0):  # always one child
            rec.kind[r] = R_ONE
            rec.one[r] = -1 if ops[0] == _none_child else ops[0]
    return rec


cdef list _children(tuple ops, list c, Py_ssize_t base):
    """The children a rule's callback receives, by its plan `ops` (CHILD_PLANS, where _none_child
    stands for None) from those it parsed, `c[base:]` (read in place, not copied), as lark's child
    filter passes them: an inlined list first is grown in place, as lark does (x* costs n, not n^2)."""
    cdef Py_ssize_t k = 0, j, op
    cdef list f
    if ops and <Py_ssize_t>ops[0] < 0:  # an inlined list first: grown in place
        f = c[base + ~(<Py_ssize_t>ops[0])]
        k = 1
    else:
        f = []
    for j in range(k, len(ops)):
        op = ops[j]
        if op == _none_child:
            f.append(None)
        elif op >= 0:
            f.append(<object>PyList_GET_ITEM(c, base + op))
        else:
            f.extend(<list>PyList_GET_ITEM(c, base + ~op))
    return f


cdef inline object _token(str value, Py_ssize_t tid, Py_ssize_t start, Py_ssize_t end,
                          Py_ssize_t line, Py_ssize_t line_start):
    """A tables.Token of `value` with its terminal's name and its place."""
    t = Token(value)
    t.type = <str>PyList_GET_ITEM(_names, tid)
    t.start_pos, t.end_pos = start, end
    t.line, t.column = line, start - line_start + 1
    t.end_line, t.end_column = line, end - line_start + 1
    return t


# ---- the lexer: the text read one token ahead of the parser, as lark's is -------------------------
cdef struct Lexer:
    int kind  # the text's PEP 393 kind and data
    void* data
    Py_ssize_t n, pos  # its length; where the next token starts
    Py_ssize_t line, line_start  # the line at pos (1-based) and the offset where it starts


cdef Py_ssize_t _next_terminal(Lexer* lx, str text, Py_ssize_t* start) except -2:
    """The root lexer's terminal of the next token that is not ignored, its text from *start to
    lx.pos (the end's id at the end of the text); the line count moved over what it passes."""
    cdef Py_ssize_t c, code, found, tid, i
    while True:
        start[0] = lx.pos
        if lx.pos == lx.n:
            return _end_id
        c = <Py_ssize_t>PyUnicode_READ(lx.kind, lx.data, lx.pos)
        code = c if c < 128 else 128
        found = _scan(lx.kind, lx.data, lx.pos, lx.n, code)
        if found >= 0:
            lx.pos = found // TID_BASE
            tid = found % TID_BASE
        else:
            lexer = _lexers[code]
            if lexer is None:
                lexer = S.character_lexer(_lexers, code)
            m = lexer[0](text, lx.pos) if found == SCAN_REGEX else None
            if m is None:  # a character that no terminal matches
                raise Unsupported(lx.pos)
            lx.pos = m.end()
            tid = lexer[1][m.lastindex]
        if _kind[tid] < 3:
            return tid
        if _kind[tid] == 4:  # ignored, and may hold line breaks
            for i in range(start[0], lx.pos):
                if PyUnicode_READ(lx.kind, lx.data, i) == 10:
                    lx.line += 1
                    lx.line_start = i + 1


cdef object _read_token(Lexer* lx, str text, Py_ssize_t top, Py_ssize_t* tid_out):
    """The next token as the parser in state `top` reads it: its terminal in *tid_out (a keyword
    retyped, as lark's `unless` does; read again by the state's own lexer where the state does not
    accept the root lexer's), and the Token a callback receives, None where none does."""
    cdef Py_ssize_t start, tid = _next_terminal(lx, text, &start)
    cdef str value = None
    tid_out[0] = tid
    if tid == _end_id:
        return None
    words = <object>PyList_GET_ITEM(_keywords, tid)
    if words is not None:  # a name: a keyword, retyped as lark's `unless` does, or itself
        value = PyUnicode_Substring(text, start, lx.pos)
        retyped = (<dict>words).get(value)
        if retyped is not None:
            tid = retyped
    if _actions[top * _nt + tid] == _error:  # lexed by context here, or an error
        tid, lx.pos = S.relex(text, start, top)
        if _actions[top * _nt + tid] == _error:
            raise Unsupported(start)
        value = None
    tid_out[0] = tid
    if not _kind[tid]:  # anonymous: the builder never sees it
        return None
    if value is None:
        value = PyUnicode_Substring(text, start, lx.pos)
    return _token(value, tid, start, lx.pos, lx.line, lx.line_start)


# ---- the parser --------------------------------------------------------------------------------
cdef struct Stack:
    int* states  # the LALR states, states[0..sp]
    Py_ssize_t sp, cap


cdef void _push(Stack* st, Py_ssize_t state) except *:
    cdef int* grown
    st.sp += 1
    if st.sp == st.cap:
        grown = <int*>realloc(st.states, 2 * st.cap * sizeof(int))
        if grown == NULL:
            raise MemoryError()
        st.states, st.cap = grown, 2 * st.cap
    st.states[st.sp] = <int>state


cdef object _reduced(_Recipes rec, list values, Py_ssize_t rule, Py_ssize_t size):
    """The value a reduction by `rule` (not a unit rule) makes of the parser's last `size` values."""
    cdef Py_ssize_t i, base = PyList_GET_SIZE(values) - size
    cdef int rk = rec.kind[rule]
    if rk == R_ONE:
        i = rec.one[rule]
        return None if i < 0 else <object>PyList_GET_ITEM(values, base + i)
    ops = <object>PyList_GET_ITEM(rec.ops, rule)
    call = <object>PyList_GET_ITEM(rec.call, rule)
    children = values[base:] if ops is None else _children(ops, values, base)
    if ops is not None and rec.expand1[rule] and len(children) == 1:
        return children[0]
    if call is None:  # an inlined rule: its children, for its parent to splice in
        return children
    return call(children)


def parse_with(builder, str text):
    """The value lark's parser returns for `text` with `builder` (an AstBuilder) as its
    transformer, or Unsupported where the fast path cannot vouch for the result."""
    if not _ready:
        _load()
    cdef _Recipes rec = _recipes(builder)
    cdef Stack st
    st.sp, st.cap = 0, 256
    st.states = <int*>realloc(NULL, st.cap * sizeof(int))
    if st.states == NULL:
        raise MemoryError()
    try:
        return _parse(builder, text, rec, &st)
    finally:
        free(st.states)


cdef object _parse(builder, str text, _Recipes rec, Stack* st):
    """parse_with's loop: shift each token, reduce while the table says so, to the accepting state."""
    cdef Lexer lx
    cdef Py_ssize_t tid, state, act, rule, size
    cdef list values = []
    lx.kind, lx.data, lx.n = PyUnicode_KIND(text), PyUnicode_DATA(text), PyUnicode_GET_LENGTH(text)
    lx.pos, lx.line, lx.line_start = 0, 1, 0
    st.states[0] = _start
    on_brace = builder.on_brace
    while True:
        tok = _read_token(&lx, text, st.states[st.sp], &tid)
        if tok is not None and _kind[tid] == 2:
            on_brace(tok)
        state = st.states[st.sp]
        while True:
            act = _actions[state * _nt + tid]
            if act >= 0:  # shift
                if act == _error:
                    raise Unsupported(lx.pos)
                _push(st, act)
                values.append(tok)
                break
            rule = ~act
            if rec.kind[rule] == R_UNIT:  # the value stays; the top state is the goto of the one below
                state = st.states[st.sp] = _gotos[st.states[st.sp - 1] * _nn + _rule_lhs[rule]]
                continue
            size = _rule_size[rule]
            made = _reduced(rec, values, rule, size)
            del values[PyList_GET_SIZE(values) - size:]
            values.append(made)
            st.sp -= size
            state = _gotos[st.states[st.sp] * _nn + _rule_lhs[rule]]
            _push(st, state)
            if state == _end_state and tid == _end_id:
                return <object>PyList_GET_ITEM(values, PyList_GET_SIZE(values) - 1)


def root_token(str text, Py_ssize_t pos):
    """What the scan plans give for the root lexer's token at `pos` (a test compares it with lark's
    root lexer): end * TID_BASE + terminal id, SCAN_REGEX or SCAN_NONE."""
    if not _ready:
        _load()
    cdef Py_ssize_t c = <Py_ssize_t>PyUnicode_READ(PyUnicode_KIND(text), PyUnicode_DATA(text), pos)
    return _scan(PyUnicode_KIND(text), PyUnicode_DATA(text), pos, PyUnicode_GET_LENGTH(text),
                 c if c < 128 else 128)
