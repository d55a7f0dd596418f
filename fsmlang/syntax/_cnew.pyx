# cython: language_level=3
"""Records made without their Python __init__: the fields set in order, as that __init__ sets them.

A record's generated __init__ (fsmlang/records.py) sets each field with object.__setattr__; this
does the same from C (the object's class, field order, defaults and default factories included),
for the parser's half a million AST nodes and spans. build.py falls back to calling the class.
A slotted record (`@record(slots=True)`: the AST and Span) has its fields stored straight into its
slots, found at the offsets its slot descriptors give; any other record through its attributes.

The records made here are left out of the cycle collector's lists, as CPython leaves out a tuple of
atoms: an AST node is frozen and holds only strings, numbers, tuples and other such records, so it
can be in no reference cycle (a cycle needs a mutable link), and reference counting frees it. Kept
in, the first collections after a large parse visited its million objects (0.2-0.4 s).
"""

from cpython.object cimport PyObject_GenericSetAttr
from cpython.ref cimport PyObject, Py_INCREF


cdef extern from "Python.h":
    void PyObject_GC_UnTrack(object op)
    object PyType_GenericAlloc(type t, Py_ssize_t n)
    ctypedef struct PyMemberDef:
        int type
        Py_ssize_t offset
    ctypedef struct PyMemberDescrObject:
        PyMemberDef *d_member
    int T_OBJECT_EX

from dataclasses import MISSING
from types import MemberDescriptorType

cdef dict _PLANS = {}
cdef object _FACTORY = object()


cdef tuple _plan(type cls):
    """(field names, defaults, slot offsets or None): a default is the value, _FACTORY paired with a
    factory, or MISSING; the offsets where every field is an object slot of the class itself."""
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
        slot = cls.__dict__.get(name)
        if (type(slot) is not MemberDescriptorType or slot.__objclass__ is not cls
                or (<PyMemberDescrObject*>slot).d_member.type != T_OBJECT_EX):
            offsets = None
            break
        offsets.append((<PyMemberDescrObject*>slot).d_member.offset)
    plan = (tuple(names), tuple(defaults), None if offsets is None else tuple(offsets))
    _PLANS[cls] = plan
    return plan


cdef inline void _store(object obj, Py_ssize_t offset, object value):
    """Set the empty object slot at `offset` of `obj` (a new reference to `value`)."""
    Py_INCREF(value)
    (<PyObject**>((<char*><PyObject*>obj) + offset))[0] = <PyObject*>value


def new(type cls, *args):
    """`cls(*args)` for a record class `cls`, its fields set directly."""
    plan = _PLANS.get(cls)
    if plan is None:
        plan = _plan(cls)
    cdef tuple names = (<tuple>plan)[0]
    cdef tuple defaults = (<tuple>plan)[1]
    offsets = (<tuple>plan)[2]
    cdef Py_ssize_t i, n = len(args), size = len(names)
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
        if offsets is None:
            PyObject_GenericSetAttr(obj, names[i], value)
        else:
            _store(obj, <Py_ssize_t>(<tuple>offsets)[i], value)
    PyObject_GC_UnTrack(obj)
    return obj


cdef dict _TOKEN_OFFSETS = {}
TOKEN_FIELDS = ("type", "start_pos", "end_pos", "line", "column", "end_line", "end_column")


cdef tuple _token_offsets(type cls):
    """The offsets of the slots TOKEN_FIELDS of `cls` (a str subclass with those slots), in order."""
    offsets = []
    for name in TOKEN_FIELDS:
        slot = cls.__dict__[name]
        if type(slot) is not MemberDescriptorType or slot.__objclass__ is not cls:
            raise TypeError(f"{cls.__name__}.{name} is not a slot of the class")
        offsets.append((<PyMemberDescrObject*>slot).d_member.offset)
    found = _TOKEN_OFFSETS[cls] = tuple(offsets)
    return found


def token(type cls, str value, kind, start_pos, end_pos, line, column, end_line, end_column):
    """`cls(value)` (a str subclass with the slots TOKEN_FIELDS) with those slots set, in that order."""
    offsets = _TOKEN_OFFSETS.get(cls)
    if offsets is None:
        offsets = _token_offsets(cls)
    cdef tuple at = <tuple>offsets
    obj = cls(value)  # every slot empty (NULL)
    _store(obj, <Py_ssize_t>at[0], kind)
    _store(obj, <Py_ssize_t>at[1], start_pos)
    _store(obj, <Py_ssize_t>at[2], end_pos)
    _store(obj, <Py_ssize_t>at[3], line)
    _store(obj, <Py_ssize_t>at[4], column)
    _store(obj, <Py_ssize_t>at[5], end_line)
    _store(obj, <Py_ssize_t>at[6], end_column)
    return obj


cdef type _SPAN = None
cdef tuple _SPAN_AT = None


def span_between(first, last, str path):
    """Span(first.line, first.column, last.end_line, last.end_column, path), stored into its slots."""
    global _SPAN, _SPAN_AT
    if _SPAN is None:
        from fsmlang.diagnostics import Span

        plan = _PLANS.get(Span)
        if plan is None:
            plan = _plan(Span)
        if (<tuple>plan)[2] is None:  # not slotted: through its attributes
            return new(Span, first.line, first.column, last.end_line, last.end_column, path)
        _SPAN, _SPAN_AT = Span, (<tuple>plan)[2]
    obj = PyType_GenericAlloc(_SPAN, 0)  # every slot empty (NULL)
    _copy_place(obj, 0, first, 3, "line")
    _copy_place(obj, 1, first, 4, "column")
    _copy_place(obj, 2, last, 5, "end_line")
    _copy_place(obj, 3, last, 6, "end_column")
    _store(obj, <Py_ssize_t>_SPAN_AT[4], path)
    PyObject_GC_UnTrack(obj)
    return obj


cdef inline void _copy_place(object span, int field, object x, int in_token, str name) except *:
    """Store field `name` of `x` into the new Span's field number `field`: read from x's slot
    when x is a Span (the same field) or a token made by `token` (TOKEN_FIELDS' number
    `in_token`), else as its attribute."""
    cls = type(x)
    if cls is _SPAN:
        value = _slot(x, _SPAN_AT[field])
    else:
        at = _TOKEN_OFFSETS.get(cls)
        value = getattr(x, name) if at is None else _slot(x, (<tuple>at)[in_token])
    _store(span, <Py_ssize_t>_SPAN_AT[field], value)


cdef inline object _slot(object obj, object offset):
    """The value in the object slot at `offset` of `obj`; AttributeError where it is empty."""
    cdef PyObject* value = (<PyObject**>((<char*><PyObject*>obj) + <Py_ssize_t>offset))[0]
    if value == NULL:
        raise AttributeError("an empty slot")
    return <object>value
