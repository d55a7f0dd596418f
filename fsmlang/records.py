"""Frozen dataclasses defined in bulk: the methods of a module's classes made at once.

`dataclasses.dataclass(frozen=True)` compiles six small functions per class, one exec each; the AST's
sixty classes spent most of the module's import doing that on every start of the CLI. A module
decorates its classes `@record` (or `@record(eq=False)`, `@record(order=True)`) and then calls
`seal(__name__)`, which gives them the methods `dataclass(frozen=True)` writes: the constructors
compiled together from one source, the other methods closures over the field names. The result
behaves as the dataclass does (tests/test_records.py compares every record of the package with its
dataclass twin): the same `__init__` (signature, defaults, default factories, `__post_init__`),
`__repr__`, `__eq__`, `__hash__`, orderings, frozen `__setattr__`/`__delattr__`, `__match_args__`
and `__dataclass_fields__`, so `dataclasses.fields`, `replace` and `is_dataclass` work unchanged, and
type checkers read them as dataclasses (PEP 681). `@record(slots=True)` is `dataclass(frozen=True,
slots=True)`: the class is made again with `__slots__` (no instance dict, so a record is smaller and
made and freed faster; the parser makes half a million AST nodes and spans of one large spec).
What the package does not use is refused with TypeError at import rather than done differently:
base classes, `ClassVar`, `InitVar`, keyword-only or `init=False` fields, own methods of those names.
A record used before its module's seal() has no constructor (TypeError), so a forgotten seal cannot
pass unnoticed.
"""
from __future__ import annotations

import copy
import dataclasses
import operator
import reprlib
from collections.abc import Callable
from dataclasses import MISSING, Field, FrozenInstanceError
from typing import TYPE_CHECKING, TypeVar, overload

if TYPE_CHECKING:  # type checkers read records as the dataclasses they are (PEP 681)
    from typing_extensions import dataclass_transform
else:
    def dataclass_transform(**_options):
        return lambda f: f

_T = TypeVar("_T")


@dataclasses.dataclass(frozen=True)
class _Probe:
    """A real frozen dataclass: the source of the parameter record and field marker copied below."""

    x: int


_PARAMS = _Probe.__dataclass_params__  # type: ignore[attr-defined]


def _params(eq: bool, order: bool) -> object:
    """The parameter record dataclass(frozen=True, eq=eq, order=order) keeps on its class."""
    if (eq, order) == (True, False):
        return _PARAMS
    params = copy.copy(_PARAMS)
    params.eq, params.order = eq, order  # type: ignore[attr-defined]
    return params

_FIELD_MARK = dataclasses.fields(_Probe)[0]._field_type  # type: ignore[attr-defined]
# Methods dataclasses writes once for every class (Python 3.13's `__replace__`), shared as they are.
_SHARED = {name: vars(_Probe)[name] for name in ("__replace__",) if name in vars(_Probe)}
_UNSUPPORTED = ("ClassVar", "InitVar", "KW_ONLY")


class _Factory:
    """The default of a field made by a factory, shown in signatures as dataclasses shows it."""

    def __repr__(self) -> str:
        return "<factory>"


_FACTORY = _Factory()


# Classes decorated but not yet sealed, by module; each entry (class, eq, order, its fields when
# read before the class was made again with slots, else None).
_PENDING: dict[str, list[tuple[type, bool, bool, list[Field] | None]]] = {}


@overload
@dataclass_transform(frozen_default=True)
def record(cls: type[_T], /) -> type[_T]: ...


@overload
@dataclass_transform(frozen_default=True)
def record(*, eq: bool = True, order: bool = False,
           slots: bool = False) -> Callable[[type[_T]], type[_T]]: ...


def record(cls=None, /, *, eq=True, order=False, slots=False):
    """`@record` is `@dataclass(frozen=True)`; `@record(eq=False)`, `@record(order=True)` and
    `@record(slots=True)` as dataclass's. The class gets its methods when its module calls
    `seal(__name__)`."""
    if order and not eq:
        raise ValueError("eq must be true if order is true")

    def collect(c: type) -> type:
        if c.__bases__ != (object,):
            raise TypeError(f"{c.__name__}: a record has no base class")
        fields = None
        if slots:  # the defaults are read off the class before its slots replace them
            fields = _fields(c)
            c = _with_slots(c, fields)
        _PENDING.setdefault(c.__module__, []).append((c, eq, order, fields))
        return c

    return collect if cls is None else collect(cls)


