"""Well-typed random Cg programs.

`Program(chooser).fragment()` / `.vertex()` return Cg source whose entry is
`main`. Every expression is built for a type it must have, so the program
is valid Cg: a translation must succeed and pass glslangValidator, or fail
with a clean "unsupported" diagnostic (a target that cannot express it).

Covered: float / half / int / bool scalars and vectors, float matrices,
arithmetic, comparisons, logic, casts, constructors, swizzles (also of
scalars), built-in calls, mul(), ternaries, if/else, for loops, a struct,
local arrays, a helper function, texture lookups in fragments.

The `Chooser` protocol is two methods, so hypothesis (`HypothesisChooser`)
and a seeded `random.Random` (`RandomChooser`) drive the same generator.
"""
from __future__ import annotations

import random

FLOATS = ("float", "half")
VEC = (1, 2, 3, 4)


class RandomChooser:
    def __init__(self, seed):
        self.r = random.Random(seed)

    def int(self, lo: int, hi: int) -> int:
        return self.r.randint(lo, hi)

    def choice(self, seq):
        return seq[self.r.randrange(len(seq))]


class HypothesisChooser:
    def __init__(self, data):
        from hypothesis import strategies as st
        self.data, self.st = data, st

    def int(self, lo: int, hi: int) -> int:
        return self.data.draw(self.st.integers(lo, hi))

    def choice(self, seq):
        return seq[self.data.draw(self.st.integers(0, len(seq) - 1))]


def tname(base: str, n: int) -> str:
    return base if n == 1 else f"{base}{n}"


def parse_t(t: str) -> tuple[str, int, int]:
    """'float3' -> ('float', 3, 1); 'float3x3' -> ('float', 3, 3); 'bool' -> ('bool', 1, 1)."""
    base = t.rstrip("0123456789x")
    rest = t[len(base):]
    if "x" in rest:
        r, c = rest.split("x")
        return base, int(r), int(c)
    return base, int(rest or 1), 1


