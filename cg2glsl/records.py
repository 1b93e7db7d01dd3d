"""`dataclass` and `field` for cg2glsl's own classes, without the stdlib's start-up cost.

`dataclasses` imports `inspect` (~10 ms) and generates each class's methods
with several `exec` calls and an `inspect.signature` (~0.5 ms a class); the
AST, type and diagnostic classes on the `translate` path made that ~30 ms of
every cold start. This decorator keeps the same spelling and the behaviour
the code base relies on (tests/unit/test_records.py holds it to the stdlib's):

- `__init__` with the fields in order (base-class fields first), defaults and
  `field(default_factory=...)`, `__post_init__` when defined;
- `__repr__` like the stdlib's (recursion-safe), `__eq__` over the fields for
  instances of the same class (`eq=False`: identity), `__match_args__`;
- `__hash__`: None for mutable eq classes, a hash of the fields for
  `frozen=True`, untouched with `eq=False` or an explicit `__hash__`;
- `frozen=True`: assignment raises `FrozenInstanceError` (an AttributeError);
- `slots=True`: the class is rebuilt with `__slots__` for its own fields.

Methods a class defines itself are kept. Only `__init__` is generated code
(compiled once per shape and cached, see `_template`); repr, eq and hash are closures that read the class's
fields through an `operator.attrgetter`. `fields(obj)` and `is_record(obj)` stand in for
`dataclasses.fields` / `is_dataclass` (they return field names).
"""
from __future__ import annotations

import marshal
import os
from _thread import allocate_lock, get_ident
from operator import attrgetter
from types import FunctionType

__all__ = ["dataclass", "field", "fields", "is_record", "FrozenInstanceError"]

_MISSING = object()
_FIELDS = "__record_fields__"      # tuple of field names, in __init__ order


class FrozenInstanceError(AttributeError):
    """Assignment to a field of a frozen record."""


class Field:
    __slots__ = ("default", "default_factory")

    def __init__(self, default, default_factory):
        self.default = default
        self.default_factory = default_factory


def field(*, default=_MISSING, default_factory=_MISSING) -> Field:
    """A field's default, or a factory called for each new instance (`default_factory=list`)."""
    if default is not _MISSING and default_factory is not _MISSING:
        raise ValueError("cannot specify both default and default_factory")
    return Field(default, default_factory)


def fields(obj) -> tuple[str, ...]:
    """Field names of a record class or instance, in order."""
    return getattr(obj, _FIELDS)


def is_record(obj) -> bool:
    return hasattr(type(obj) if not isinstance(obj, type) else obj, _FIELDS)


# ---- shared methods -------------------------------------------------------

_repr_running = set()
_repr_lock = allocate_lock()


def _repr(self):
    key = (id(self), get_ident())
    with _repr_lock:
        if key in _repr_running:
            return "..."
        _repr_running.add(key)
    try:
        cls = type(self)
        parts = ", ".join(f"{n}={getattr(self, n)!r}" for n in getattr(cls, _FIELDS))
        return f"{cls.__qualname__}({parts})"
    finally:
        with _repr_lock:
            _repr_running.discard(key)


def _methods(names):
    """__eq__ and __hash__ over the fields `names` (attrgetter: no code generated, C speed)."""
    if not names:
        def values(self):
            return ()
    elif len(names) == 1:
        one = attrgetter(names[0])

        def values(self):
            return (one(self),)
    else:
        values = attrgetter(*names)

    def __eq__(self, other):
        if other is self:
            return True           # what the tuples' comparison gives (it compares items by identity first)
        if other.__class__ is self.__class__:
            return values(self) == values(other)
        return NotImplemented

    def __hash__(self):
        return hash(values(self))
    return values, __eq__, __hash__


def _frozen_setattr(self, name, value):
    raise FrozenInstanceError(f"cannot assign to field {name!r}")


def _frozen_delattr(self, name):
    raise FrozenInstanceError(f"cannot delete field {name!r}")


def _getstate(self):
    return tuple(getattr(self, n) for n in getattr(type(self), _FIELDS))


def _setstate(self, state):
    for n, v in zip(getattr(type(self), _FIELDS), state):
        object.__setattr__(self, n, v)