def _with_slots(cls: type, fields: list[Field]) -> type:
    """`cls` made again with a slot per field and no instance dict, as dataclass(slots=True) does."""
    names = tuple(f.name for f in fields)
    namespace = {k: v for k, v in cls.__dict__.items()
                 if k not in names and k not in ("__dict__", "__weakref__")}
    namespace["__slots__"] = names
    made = type(cls)(cls.__name__, cls.__bases__, namespace)
    made.__qualname__ = cls.__qualname__
    return made


def _getstate(self) -> list:
    """A slotted record's state for pickle and copy: its field values in order (as dataclasses')."""
    return [getattr(self, name) for name in self.__dataclass_fields__]


def _setstate(self, state: list) -> None:
    """Restore `_getstate`'s state into a new slotted record (frozen: set as __init__ sets)."""
    for name, value in zip(self.__dataclass_fields__, state):
        object.__setattr__(self, name, value)


def seal(module: str) -> None:
    """Give the records of `module` collected so far their dataclass methods, the constructors
    compiled as one source."""
    pending = _PENDING.pop(module, [])
    lines: list[str] = []
    namespace: dict[str, object] = {"__object_setattr": object.__setattr__, "__factory": _FACTORY}
    plans = [(i, cls, fields or _fields(cls), eq, order)
             for i, (cls, eq, order, fields) in enumerate(pending)]
    for i, cls, fields, _, _ in plans:
        lines += _init_source(i, fields, namespace, hasattr(cls, "__post_init__"))
    exec("\n".join(lines), namespace)  # noqa: S102 - our own generated source, as dataclasses does
    for i, cls, fields, eq, order in plans:
        _install(cls, fields, namespace[f"__init__{i}"], eq, order)


def _fields(cls: type) -> list[Field]:
    """The dataclass fields of `cls`, from its annotations and class attributes, in order."""
    out: list[Field] = []
    for name, annotation in cls.__dict__.get("__annotations__", {}).items():
        if any(word in str(annotation) for word in _UNSUPPORTED):
            raise TypeError(f"{cls.__name__}.{name}: records support plain fields only")
        default = cls.__dict__.get(name, MISSING)
        f = default if isinstance(default, Field) else dataclasses.field(default=default)
        if f.kw_only is True or not f.init:
            raise TypeError(f"{cls.__name__}.{name}: records take positional fields in __init__ only")
        if f.default is not MISSING and f.default.__class__.__hash__ is None:
            raise ValueError(f"mutable default {type(f.default)} for field {name} is not allowed: "
                             "use default_factory")
        f.name, f.type, f.kw_only = name, annotation, False
        f._field_type = _FIELD_MARK  # type: ignore[attr-defined]
        out.append(f)
    seen_default = False
    for f in out:  # as dataclasses: no field without a default after one with a default
        has_default = f.default is not MISSING or f.default_factory is not MISSING
        if not has_default and seen_default:
            raise TypeError(f"non-default argument {f.name!r} follows default argument")
        seen_default = seen_default or has_default
    return out


def _init_source(i: int, fields: list[Field], namespace: dict[str, object], post_init: bool) -> list[str]:
    """`__init__` of record `i`, written as dataclasses writes it (its defaults put in `namespace`).

    Only the constructor is compiled (it is the one hot method, and it must keep its signature);
    the others are closures over the field names, compiling nothing."""
    params = ["self"]
    body = []
    for f in fields:
        value = f.name
        if f.default_factory is not MISSING:  # called when the argument is left out
            namespace[f"__make{i}_{f.name}"] = f.default_factory
            params.append(f"{f.name}=__factory")
            value = f"__make{i}_{f.name}() if {f.name} is __factory else {f.name}"
        elif f.default is MISSING:
            params.append(f.name)
        else:
            namespace[f"__dflt{i}_{f.name}"] = f.default
            params.append(f"{f.name}=__dflt{i}_{f.name}")
        body.append(f"    __object_setattr(self, {f.name!r}, {value})")
    if post_init:
        body.append("    self.__post_init__()")
    return [f"def __init__{i}({', '.join(params)}):", *(body or ["    pass"])]


