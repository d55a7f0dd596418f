"""The package's records behave exactly as the frozen dataclasses they replace (fsmlang.records).

Each record (a class decorated `@record` in a module of fsmlang) is compared with its twin: the same
module source executed with `@dataclass(frozen=True, ...)` in place of `@record(...)`. Constructors,
signatures, fields, equality, hashing, repr, immutability, `replace` and `__match_args__` must agree.
"""

import copy
import dataclasses
import importlib
import inspect
import operator
import pathlib
import pickle
import re
import types

import pytest

import fsmlang
from fsmlang import records
from fsmlang.diagnostics import Span
from fsmlang.syntax import nodes as ast

PACKAGE = pathlib.Path(fsmlang.__file__).parent
DECORATED = re.compile(r"^@record(?:\((.*)\))?\nclass (\w+)", re.M)  # options, class name
MODULES = sorted("fsmlang." + ".".join(p.relative_to(PACKAGE).with_suffix("").parts)
                 for p in PACKAGE.rglob("*.py") if DECORATED.search(p.read_text()))


def _twin_module(name: str) -> types.ModuleType:
    """Module `name` as `dataclasses.dataclass(frozen=True)` would define its records."""
    source = pathlib.Path(importlib.import_module(name).__file__).read_text()
    assert source.count("\nseal(__name__)") >= 1
    text = DECORATED.sub(lambda m: "@__import__('dataclasses').dataclass(frozen=True"
                         + (f", {m.group(1)}" if m.group(1) else "") + f")\nclass {m.group(2)}",
                         source).replace("\nseal(__name__)", "\npass")
    mod = types.ModuleType(name, "twin")
    mod.__package__ = name.rpartition(".")[0]
    exec(compile(text, f"{name}_twin.py", "exec"), mod.__dict__)
    return mod


TWINS = {name: _twin_module(name) for name in MODULES}
RECORDS = [(m, n) for m in MODULES
           for n in (c for _, c in DECORATED.findall(pathlib.Path(importlib.import_module(m).__file__)
                                                     .read_text()))]
PLACE = Span(3, 4, 3, 9, "x.fsp")


def _class_attribute(cls: type, name: str):
    """What `cls` holds under a field's name: its default, or its slot (as its kind and name)."""
    value = vars(cls).get(name)
    if isinstance(value, types.MemberDescriptorType):
        return ("slot", value.__name__, value.__objclass__.__qualname__)
    return value
# Arguments a record checks in __post_init__ (both variants must construct).
SPECIAL = {"Diagnostic": lambda v: {"message": f"message {v}", "hint": f"hint {v}"},
           "Finding": lambda v: {"message": f"message {v}"},
           "Fluent": lambda v: {"initiating": frozenset({f"a{v}"}), "terminating": frozenset({"b"})},
           "LTS": lambda v: {"state_names": (f"S{v}", "T"), "actions": ("tau", f"a{v}"),
                             "transitions": ((0, 1, 1), (1, 1, v)), "end_states": frozenset({v})}}


def _values(cls, variant: int) -> dict:
    """Arguments for every field of `cls` (two variants differ in every compared field)."""
    out = {}
    for f in dataclasses.fields(cls):
        if f.name in ("span", "name_span"):
            out[f.name] = PLACE if variant else Span.unknown()
        elif f.name == "path":
            out[f.name] = f"p{variant}.fsp"
        elif f.default is not dataclasses.MISSING and isinstance(f.default, bool):
            out[f.name] = bool(variant)
        else:
            out[f.name] = (f"{f.name}{variant}", variant)
    return {**out, **SPECIAL.get(cls.__name__, lambda v: {})(variant)}


def _outcome(fn, *args, **kwargs):
    """What calling fn gives: its value's repr, or the exception it raises (type and message)."""
    try:
        return ("value", repr(fn(*args, **kwargs)))
    except Exception as e:  # noqa: BLE001 - the exception is the outcome compared
        return ("raises", type(e), str(e))


def test_the_records_found_include_the_ast_and_the_findings():
    names = {n for m, n in RECORDS}
    assert len([m for m, n in RECORDS if m == "fsmlang.syntax.nodes"]) >= 60
    assert {"Finding", "Diagnostic", "Fluent", "Policy", "Scope", "Span", "LTS"} <= names


