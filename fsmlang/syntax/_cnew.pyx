# cython: language_level=3
"""Records made without their Python __init__: the fields set in order, as that __init__ sets them.

A record's generated __init__ (fsmlang/records.py) sets each field with object.__setattr__; this
does the same from C (the object's class, field order, defaults and default factories included),
for the parser's half a million AST nodes and spans. build.py falls back to calling the class.
A slotted record (`@record(slots=True)`: the AST and Span) has its fields stored straight into its
slots, found at the offsets its slot descriptors give; any other record through its attributes.
The pure fast parser's tokens are made the same way (`token`); the compiled driver's (_cparse.pyx)
are `Token`s, their fields C values. A node's span is computed from its children here (`span_of`,
build.py's `_span_of` reading slots), and so is every node of a build.NODE_RULES rule
(`NodeMaker`, from a children list or, for the driver, in place on its value stack); a test
compares all of them with build.py's plain functions.

The records made here are left out of the cycle collector's lists, as CPython leaves out a tuple of
atoms: an AST node is frozen and holds only strings, numbers, tuples and other such records, so it
can be in no reference cycle (a cycle needs a mutable link), and reference counting frees it. Kept
in, the first collections after a large parse visited its million objects (0.2-0.4 s).
"""

cimport cython
from cpython.bytes cimport PyBytes_AS_STRING
from cpython.object cimport PyObject_GenericSetAttr, PyTypeObject
from cpython.ref cimport PyObject, Py_INCREF
from cpython.tuple cimport PyTuple_New


cdef extern from "Python.h":
    void PyObject_GC_UnTrack(object op)
    PyObject* PyList_GET_ITEM(object list, Py_ssize_t i)
    Py_ssize_t PyList_GET_SIZE(object list)
    void PyTuple_SET_ITEM(object tuple, Py_ssize_t i, object item)  # steals a reference
    bint PyObject_IS_GC(object op)
    bint PyObject_GC_IsTracked(object op)
    object PyType_GenericAlloc(type t, Py_ssize_t n)
    ctypedef struct PyMemberDef:
        int type
        Py_ssize_t offset
    ctypedef struct PyMemberDescrObject:
        PyMemberDef *d_member
    int T_OBJECT_EX

import struct
from dataclasses import MISSING
from types import MemberDescriptorType

cdef dict _PLANS = {}
cdef object _FACTORY = object()

# The last plan looked up per hash of a class's address (a direct-mapped cache in front of _PLANS,
# which owns both the class and the plan, so the borrowed pointers here stay valid).
cdef enum:
    CACHE_SIZE = 256
cdef PyObject* _cached_cls[CACHE_SIZE]
cdef PyObject* _cached_plan[CACHE_SIZE]


cdef inline Py_ssize_t _cache_line(type cls):
    return (<size_t><PyObject*>cls >> 4) & (CACHE_SIZE - 1)


cdef Py_ssize_t _member_offset(object slot, type owner):
    """The offset of `slot` when it is an object member descriptor of `owner` itself, else -1."""
    if (type(slot) is not MemberDescriptorType or slot.__objclass__ is not owner
            or (<PyMemberDescrObject*>slot).d_member.type != T_OBJECT_EX):
        return -1
    return (<PyMemberDescrObject*>slot).d_member.offset


cdef tuple _plan(type cls):
    """(field names, defaults, slot offsets or None): a default is the value, _FACTORY paired with a
    factory, or MISSING; the offsets (packed C Py_ssize_t) where every field is an object slot of
    the class itself."""
    cdef Py_ssize_t at
    names = []
    defaults = []
    for f in cls.__dataclass_fields__.values():
        names.append(f.name)
        if f.default is not MISSING:
            defaults.append(f.default)
        elif f.default_factory is not MISSING:
            defaults.append((_FACTORY, f.default_factory))
        else:
            defaults.append(MISSING)
    offsets = []
    for name in names:
        at = _member_offset(cls.__dict__.get(name), cls)
        if at < 0:
            offsets = None
            break
        offsets.append(at)
    packed = None if offsets is None else struct.pack(f"{len(offsets)}n", *offsets)
    plan = (tuple(names), tuple(defaults), packed)
    _PLANS[cls] = plan
    return plan