def _key(names: tuple[str, ...]) -> Callable[[object], tuple]:
    """The tuple of the named attributes of an object (what dataclasses' methods compare and hash)."""
    if len(names) >= 2:
        return operator.attrgetter(*names)  # a tuple, in order
    if names:
        one = operator.attrgetter(names[0])
        return lambda obj: (one(obj),)
    return lambda obj: ()


def _methods(cls: type, fields: list[Field], eq: bool, order: bool) -> dict[str, Callable]:
    """`__repr__`, `__eq__`, `__hash__` (with eq), the four orderings (with order), `__setattr__`
    and `__delattr__` as dataclass(frozen=True) writes them: the same results, messages, exceptions."""
    shown = tuple(f.name for f in fields if f.repr)
    compared = _key(tuple(f.name for f in fields if f.compare))
    hashed = _key(tuple(f.name for f in fields if (f.compare if f.hash is None else f.hash)))
    names = tuple(f.name for f in fields)

    def __repr__(self) -> str:
        return (self.__class__.__qualname__ + "("
                + ", ".join(f"{n}={getattr(self, n)!r}" for n in shown) + ")")

    def __eq__(self, other: object):
        if other.__class__ is self.__class__:
            return compared(self) == compared(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(hashed(self))

    def __setattr__(self, name: str, value: object) -> None:
        if type(self) is cls or name in names:
            raise FrozenInstanceError(f"cannot assign to field {name!r}")
        super(cls, self).__setattr__(name, value)

    def __delattr__(self, name: str) -> None:
        if type(self) is cls or name in names:
            raise FrozenInstanceError(f"cannot delete field {name!r}")
        super(cls, self).__delattr__(name)

    out = {"__repr__": reprlib.recursive_repr()(__repr__), "__setattr__": __setattr__,
           "__delattr__": __delattr__}
    if eq:  # frozen and eq: hashed by the compared fields (with eq=False, object's identity hash)
        out.update({"__eq__": __eq__, "__hash__": __hash__})
    if order:
        out.update({name: _ordering(compared, op) for name, op in _ORDERINGS.items()})
    return out


_ORDERINGS = {"__lt__": operator.lt, "__le__": operator.le, "__gt__": operator.gt, "__ge__": operator.ge}


def _ordering(key: Callable[[object], tuple], op: Callable[[object, object], bool]) -> Callable:
    """One ordering method: the compared fields' tuples by `op`, between instances of one class."""

    def compare(self, other: object):
        if other.__class__ is self.__class__:
            return op(key(self), key(other))
        return NotImplemented

    return compare


def _install(cls: type, fields: list[Field], init: Callable, eq: bool, order: bool) -> None:
    """Attach the methods and the dataclass bookkeeping to `cls`, as dataclasses does."""
    for f in fields:  # a field's class attribute is its default, or absent
        if isinstance(cls.__dict__.get(f.name), Field):
            if f.default is MISSING:
                delattr(cls, f.name)
            else:
                setattr(cls, f.name, f.default)
    init.__annotations__ = {**{f.name: f.type for f in fields}, "return": None}
    for name, fn in {"__init__": init, **_methods(cls, fields, eq, order)}.items():
        if name in cls.__dict__:
            raise TypeError(f"{cls.__name__} defines {name}: a record writes its own")
        fn.__name__, fn.__module__ = name, cls.__module__
        fn.__qualname__ = f"{cls.__qualname__}.{name}"
        setattr(cls, name, fn)
    for name, fn in _SHARED.items():  # the very function dataclasses gives every class
        if name not in cls.__dict__:
            setattr(cls, name, fn)
    cls.__dataclass_fields__ = {f.name: f for f in fields}  # type: ignore[attr-defined]
    cls.__dataclass_params__ = _params(eq, order)  # type: ignore[attr-defined]
    cls.__match_args__ = tuple(f.name for f in fields)  # type: ignore[attr-defined]
    if "__slots__" in cls.__dict__:  # frozen and slotted: pickled by state, as dataclasses does
        cls.__getstate__, cls.__setstate__ = _getstate, _setstate  # type: ignore[attr-defined]