# ---- the decorator --------------------------------------------------------

def _is_classvar(annotation) -> bool:
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    return text.startswith(("ClassVar", "typing.ClassVar"))


# __init__ is compiled once per *shape* (field count, which fields have a factory, frozen,
# __post_init__), with placeholder names, and each class gets a copy of that code with its own
# field names (`code.replace`). Compiling costs ~0.1 ms a shape, so the compiled shapes are kept
# beside this module's bytecode (`__pycache__/records-init.<tag>.marshal`, written like a .pyc
# when a new shape appears, keyed by the template's source text so an edited template is never
# reused): a cold start then compiles nothing. Defaults live on the function (`__defaults__`),
# factories and frozen field names in its globals.
_SHAPES: dict | None = None          # template source -> code object
_compiled = 0                        # templates this process had to compile (tests/unit/test_records.py)


def _cache_file() -> str | None:
    cached = globals().get("__cached__")
    if not cached:
        return None
    import sys
    return os.path.join(os.path.dirname(cached), f"records-init.{sys.implementation.cache_tag}.marshal")


def _shapes() -> dict:
    global _SHAPES
    if _SHAPES is None:
        _SHAPES = {}
        path = _cache_file()
        if path:
            try:
                with open(path, "rb") as fh:
                    data = marshal.load(fh)
                if type(data) is dict:
                    _SHAPES = data
            except (OSError, ValueError, EOFError, TypeError):
                pass
    return _SHAPES


def _save_shapes() -> None:
    import sys
    path = _cache_file()
    if not path or sys.dont_write_bytecode:
        return
    tmp = f"{path}.{os.getpid()}.tmp"
    try:
        with open(tmp, "wb") as fh:
            marshal.dump(_SHAPES, fh)
        os.replace(tmp, path)
    except (OSError, ValueError):
        try:
            os.unlink(tmp)
        except OSError:
            pass


def _template(kinds: tuple, frozen: bool, post_init: bool):
    """Code of `__init__(self, _p0, _p1, ...)` for fields of these kinds ("v": value, "f": factory)."""
    body = []
    for i, k in enumerate(kinds):
        value = f"_f{i}() if _p{i} is _MISSING else _p{i}" if k == "f" else f"_p{i}"
        body.append(f"_setattr(self, _n{i}, {value})" if frozen else f"self._p{i} = {value}")
    if post_init:
        body.append("self.__post_init__()")
    params = "".join(f", _p{i}" for i in range(len(kinds)))
    src = f"def __init__(self{params}):\n    " + "\n    ".join(body or ["pass"]) + "\n"
    shapes = _shapes()
    code = shapes.get(src)
    if code is None:
        global _compiled
        _compiled += 1
        env: dict = {}
        exec(compile(src, "<records>", "exec"), env)
        code = env["__init__"].__code__
        if len(shapes) > 1000:           # templates of older versions of this module: start afresh
            shapes.clear()
        shapes[src] = code
        _save_shapes()
    return code


def compiled(src: str, filename: str):
    """compile(src, filename, "exec") for generated code (syntax/tree_copy.py's copiers), kept in the
    same cache file as the __init__ shapes, keyed by the source text: a cold start compiles nothing."""
    shapes = _shapes()
    code = shapes.get(src)
    if code is None or code.co_filename != filename:
        code = compile(src, filename, "exec")
        if len(shapes) > 1000:
            shapes.clear()
        shapes[src] = code
        _save_shapes()
    return code


def _make_init(cls, names, defaults, factories, frozen):
    kinds = tuple("f" if n in factories else "v" for n in names)
    code = _template(kinds, frozen, hasattr(cls, "__post_init__"))
    rename = {f"_p{i}": n for i, n in enumerate(names)}
    code = code.replace(co_varnames=tuple(rename.get(v, v) for v in code.co_varnames),
                        co_names=tuple(rename.get(v, v) for v in code.co_names),
                        co_name="__init__", co_qualname=f"{cls.__qualname__}.__init__")
    env = {"_MISSING": _MISSING, "_setattr": object.__setattr__, "__builtins__": __builtins__}
    first_default = len(names)
    for i, n in enumerate(names):
        env[f"_n{i}"] = n
        if n in factories:
            env[f"_f{i}"] = factories[n]
        if n in defaults or n in factories:
            first_default = min(first_default, i)
    fn = FunctionType(code, env, "__init__",
                      tuple(_MISSING if n in factories else defaults[n] for n in names[first_default:]) or None)
    fn.__qualname__ = f"{cls.__qualname__}.__init__"
    return fn