cdef inline tuple _plan_of(type cls):
    """The plan of `cls`, from the cache, _PLANS, or made."""
    cdef Py_ssize_t line = _cache_line(cls)
    if _cached_cls[line] == <PyObject*>cls:
        return <tuple>_cached_plan[line]
    plan = _PLANS.get(cls)
    if plan is None:
        plan = _plan(cls)
    _cached_cls[line], _cached_plan[line] = <PyObject*>cls, <PyObject*>plan
    return <tuple>plan


cdef object _atomic(object t):
    """`t` (a new tuple or frozenset of AST values) left out of the cycle collector's lists where
    none of its items is in them, as the records here are: it can then be in no cycle. (CPython's
    collector concludes as much of such a tuple itself, but only in a pass over every one: 25-35
    ms after a 1 MB parse, whose 95,000 tuples would wait for it.)"""
    for x in t:
        if PyObject_IS_GC(x) and PyObject_GC_IsTracked(x):
            return t
    PyObject_GC_UnTrack(t)
    return t


cdef inline void _store(object obj, Py_ssize_t offset, object value):
    """Set the empty object slot at `offset` of `obj` (a new reference to `value`)."""
    Py_INCREF(value)
    (<PyObject**>((<char*><PyObject*>obj) + offset))[0] = <PyObject*>value


cdef inline object _slot(object obj, Py_ssize_t offset):
    """The value in the object slot at `offset` of `obj`; AttributeError where it is empty."""
    cdef PyObject* value = (<PyObject**>((<char*><PyObject*>obj) + offset))[0]
    if value == NULL:
        raise AttributeError("an empty slot")
    return <object>value


def new(type cls, *args):
    """`cls(*args)` for a record class `cls`, its fields set directly."""
    return _new_from(cls, args)


cdef object _new_from(type cls, tuple args):
    """new(cls, *args), called from C."""
    cdef tuple plan = _plan_of(cls)
    cdef tuple names = plan[0]
    cdef tuple defaults = plan[1]
    offsets = plan[2]
    cdef Py_ssize_t i, n = len(args), size = len(names)
    cdef Py_ssize_t* at = NULL if offsets is None else <Py_ssize_t*>PyBytes_AS_STRING(offsets)
    if n > size:
        return cls(*args)  # the class's own error
    for i in range(n, size):
        if defaults[i] is MISSING:
            return cls(*args)  # the class's own error
    obj = PyType_GenericAlloc(cls, 0)  # every slot empty (NULL)
    for i in range(size):
        if i < n:
            value = args[i]
        else:
            value = defaults[i]
            if type(value) is tuple and len(<tuple>value) == 2 and (<tuple>value)[0] is _FACTORY:
                value = (<tuple>value)[1]()
        if at == NULL:
            PyObject_GenericSetAttr(obj, names[i], value)
        else:
            _store(obj, at[i], value)
    PyObject_GC_UnTrack(obj)
    return obj


TOKEN_FIELDS = ("type", "start_pos", "end_pos", "line", "column", "end_line", "end_column")
cdef dict _TOKEN_OFFSETS = {}  # token class -> its TOKEN_FIELDS slot offsets (packed)
cdef PyObject* _TOKEN = NULL  # the first token class made here (the fast parser's), and its offsets
cdef Py_ssize_t _TOKEN_AT[7]


