# cython: language_level=3
"""Records made without their Python __init__: the fields set in order, as that __init__ sets them.

A record's generated __init__ (fsmlang/records.py) sets each field with object.__setattr__; this
does the same from C (the object's class, field order, defaults and default factories included),
for the parser's half a million AST nodes and spans. build.py falls back to calling the class.

The records made here are left out of the cycle collector's lists, as CPython leaves out a tuple of
atoms: an AST node is frozen and holds only strings, numbers, tuples and other such records, so it
can be in no reference cycle (a cycle needs a mutable link), and reference counting frees it. Kept
in, the first collections after a large parse visited its million objects (0.2-0.4 s).
"""

from cpython.object cimport PyObject_GenericSetAttr


cdef extern from "Python.h":
    void PyObject_GC_UnTrack(object op)

from dataclasses import MISSING

cdef dict _PLANS = {}
cdef object _FACTORY = object()


cdef tuple _plan(type cls):
    """(field names, defaults): a default is the value, _FACTORY paired with a factory, or MISSING."""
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
    plan = (tuple(names), tuple(defaults))
    _PLANS[cls] = plan
    return plan


def new(type cls, *args):
    """`cls(*args)` for a record class `cls`, its fields set directly."""
    plan = _PLANS.get(cls)
    if plan is None:
        plan = _plan(cls)
    cdef tuple names = (<tuple>plan)[0]
    cdef tuple defaults = (<tuple>plan)[1]
    cdef Py_ssize_t i, n = len(args), size = len(names)
    if n > size:
        return cls(*args)  # the class's own error
    obj = cls.__new__(cls)
    for i in range(size):
        if i < n:
            value = args[i]
        else:
            value = defaults[i]
            if value is MISSING:
                return cls(*args)  # the class's own error
            if type(value) is tuple and len(<tuple>value) == 2 and (<tuple>value)[0] is _FACTORY:
                value = (<tuple>value)[1]()
        PyObject_GenericSetAttr(obj, names[i], value)
    PyObject_GC_UnTrack(obj)
    return obj