class Program:
    MAX_DEPTH = 4

    def __init__(self, ch, *, matrices: bool = True):
        self.c = ch
        self.names = 0
        self.scopes: list[list[tuple[str, str, bool]]] = [[]]   # (name, type, writable)
        self.lines: list[str] = []
        self.indent = 1
        self.matrices = matrices
        self.fragment_stage = True
        self.loop_vars: list[tuple[str, int]] = []              # (name, bound)
        self.arrays: list[tuple[str, str, int]] = []            # (name, element type, size)

    # ---------------------------------------------------------------- helpers
    def fresh(self, prefix="v") -> str:
        self.names += 1
        return f"{prefix}{self.names}"

    def vars_of(self, t: str, writable=False):
        out = [n for s in self.scopes for n, ty, w in s if ty == t and (w or not writable)]
        if not writable:
            out += [f"{a}[{self.index(size)}]" for a, et, size in self.arrays if et == t]
        return out

    def index(self, size: int) -> str:
        ok = [v for v, bound in self.loop_vars if bound <= size]
        if ok and self.c.int(0, 1):
            return self.c.choice(ok)
        return str(self.c.int(0, size - 1))

    def declare(self, name, t, writable=True):
        self.scopes[-1].append((name, t, writable))

    def emit(self, line: str):
        self.lines.append("    " * self.indent + line)

    def literal(self, t: str) -> str:
        base, n, m = parse_t(t)
        if m > 1:
            return f"{t}({', '.join(self.literal('float') for _ in range(n * m))})"
        if n > 1:
            return f"{t}({', '.join(self.literal(base) for _ in range(n))})"
        if base == "bool":
            return self.c.choice(["true", "false"])
        if base == "int":
            return str(self.c.int(-8, 8))
        v = self.c.choice(["0.0", "1.0", "0.5", "2.0", "-1.5", "3.25", "0.125", "1e-3", "100.0"])
        return v + ("h" if base == "half" and self.c.int(0, 3) == 0 else "")

    # ---------------------------------------------------------------- expressions
    def expr(self, t: str, depth: int = 0) -> str:
        base, n, m = parse_t(t)
        if depth >= self.MAX_DEPTH or self.c.int(0, 5) == 0:
            vs = self.vars_of(t)
            if vs and self.c.int(0, 3):
                return self.c.choice(vs)
            return self.literal(t)
        if m > 1:
            return self.matrix_expr(t, depth)
        if base == "bool":
            return self.bool_expr(n, depth)
        if base == "int":
            return self.int_expr(n, depth)
        return self.float_expr(base, n, depth)

    def sub(self, t, depth):
        return self.expr(t, depth + 1)

    def float_expr(self, base: str, n: int, d: int) -> str:
        t = tname(base, n)
        s = lambda tt=t: self.sub(tt, d)   # noqa: E731
        sc = tname(base, 1)
        k = self.c.int(0, 21)
        if k == 0:
            return f"({s()} {self.c.choice(['+', '-', '*'])} {s()})"
        if k == 1:
            return f"({s()} / {self.c.choice(['2.0', '4.0', '0.5', '3.0'])})"
        if k == 2:
            return f"({s()} * {s(sc)})" if n > 1 else f"(-({s()}))"
        if k == 3:
            f = self.c.choice(["sin", "cos", "abs", "frac", "saturate", "floor", "ceil", "exp2", "sign", "round",
                               "trunc", "radians", "degrees"])
            return f"{f}({s()})"
        if k == 4:
            f = self.c.choice(["sqrt", "log", "log2", "rsqrt", "log10"])
            return f"{f}(abs({s()}) + 1.0)"
        if k == 5:
            f = self.c.choice(["min", "max", "step", "atan2", "fmod", "pow"])
            if f in ("fmod", "pow"):
                return f"{f}({s()}, {self.literal(t)} + 1.5)" if f == "fmod" else f"pow(abs({s()}), {s()})"
            return f"{f}({s()}, {s()})"
        if k == 6:
            return f"lerp({s()}, {s()}, {s(self.c.choice([t, sc]))})"
        if k == 7:
            f = self.c.choice(["clamp", "smoothstep"])
            return f"{f}({s()}, {s()}, {s()})"
        if k == 8 and n == 1:
            m = self.c.choice([2, 3, 4])
            f = self.c.choice(["dot", "distance", "length"])
            if f == "length":
                return f"length({self.sub(tname(base, m), d)})"
            return f"{f}({self.sub(tname(base, m), d)}, {self.sub(tname(base, m), d)})"
        if k == 8 and n == 3:
            return f"cross({s()}, {s()})"
        if k == 9 and n > 1:
            f = self.c.choice(["normalize", "reflect", "faceforward"])
            if f == "normalize":
                return f"normalize({s()} + {t}({', '.join(['0.5'] * n)}))"
            if f == "reflect":
                return f"reflect({s()}, {s()})"
            return f"faceforward({s()}, {s()}, {s()})"
        if k == 10:
            # swizzle of a wider (or scalar) value
            m = self.c.choice([1, 2, 3, 4])
            comps = "xyzw"[:m] if self.c.int(0, 1) else "rgba"[:m]
            sw = "".join(self.c.choice(comps) for _ in range(n))
            inner = self.sub(tname(base, m), d)
            return f"({inner}).{sw}" if not inner.isidentifier() else f"{inner}.{sw}"
        if k == 11:
            # constructor from parts
            parts, left = [], n
            while left:
                p = self.c.int(1, left)
                parts.append(self.sub(tname(self.c.choice([base, "float", "int"]), p), d))
                left -= p
            return f"{t}({', '.join(parts)})"
        if k == 12:
            return f"({self.sub('bool', d)} ? {s()} : {s()})"
        if k == 13:
            src = self.c.choice(["int", "float", "half", "bool"])
            if src == base:
                return f"({t})({s()})"
            return f"({t})({self.sub(tname(src, n), d)})"
        if k == 14 and n < 4:
            return f"({t})({self.sub(tname(base, self.c.int(n + 1, 4)), d)})"  # explicit truncation
        if k == 15 and self.matrices and base == "float" and n > 1:
            mt = f"float{n}x{n}"
            return (f"mul({self.sub(mt, d)}, {s()})" if self.c.int(0, 1) else f"mul({s()}, {self.sub(mt, d)})")
        if k == 16 and self.matrices and base == "float" and n > 1:
            mt = f"float{n}x{self.c.choice([2, 3, 4]) if False else n}"
            v = self.vars_of(mt)
            if v:
                return f"{self.c.choice(v)}[{self.c.int(0, n - 1)}]"
        if k == 17 and self.fragment_stage and base == "float" and n == 4 and self.samplers:
            return f"tex2D({self.c.choice(self.samplers)}, {self.sub('float2', d)})"
        if k == 18 and self.fragment_stage and self.c.int(0, 1):
            return f"{self.c.choice(['ddx', 'ddy'])}({s()})"
        if k == 19 and self.helpers:
            name, ret, params = self.c.choice(self.helpers)
            if ret == t:
                return f"{name}({', '.join(self.sub(p, d) for p in params)})"
        if k == 20:
            f = self.c.choice(["exp", "sin", "cos", "tan", "asin", "acos", "atan"])
            if f in ("asin", "acos"):
                return f"{f}(clamp({s()}, -1.0, 1.0))"
            return f"{f}({s()} * 0.1)"
        return f"({s()} + {s()})"

    def int_expr(self, n: int, d: int) -> str:
        t = tname("int", n)
        s = lambda tt=t: self.sub(tt, d)   # noqa: E731
        k = self.c.int(0, 6)
        if k == 0:
            return f"({s()} {self.c.choice(['+', '-', '*'])} {s()})"
        if k == 1:
            return f"({t})({self.sub(tname('float', n), d)})"
        if k == 2:
            return f"-({s()})" if n == 1 else f"{t}({', '.join(self.sub('int', d) for _ in range(n))})"
        if k == 3 and self.loop_vars and n == 1:
            return self.c.choice(self.loop_vars)[0]
        if k == 4:
            return f"({self.sub('bool', d)} ? {s()} : {s()})"
        if k == 5:
            return f"{self.c.choice(['abs', 'min', 'max'])}({s()}{', ' + s() if self.c.int(0, 1) else ''})" \
                .replace("abs(", "abs(", 1) if False else f"({s()} + {s()})"
        return self.literal(t)

    def bool_expr(self, n: int, d: int) -> str:
        k = self.c.int(0, 5)
        if n > 1:
            if k < 3:
                base = self.c.choice(["float", "half", "int"])
                op = self.c.choice(["<", ">", "<=", ">=", "==", "!="])
                return f"({self.sub(tname(base, n), d)} {op} {self.sub(tname(base, n), d)})"
            return f"bool{n}({', '.join(self.sub('bool', d) for _ in range(n))})"
        if k == 0:
            base = self.c.choice(["float", "half", "int"])
            op = self.c.choice(["<", ">", "<=", ">=", "==", "!="])
            return f"({self.sub(base, d)} {op} {self.sub(base, d)})"
        if k == 1:
            return f"({self.sub('bool', d)} {self.c.choice(['&&', '||'])} {self.sub('bool', d)})"
        if k == 2:
            return f"!{self.sub('bool', d)}"
        if k == 3:
            m = self.c.choice([2, 3, 4])
            return f"{self.c.choice(['any', 'all'])}({self.sub(tname('bool', m), d)})"
        if k == 4:
            return f"(bool)({self.sub(self.c.choice(['float', 'int']), d)})"
        return self.literal("bool")

    def matrix_expr(self, t: str, d: int) -> str:
        _, n, m = parse_t(t)
        k = self.c.int(0, 3)
        if k == 0 and n == m:
            return f"mul({self.sub(t, d)}, {self.sub(t, d)})"
        if k == 1:
            return f"({self.sub(t, d)} * {self.sub('float', d)})"
        if k == 2:
            return f"{t}({', '.join(self.sub(tname('float', m), d) for _ in range(n))})"
        return self.literal(t)

    # ---------------------------------------------------------------- statements
    def types(self):
        ts = [tname(b, n) for b in ("float", "float", "half", "int", "bool") for n in VEC]
        if self.matrices:
            ts += ["float2x2", "float3x3", "float4x4"]
        return ts

    def stmts(self, count: int, depth: int = 0):
        for _ in range(count):
            self.stmt(depth)

    def stmt(self, depth: int):
        k = self.c.int(0, 9 if depth < 2 else 3)
        if k <= 1:
            t = self.c.choice(self.types())
            name = self.fresh()
            self.emit(f"{t} {name} = {self.expr(t)};")
            self.declare(name, t)
            return
        if k == 2:
            t = self.c.choice(self.types())
            targets = self.vars_of(t, writable=True)
            if not targets:
                return self.stmt(depth)
            tgt = self.c.choice(targets)
            base = parse_t(t)[0]
            op = self.c.choice(["=", "+=", "*=", "-="]) if base in FLOATS and parse_t(t)[2] == 1 else "="
            self.emit(f"{tgt} {op} {self.expr(t)};")
            return
        if k == 3:
            self.emit(f"{self.out_target()} += {self.expr('float4')} * 0.25;")
            return
        if k in (4, 5):
            self.emit(f"if ({self.expr('bool')}) {{")
            self.block(depth)
            if self.c.int(0, 1):
                self.emit("} else {")
                self.block(depth)
            self.emit("}")
            return
        if k == 6:
            i = self.fresh("i")
            bound = self.c.int(1, 4)
            self.emit(f"for (int {i} = 0; {i} < {bound}; {i}++) {{")
            self.loop_vars.append((i, bound))
            self.block(depth, declare=(i, "int", False))
            self.loop_vars.pop()
            self.emit("}")
            return
        if k == 7:
            size = self.c.int(2, 4)
            et = self.c.choice(["float", "float2", "float3", "float4", "int", "half3"])
            a = self.fresh("a")
            self.emit(f"{et} {a}[{size}];")
            for j in range(size):
                self.emit(f"{a}[{j}] = {self.expr(et)};")
            self.arrays.append((a, et, size))
            return
        if k == 8:
            s = self.fresh("s")
            self.emit(f"Pack {s};")
            for f, ft in (("a", "float4"), ("b", "float"), ("c", "int")):
                self.emit(f"{s}.{f} = {self.expr(ft)};")
                self.declare(f"{s}.{f}", ft)
            return
        self.emit(f"{self.out_target()} = {self.out_target()} * 0.5 + {self.expr('float4')} * 0.5;")

    def block(self, depth, declare=None):
        self.indent += 1
        self.scopes.append([])
        saved_arrays = len(self.arrays)
        if declare:
            self.declare(*declare)
        self.stmts(self.c.int(1, 3), depth + 1)
        del self.arrays[saved_arrays:]
        self.scopes.pop()
        self.indent -= 1

    def out_target(self):
        return "result" if self.fragment_stage else "ocolor"

    # ---------------------------------------------------------------- programs
    def _helper(self):
        self.helpers = []
        if not self.c.int(0, 2):
            return []
        ret = self.c.choice(["float", "float2", "float3", "float4", "half4"])
        params = [self.c.choice(["float", "float3", "float4", "int", "bool"]) for _ in range(self.c.int(1, 3))]
        outer, self.scopes, self.lines, self.indent = self.scopes, [[]], [], 1
        for i, p in enumerate(params):
            self.declare(f"p{i}", p)
        saved_frag, self.fragment_stage = self.fragment_stage, False     # no ddx/tex2D in helpers
        self.emit(f"return {self.expr(ret)};")
        body = self.lines
        self.scopes, self.lines, self.fragment_stage = outer, [], saved_frag
        head = f"{ret} helper({', '.join(f'{p} p{i}' for i, p in enumerate(params))})"
        self.helpers = [("helper", ret, params)]
        return [head, "{", *body, "}", ""]

    PRELUDE = ["struct Pack", "{", "    float4 a;", "    float b;", "    int c;", "};", ""]

    def fragment(self) -> str:
        self.fragment_stage = True
        self.samplers = ["tex"]
        helper = self._helper()
        for name, t in (("color", "float4"), ("uv", "float2"), ("k", "float4"), ("m3", "float3x3"),
                        ("m4", "float4x4"), ("ki", "int"), ("flag", "bool")):
            self.declare(name, t, writable=False)
        self.emit(f"float4 result = {self.expr('float4')};")
        self.declare("result", "float4")
        self.stmts(self.c.int(1, 6))
        self.emit("return result;")
        return "\n".join(self.PRELUDE + helper + [
            "float4 main(float4 color : COLOR0, float2 uv : TEXCOORD0, uniform float4 k,",
            "            uniform float3x3 m3, uniform float4x4 m4, uniform int ki, uniform bool flag,",
            "            uniform sampler2D tex) : COLOR",
            "{", *self.lines, "}", ""])

    def vertex(self) -> str:
        self.fragment_stage = False
        self.samplers = []
        helper = self._helper()
        for name, t in (("pos", "float4"), ("normal", "float3"), ("uv", "float2"), ("mvp", "float4x4"),
                        ("m3", "float3x3"), ("k", "float4")):
            self.declare(name, t, writable=False)
        self.emit("ocolor = float4(0.0, 0.0, 0.0, 1.0);")
        self.declare("ocolor", "float4")
        self.stmts(self.c.int(1, 6))
        self.emit(f"opos = mul(mvp, pos) + {self.expr('float4')} * 0.001;")
        self.emit(f"otex = {self.expr('float2')};")
        return "\n".join(self.PRELUDE + helper + [
            "void main(float4 pos : POSITION, float3 normal : NORMAL, float2 uv : TEXCOORD0,",
            "          uniform float4x4 mvp, uniform float3x3 m3, uniform float4 k,",
            "          out float4 opos : POSITION, out float4 ocolor : COLOR0, out float2 otex : TEXCOORD0)",
            "{", *self.lines, "}", ""])


def program(ch, stage: str) -> str:
    p = Program(ch)
    return p.fragment() if stage == "fragment" else p.vertex()