cdef bytes _token_offsets(type cls):
    """The offsets of the slots TOKEN_FIELDS of `cls` (a str subclass with those slots), in order."""
    global _TOKEN
    cdef Py_ssize_t k
    if not issubclass(cls, str) or cls.__init__ is not str.__init__:
        raise TypeError(f"{cls.__name__} is not a str subclass made by str.__new__ alone")
    offsets = []
    for name in TOKEN_FIELDS:
        at = _member_offset(cls.__dict__[name], cls)
        if at < 0:
            raise TypeError(f"{cls.__name__}.{name} is not a slot of the class")
        offsets.append(at)
    found = _TOKEN_OFFSETS[cls] = struct.pack("7n", *offsets)
    if _TOKEN == NULL:  # (kept alive by _TOKEN_OFFSETS)
        _TOKEN = <PyObject*>cls
        for k in range(7):
            _TOKEN_AT[k] = offsets[k]
    return found


def token(type cls, str value, kind, start_pos, end_pos, line, column, end_line, end_column):
    """`cls(value)` (a str subclass with the slots TOKEN_FIELDS) with those slots set, in that order."""
    cdef Py_ssize_t* at = _TOKEN_AT
    if <PyObject*>cls != _TOKEN:
        offsets = _TOKEN_OFFSETS.get(cls)
        if offsets is None:
            offsets = _token_offsets(cls)
        if <PyObject*>cls != _TOKEN:  # (the first class registered is _TOKEN)
            at = <Py_ssize_t*>PyBytes_AS_STRING(offsets)
    args = (value,)
    # cls(value), every slot empty (NULL), without type.__call__: cls has str's __init__ (a no-op)
    obj = (<PyTypeObject*>cls).tp_new(cls, <PyObject*>args, NULL)
    _store(obj, at[0], kind)
    _store(obj, at[1], start_pos)
    _store(obj, at[2], end_pos)
    _store(obj, at[3], line)
    _store(obj, at[4], column)
    _store(obj, at[5], end_line)
    _store(obj, at[6], end_column)
    return obj


@cython.freelist(1024)
cdef class Token:
    """A token of the compiled driver (_cparse.pyx): its text and lark's Token fields, stored as C
    values and boxed only where read. Not a str, unlike lark's tokens: build.py reads every token
    through str() and its fields (build._is_token knows both kinds)."""

    def __str__(self) -> str:
        return self.value

    def __len__(self) -> int:
        return len(self.value)

    def __repr__(self) -> str:
        return f"Token({self.type!r}, {self.value!r})"


cdef inline Py_ssize_t _token_field(Token t, int in_token):
    """A Token's field number `in_token` of TOKEN_FIELDS (3 to 6: line, column, end_line, end_column)."""
    if in_token == 3:
        return t.line
    if in_token == 4:
        return t.column
    if in_token == 5:
        return t.end_line
    return t.end_column


# ---- spans: Span(line, column, end_line, end_column, path) --------------------------------------
cdef type _SPAN = None  # the Span class, once known
cdef bint _SPAN_SLOTTED = False  # whether its five fields are object slots, at _SPAN_AT
cdef Py_ssize_t _SPAN_AT[5]


cdef void _know_span() except *:
    """Set _SPAN, and _SPAN_AT where Span is slotted."""
    global _SPAN, _SPAN_SLOTTED
    from fsmlang.diagnostics import Span

    offsets = _plan_of(Span)[2]
    if offsets is not None:
        for k in range(5):
            _SPAN_AT[k] = (<Py_ssize_t*>PyBytes_AS_STRING(offsets))[k]
    _SPAN, _SPAN_SLOTTED = Span, offsets is not None


def span_between(first, last, str path):
    """Span(first.line, first.column, last.end_line, last.end_column, path), stored into its slots."""
    return _between(first, last, path)


