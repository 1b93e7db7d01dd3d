"""cg2glsl.records behaves like the stdlib's dataclasses wherever the code base uses them."""
import dataclasses
import pickle

import pytest

from cg2glsl import records


def _pair(**opts):
    """The same three classes (a base, a subclass, one with a factory) under both decorators."""
    out = []
    for dc, fld in ((dataclasses.dataclass, dataclasses.field), (records.dataclass, records.field)):
        @dc(**opts)
        class Base:
            span: tuple

        @dc(**opts)
        class Node(Base):
            name: str
            ty: object = None
            items: list = fld(default_factory=list)

            def describe(self):
                return f"{self.name}:{self.ty}"
        out.append((Base, Node))
    return out


@pytest.mark.parametrize("opts", [{}, {"slots": True}, {"eq": False}, {"frozen": True},
                                  {"frozen": True, "slots": True}])
def test_same_behaviour_as_stdlib(opts):
    (_, std), (_, ours) = _pair(**opts)
    a, b = std((1, 2), "x"), ours((1, 2), "x")
    assert repr(a) == repr(b).replace(ours.__qualname__, std.__qualname__)
    assert (a.span, a.name, a.ty, a.items) == (b.span, b.name, b.ty, b.items)
    assert b.items is not ours((1, 2), "x").items                   # a fresh list each time
    assert b.describe() == "x:None"
    assert (std((1, 2), "x") == a) == (ours((1, 2), "x") == b)
    assert (std((1, 2), "y") == a) == (ours((1, 2), "y") == b)
    assert (std.__hash__ is None) == (ours.__hash__ is None)
    if std.__hash__ is not None and opts.get("frozen"):
        assert hash(ours((1, 2), "x", items=())) == hash(ours((1, 2), "x", items=()))
        assert hash(ours((1, 2), "x", items=())) == hash(((1, 2), "x", None, ()))
    assert hasattr(a, "__dict__") == hasattr(b, "__dict__")
    assert std.__match_args__ == ours.__match_args__
    assert ours(span=(0, 0), name="k", ty=3).ty == 3
    with pytest.raises(TypeError):
        ours((1, 2))
    if opts.get("frozen"):
        with pytest.raises(AttributeError):
            b.name = "z"
        with pytest.raises(dataclasses.FrozenInstanceError):
            a.name = "z"
    else:
        b.name = "z"
        assert b.name == "z"
    assert records.fields(b) == tuple(f.name for f in dataclasses.fields(a))
    assert records.is_record(b) and not records.is_record(a)


@records.dataclass(slots=True)
class Cell:
    value: object = None


@records.dataclass(frozen=True, slots=True)
class FrozenCell:
    value: object = None


def test_recursive_repr_and_pickle():
    c = Cell()
    c.value = [c]
    assert repr(c) == "Cell(value=[...])"
    assert pickle.loads(pickle.dumps(Cell(3))) == Cell(3)
    assert pickle.loads(pickle.dumps(FrozenCell(3))) == FrozenCell(3)


def test_methods_of_the_class_are_kept_and_errors_match():
    @records.dataclass
    class K:
        a: int

        def __eq__(self, other):
            return True

        __hash__ = object.__hash__
    assert K(1) == K(2) and hash(K(1)) != 0
    with pytest.raises(TypeError):
        @records.dataclass
        class Bad:
            a: int = 0
            b: int


def test_init_code_is_kept_between_processes(tmp_path):
    """The compiled __init__ shapes are cached beside the bytecode: the second start compiles none, and a
    damaged cache file is ignored (and rewritten)."""
    import os
    import subprocess
    import sys
    env = dict(os.environ, PYTHONPYCACHEPREFIX=str(tmp_path))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    code = "import cg2glsl.syntax.ast, cg2glsl.records as r; print(r._compiled, r._cache_file())"

    def start():
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        n, path = out.stdout.split()
        return int(n), path
    first, path = start()
    assert first > 5 and path.startswith(str(tmp_path)) and os.path.isfile(path)
    assert start()[0] == 0
    with open(path, "wb") as fh:
        fh.write(b"\xffnot marshal data")
    assert start()[0] == first
    assert start()[0] == 0