def _process(cls, eq, frozen, slots):
    own = cls.__dict__.get("__annotations__", {})
    names: list[str] = []
    defaults: dict = {}
    factories: dict = {}
    for base in reversed(cls.__mro__[1:]):
        base_names = base.__dict__.get(_FIELDS)
        if base_names is None:
            continue
        for n in base_names:
            if n not in names:
                names.append(n)
        defaults.update(base.__dict__.get("__record_defaults__", {}))
        factories.update(base.__dict__.get("__record_factories__", {}))
    for n, ann in own.items():
        if _is_classvar(ann):
            continue
        if n not in names:
            names.append(n)
        value = cls.__dict__.get(n, _MISSING)
        defaults.pop(n, None)
        factories.pop(n, None)
        if isinstance(value, Field):
            if value.default_factory is not _MISSING:
                factories[n] = value.default_factory
            elif value.default is not _MISSING:
                defaults[n] = value.default
        elif value is not _MISSING and not isinstance(value, _member_descriptor):
            defaults[n] = value
    seen_default = False
    for n in names:
        if n in defaults or n in factories:
            seen_default = True
        elif seen_default:
            raise TypeError(f"non-default argument {n!r} follows default argument")

    body = dict(cls.__dict__)
    for n in own:
        if isinstance(body.get(n), Field):     # a Field is no class attribute
            if n in defaults:
                body[n] = defaults[n]
            else:
                del body[n]
    if slots:
        inherited = set()
        for base in cls.__mro__[1:-1]:
            s = base.__dict__.get("__slots__", ())
            inherited.update((s,) if isinstance(s, str) else s)
        body["__slots__"] = tuple(n for n in names if n not in inherited)
        for n in names:
            body.pop(n, None)
        body.pop("__dict__", None)
        body.pop("__weakref__", None)
    body[_FIELDS] = tuple(names)
    body["__record_defaults__"] = defaults
    body["__record_factories__"] = factories
    explicit_hash = "__hash__" in cls.__dict__ and not (cls.__dict__["__hash__"] is None
                                                        and "__eq__" in cls.__dict__)
    if slots:
        qualname = cls.__qualname__
        cls = type(cls)(cls.__name__, cls.__bases__, body)
        cls.__qualname__ = qualname
    else:
        for k in (_FIELDS, "__record_defaults__", "__record_factories__"):
            setattr(cls, k, body[k])
        for n in own:
            if n in body:
                setattr(cls, n, body[n])
            elif isinstance(cls.__dict__.get(n), Field):
                delattr(cls, n)

    d = cls.__dict__
    if "__init__" not in d:
        cls.__init__ = _make_init(cls, names, defaults, factories, frozen)
    if "__repr__" not in d:
        cls.__repr__ = _repr
    _, eq_method, hash_method = _methods(names)
    if eq and "__eq__" not in d:
        cls.__eq__ = eq_method
    if not explicit_hash and eq:
        cls.__hash__ = hash_method if frozen else None
    if frozen:
        cls.__setattr__ = _frozen_setattr
        cls.__delattr__ = _frozen_delattr
        if slots:
            cls.__getstate__ = _getstate
            cls.__setstate__ = _setstate
    cls.__match_args__ = tuple(names)
    return cls


_member_descriptor = type(type("_S", (), {"__slots__": ("x",)}).x)


def dataclass(cls=None, /, *, eq=True, frozen=False, slots=False):
    """`@dataclass`, `@dataclass(slots=True)`, `@dataclass(frozen=True, slots=True)`, `@dataclass(eq=False)`."""
    def wrap(c):
        return _process(c, eq, frozen, slots)
    return wrap if cls is None else wrap(cls)