cdef object _between(object first, object last, str path):
    """span_between, called from C."""
    if _SPAN is None:
        _know_span()
    if not _SPAN_SLOTTED:  # through its attributes
        return new(_SPAN, first.line, first.column, last.end_line, last.end_column, path)
    obj = PyType_GenericAlloc(_SPAN, 0)  # every slot empty (NULL)
    _store(obj, _SPAN_AT[0], _place(first, 0, 3, "line"))
    _store(obj, _SPAN_AT[1], _place(first, 1, 4, "column"))
    _store(obj, _SPAN_AT[2], _place(last, 2, 5, "end_line"))
    _store(obj, _SPAN_AT[3], _place(last, 3, 6, "end_column"))
    _store(obj, _SPAN_AT[4], path)
    PyObject_GC_UnTrack(obj)
    return obj


cdef inline object _place(object x, int field, int in_token, str name):
    """Field `name` of `x`: from its slot when x is a Span (Span field number `field`) or a token
    made by `token` (TOKEN_FIELDS' number `in_token`), else as its attribute."""
    cdef type cls = type(x)
    if cls is Token:
        return _token_field(<Token>x, in_token)
    if cls is _SPAN:
        return _slot(x, _SPAN_AT[field])
    if <PyObject*>cls == _TOKEN:
        return _slot(x, _TOKEN_AT[in_token])
    offsets = _TOKEN_OFFSETS.get(cls)
    if offsets is None:
        return getattr(x, name)
    return _slot(x, (<Py_ssize_t*>PyBytes_AS_STRING(offsets))[in_token])


# ---- a node's span from its children: build.py's _span_of and _edge, read from slots -------------
cdef dict _SPAN_SLOT = {}  # type -> offset of its `span` object slot, or -1 (read as an attribute)
cdef PyObject* _slot_cls[CACHE_SIZE]  # a direct-mapped cache in front of it (_SPAN_SLOT owns the classes)
cdef Py_ssize_t _slot_at[CACHE_SIZE]


cdef Py_ssize_t _span_slot(type cls) except -2:
    """The offset of the `span` object slot that attribute reads of `cls`'s instances find (the
    first `span` of its MRO is a member descriptor: a data descriptor, so no instance dict
    shadows it), else -1."""
    cdef Py_ssize_t line = _cache_line(cls)
    if _slot_cls[line] == <PyObject*>cls:
        return _slot_at[line]
    found = _SPAN_SLOT.get(cls)
    cdef Py_ssize_t offset = -1
    if found is not None:
        offset = <Py_ssize_t>found
    else:
        for base in cls.__mro__:
            slot = (<type>base).__dict__.get("span")
            if slot is not None:
                offset = _member_offset(slot, <type>base)
                break
        _SPAN_SLOT[cls] = offset
    _slot_cls[line], _slot_at[line] = <PyObject*>cls, offset
    return offset


cdef object _positioned_span(object x):
    """x.span (None where x has none), when it is a known Span (line > 0), else None."""
    cdef Py_ssize_t offset = _span_slot(type(x))
    cdef PyObject* value
    if offset >= 0:
        value = (<PyObject**>((<char*><PyObject*>x) + offset))[0]
        if value == NULL:
            return None
        sp = <object>value
    else:
        sp = getattr(x, "span", None)
    if sp is None:
        return None
    line = _slot(sp, _SPAN_AT[0]) if type(sp) is _SPAN and _SPAN_SLOTTED else sp.line
    return sp if line > 0 else None


cdef object _edge(object x, bint last):
    """build._edge: the first (or the last) positioned item of `x` (a token or a Span), or None."""
    cdef Py_ssize_t i, n
    if type(x) is Token:
        return x
    if isinstance(x, str):  # a token, or a modifier word (no place)
        return None if type(x) is str else x
    if isinstance(x, (tuple, list)):
        n = len(x)
        for i in range(n):
            found = _edge(x[n - 1 - i] if last else x[i], last)
            if found is not None:
                return found
        return None
    if x is None:
        return None
    return _positioned_span(x)


cdef inline object _path_of(object span):
    """span.path of a Span."""
    return _slot(span, _SPAN_AT[4]) if _SPAN_SLOTTED else span.path