@pytest.mark.parametrize(("module", "name"), RECORDS)
def test_a_record_matches_its_dataclass_twin(module, name):
    mine, twin = getattr(importlib.import_module(module), name), getattr(TWINS[module], name)
    describe = ("name", "type", "default", "default_factory", "init", "repr", "hash", "compare",
                "metadata", "kw_only", "_field_type")
    assert [[getattr(f, k) for k in describe] for f in dataclasses.fields(mine)] == \
        [[getattr(f, k) for k in describe] for f in dataclasses.fields(twin)]
    assert str(inspect.signature(mine)) == str(inspect.signature(twin))
    assert mine.__init__.__annotations__ == twin.__init__.__annotations__
    assert mine.__match_args__ == twin.__match_args__
    assert mine.__dataclass_params__.__repr__() == twin.__dataclass_params__.__repr__()
    for method in ("__init__", "__repr__", "__eq__", "__hash__", "__setattr__", "__delattr__",
                   "__lt__", "__le__", "__gt__", "__ge__"):
        assert (method in vars(mine)) == (method in vars(twin))
        if method in vars(twin):
            assert getattr(mine, method).__qualname__ == getattr(twin, method).__qualname__
            assert getattr(mine, method).__module__ == getattr(twin, method).__module__
    caches = {"__dict__", "__weakref__", "__slotnames__"}  # the last: copyreg's, once copied
    dunders = {n for n in vars(twin) if n.startswith("__")} - caches
    assert {n for n in vars(mine) if n.startswith("__")} - caches == dunders
    assert mine.__doc__ == twin.__doc__
    for f in dataclasses.fields(twin):  # class attributes: the default, the slot, or none
        assert (f.name in vars(mine), _class_attribute(mine, f.name)) == \
            (f.name in vars(twin), _class_attribute(twin, f.name))
    a, b = _values(mine, 0), _values(mine, 1)
    xa, xb, ya, yb = mine(**a), mine(**b), twin(**a), twin(**b)
    assert repr(xa) == repr(ya) and repr(xb) == repr(yb)
    if twin.__hash__ is object.__hash__:  # eq=False: identity, as object's
        assert mine.__hash__ is object.__hash__
    else:
        assert _outcome(lambda: hash(xa)) == _outcome(lambda: hash(ya))
        assert _outcome(lambda: hash(xb)) == _outcome(lambda: hash(yb))
    assert (xa == xb) == (ya == yb)
    assert (xa == mine(**a)) == (ya == twin(**a)) and xa != ya  # a dataclass equals its class only
    assert _outcome(xa.__eq__, ya) == _outcome(ya.__eq__, xa)
    for op in (operator.lt, operator.le, operator.gt, operator.ge):
        assert _outcome(op, xa, xb) == _outcome(op, ya, yb)
        assert _outcome(op, xa, ya) == _outcome(op, ya, xa)
    places = {k: PLACE for k in a if k in ("span", "name_span", "path")}
    assert (xa == dataclasses.replace(xa, **places)) == (ya == dataclasses.replace(ya, **places))
    assert repr(dataclasses.replace(xa, **b)) == repr(yb)
    assert dataclasses.astuple(xa) == dataclasses.astuple(ya)
    assert hasattr(xa, "__dict__") == hasattr(ya, "__dict__")  # slots as the twin's
    for clone in (copy.copy, copy.deepcopy):
        assert _outcome(lambda c=clone: repr(c(xa))) == _outcome(lambda c=clone: repr(c(ya)))
    assert repr(pickle.loads(pickle.dumps(xa))) == repr(xa)  # (the twin's module cannot be imported)
    positional = [a[f.name] for f in dataclasses.fields(mine)]
    assert repr(mine(*positional)) == repr(xa) and (mine(*positional) == xa) == (twin(*positional) == ya)
    defaults = {f.name for f in dataclasses.fields(twin)
                if f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING}
    required = {k: v for k, v in a.items() if k not in defaults}
    assert _outcome(lambda: repr(mine(**required))) == _outcome(lambda: repr(twin(**required)))
    for field_name in a:
        with pytest.raises(dataclasses.FrozenInstanceError, match=f"cannot assign to field '{field_name}'"):
            setattr(xa, field_name, 1)
        with pytest.raises(dataclasses.FrozenInstanceError, match=f"cannot delete field '{field_name}'"):
            delattr(xa, field_name)
    with pytest.raises(dataclasses.FrozenInstanceError, match="cannot assign to field 'other'"):
        xa.other = 1
    bad_calls = [((), {}), ((*positional, 1, 2), {}), ((), {**a, "not_a_field": 1})]
    for args, kwargs in bad_calls:
        assert _outcome(mine, *args, **kwargs) == _outcome(twin, *args, **kwargs)
    if SPECIAL.get(name) is None and "__post_init__" in vars(mine):
        pytest.fail(f"{name} checks its arguments: give it valid ones in SPECIAL")


def test_post_init_still_checks_the_arguments():
    from fsmlang.model.formulas import Fluent

    twin = TWINS["fsmlang.model.formulas"].Fluent
    both = (frozenset({"a", "b"}), frozenset({"b"}))
    assert _outcome(Fluent, "F", *both) == _outcome(twin, "F", *both)
    assert _outcome(Fluent, "F", *both)[1] is ValueError


def test_match_statements_see_the_same_fields():
    node = ast.Binary("+", ast.Int(1), ast.Var("i", PLACE))
    match node:
        case ast.Binary("+", ast.Int(v), ast.Var(name=n)):
            assert (v, n) == (1, "i")
        case _:
            pytest.fail("a record's __match_args__ did not match")


def _sealed(cls):
    """`cls` made a record and sealed (it is defined in this module)."""
    records.record(cls)
    try:
        records.seal(__name__)
    finally:
        records._PENDING.pop(__name__, None)
    return cls


def test_records_refuse_what_they_do_not_reproduce():
    class Based(ast.Int):
        pass

    with pytest.raises(TypeError, match="no base class"):
        records.record(Based)
    with pytest.raises(ValueError, match="eq must be true if order is true"):
        records.record(eq=False, order=True)

    class Mutable:
        __annotations__ = {"items": "list"}
        items = []  # noqa: RUF012 - the mistake under test

    with pytest.raises(ValueError, match="mutable default"):
        _sealed(Mutable)

    class Order:
        __annotations__ = {"a": "int", "b": "int"}
        a = 1

    with pytest.raises(TypeError, match="non-default argument 'b' follows default argument"):
        _sealed(Order)

    class Own:
        __annotations__ = {"a": "int"}

        def __repr__(self):
            return "own"

    with pytest.raises(TypeError, match="defines __repr__"):
        _sealed(Own)


def test_a_record_before_its_seal_has_no_constructor():
    class Early:
        __annotations__ = {"a": "int"}

    records.record(Early)
    try:
        with pytest.raises(TypeError):
            Early(1)
    finally:
        records._PENDING.pop(__name__, None)
    assert _sealed(Early)(1) == Early(1)