def span_of(children, str path):
    """build._span_of: from the first positioned item of `children` (a list) to the last; unknown
    if none; one node's own span where it is the only positioned item (and of this path)."""
    return _span_of(children, path)


cdef object _span_of(object children, str path):
    """span_of, called from C."""
    c = children if type(children) is list else list(children)
    return _span_over(c, 0, PyList_GET_SIZE(c), path)


cdef object _span_over(list c, Py_ssize_t lo, Py_ssize_t hi, str path):
    """_span_of of the children c[lo:hi] (read in place)."""
    cdef Py_ssize_t i
    if _SPAN is None:
        _know_span()
    first = None
    for i in range(lo, hi):
        x = <object>PyList_GET_ITEM(c, i)
        if x is not None:
            first = _edge(x, False)
            if first is not None:
                break
    if first is None:
        return _SPAN.unknown(path)
    for i in range(hi - 1, lo - 1, -1):
        x = <object>PyList_GET_ITEM(c, i)
        if x is not None:
            end = _edge(x, True)
            if end is not None:
                if end is first and type(first) is _SPAN and _path_of(first) == path:
                    return first  # one node's span: the same value (spans are frozen)
                return _between(first, end, path)
    return _SPAN.unknown(path)  # unreachable: `first` was found


# ---- nodes made from their children by position alone (build.NODE_RULES) -------------------------
cdef enum:
    CHILD, TEXT, ALL, CONST  # build.CHILD, TEXT, ALL, CONST: how a field comes from the children


cdef inline object _text(object x):
    """str(x), a Token's text without a copy."""
    return (<Token>x).value if type(x) is Token else str(x)


cdef class NodeMaker:
    """Makes cls(field..., span_of(children, path)) from a rule's children, each field as
    build._field takes it: what build's NODE_RULES method returns, made from C. Fields (.pxd):
    per field its kind and child index; the slot offsets `at` of the fields and the span; for
    make_raw, per field the position of its child among the rule's parsed values (-1: None) and
    the positions of ALL's children."""

    def __call__(self, list c):
        return self.make(c)

    cdef object make(self, list c):
        """The node of the rule whose children are `c`."""
        return self._node(c, 0, len(c), False)

    cdef bint use_plan(self, object ops, Py_ssize_t none_child, Py_ssize_t size) except -1:
        """Prepare make_raw for a rule of `size` symbols and child plan `ops` (fastparse._children's;
        None: every parsed value is a child); False where the plan splices an inlined list (the
        children are not at fixed places)."""
        cdef Py_ssize_t i, j, op
        if ops is None:
            positions = tuple(range(size))
        else:
            positions = []
            for op in ops:
                if op < 0:
                    return False
                positions.append(-1 if op == none_child else op)
            positions = tuple(positions)
        for i in range(self.n):
            j = self.index[i]
            if self.kind[i] == CHILD or self.kind[i] == TEXT:
                self.raw[i] = positions[j]  # (j = -1: the last)
        self.all_raw = positions
        return True

    cdef object make_raw(self, list v, Py_ssize_t base, Py_ssize_t size):
        """make() of the rule whose parsed values are v[base:base + size] (use_plan prepared the
        places of its children): the same node, with no children list. The span runs over the
        parsed values, whose only values that are not children are None (the anonymous tokens),
        which spans pass over."""
        return self._node(v, base, size, True)

    cdef object _node(self, list v, Py_ssize_t base, Py_ssize_t size, bint in_place):
        """The node of the rule whose values are v[base:base + size]: its parsed values in place
        (make_raw), or its children list (make: v itself, base 0)."""
        cdef Py_ssize_t i, k, r
        span = _span_over(v, base, base + size, self.path)  # (the fields do not change it)
        obj = PyType_GenericAlloc(self.cls, 0)  # every slot empty (NULL): freed as it is on error
        for i in range(self.n):
            k = self.kind[i]
            if k == CHILD or k == TEXT:
                if in_place:
                    r = self.raw[i]
                    value = None if r < 0 else <object>PyList_GET_ITEM(v, base + r)
                else:
                    value = v[self.index[i]]  # (checked; -1: the last)
                if k == TEXT:
                    value = _text(value)
            elif k == ALL:
                value = self._all(v, base, size) if in_place else _atomic(tuple(v))
            else:
                value = self.consts[i]
            _store(obj, self.at[i], value)
        _store(obj, self.at[self.n], span)
        PyObject_GC_UnTrack(obj)
        return obj

    cdef tuple _all(self, list v, Py_ssize_t base, Py_ssize_t size):
        """tuple(children) of make_raw's rule."""
        cdef Py_ssize_t i, r, m = len(self.all_raw)
        cdef tuple t = PyTuple_New(m)
        for i in range(m):
            r = <Py_ssize_t>self.all_raw[i]
            x = None if r < 0 else <object>PyList_GET_ITEM(v, base + r)
            Py_INCREF(x)
            PyTuple_SET_ITEM(t, i, x)
        return _atomic(t)


def node_maker(type cls, tuple fields, str path):
    """The NodeMaker of a rule's NODE_RULES node (fields: its (how, index or constant) pairs): called
    with the rule's children, or from the compiled driver in place on its value stack; None where
    `cls` is not a slotted record of exactly those fields and a span, or the fields are more than
    a maker holds."""
    cdef tuple plan = _plan_of(cls)
    cdef Py_ssize_t i, n = len(fields)
    if plan[2] is None or len(plan[0]) != n + 1 or n > MAX_FIELDS:
        return None
    cdef Py_ssize_t* at = <Py_ssize_t*>PyBytes_AS_STRING(plan[2])
    cdef NodeMaker made = NodeMaker.__new__(NodeMaker)
    made.cls, made.path, made.n = cls, path, n
    consts = []
    for i in range(n):
        how, arg = fields[i]
        made.kind[i] = how
        made.index[i] = arg if how in (CHILD, TEXT) else 0
        consts.append(arg if how == CONST else None)
        made.at[i] = at[i]
    made.at[n] = at[n]
    made.consts = tuple(consts)
    return made


# ---- the hot rules of no fixed shape: build.AstBuilder's methods of them, in C --------------------
RULE_MAKERS = ("prefix", "choice_item", "e_int", "local_def", "process_def")
cdef enum:
    PREFIX, CHOICE_ITEM, E_INT, LOCAL_DEF, PROCESS_DEF  # RULE_MAKERS' numbers

cdef type _Labels = None  # fsmlang.syntax.ast's classes, once a RuleMaker is made
cdef type _PUpper, _PIndex, _IndexExpr, _Ref, _ChoiceItem, _Int, _LocalDef, _ProcessDef
cdef dict _ENDINGS  # a terminal's name -> the node a process of that one token is (_as_process)


cdef void _know_ast() except *:
    global _Labels, _PUpper, _PIndex, _IndexExpr, _Ref, _ChoiceItem, _Int, _LocalDef, _ProcessDef
    global _ENDINGS
    from fsmlang.syntax import ast as A

    _PUpper, _PIndex, _IndexExpr, _Ref, _ChoiceItem = A.PUpper, A.PIndex, A.IndexExpr, A.Ref, A.ChoiceItem
    _Int, _LocalDef, _ProcessDef = A.Int, A.LocalDef, A.ProcessDef
    _ENDINGS = {"STOP": A.Stop, "END": A.End, "ERROR": A.Error}
    _Labels = A.Labels


cdef object _as_process(object x, str path):
    """build.AstBuilder._as_process(x) where x is one of the driver's values, for its usual cases
    (a process token, a process reference, a term); None where the method must decide (its errors)."""
    cdef tuple parts
    cdef Py_ssize_t i
    if type(x) is Token:
        cls = _ENDINGS.get((<Token>x).type)
        return None if cls is None else _new_from(<type>cls, (_between(x, x, path),))
    if type(x) is _Labels:
        parts = x.parts
        if len(parts) == 0 or type(parts[0]) is not _PUpper:
            return None
        indices = []
        for i in range(1, len(parts)):
            p = parts[i]
            if type(p) is not _PIndex:
                return None
            index = p.index
            if type(index) is not _IndexExpr:
                return None
            indices.append(index.expr)
        return _new_from(_Ref, (parts[0].name, _atomic(tuple(indices)), None, x.span))
    if isinstance(x, (str, _Labels)):
        return None
    return x


cdef class RuleMaker:
    """build.AstBuilder's method of a RULE_MAKERS rule in C for the usual shape of its children
    (the driver's tokens among them); the method itself (`method`) for any other, which makes what
    it makes or raises its error."""

    def __call__(self, list c):
        return self.make(c)

    cdef object make(self, list c):
        cdef Py_ssize_t i, n = len(c)
        if self.rule == E_INT:  # a literal of at most 9 digits (a larger one is the method's)
            x = c[0] if n == 1 else None
            if type(x) is Token and len((<Token>x).value) <= 9:
                return _new_from(_Int, (int((<Token>x).value), _span_of(c, self.path)))
            return self.method(c)
        if self.rule == LOCAL_DEF:  # (name, accept, indices, body)
            if n == 4 and type(c[0]) is Token:
                body = _as_process(c[3], self.path)
                if body is not None:
                    return _new_from(_LocalDef, ((<Token>c[0]).value, _atomic(tuple(c[2] or ())), body,
                                                 _span_of(c, self.path), bool(c[1])))
            return self.method(c)
        if self.rule == PROCESS_DEF:
            return self._process_def(c)
        if self.rule == PREFIX:  # (actions..., process): ((actions...), the process)
            if n == 0:
                return self.method(c)
            for i in range(n - 1):
                if type(c[i]) is not _Labels:
                    return self.method(c)
            last = _as_process(c[n - 1], self.path)
            if last is None:
                return self.method(c)
            return (_atomic(tuple(c[:n - 1])), last)
        if n == 2:  # (guard, (actions, process)): a ChoiceItem
            then = c[1]
            if type(then) is tuple and len(<tuple>then) == 2:
                return _new_from(_ChoiceItem, (c[0], (<tuple>then)[0], (<tuple>then)[1],
                                               _span_of(c, self.path)))
        return self.method(c)


    cdef object _process_def(self, list c):
        """AstBuilder.process_def: modifier words, then (name, params, accept, body, local
        definitions..., suffix (alphabet, relabelling, hiding))."""
        mods, rest = [], []
        for x in c:
            (mods if type(x) is str else rest).append(x)
        name = rest[0] if len(rest) >= 4 else None
        body = _as_process(rest[3], self.path) if type(name) is Token else None
        if body is None:
            return self.method(c)
        locals_, suffix = [], None
        for x in rest[4:]:
            if isinstance(x, _LocalDef):
                locals_.append(x)
            elif suffix is None and isinstance(x, tuple):
                suffix = x
        if suffix is None or len(suffix) != 3:
            return self.method(c)
        return _new_from(_ProcessDef, ((<Token>name).value, rest[1] or (), body, _atomic(tuple(locals_)),
                                       suffix[0], suffix[1], suffix[2], _atomic(frozenset(mods)),
                                       _span_of(c, self.path), _between(name, name, self.path),
                                       bool(rest[2])))


def rule_maker(str name, method, str path):
    """The RuleMaker of rule `name` (`method`: the builder's method of it), None for a rule not in
    RULE_MAKERS."""
    if name not in RULE_MAKERS:
        return None
    if _Labels is None:
        _know_ast()
    cdef RuleMaker made = RuleMaker.__new__(RuleMaker)
    made.rule = RULE_MAKERS.index(name)
    made.method, made.path = method, path
    return made
