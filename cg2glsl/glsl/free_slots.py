"""Varyings written without a binding semantic get one, by a rule both stages share.

Real Cg code leaves semantics off (`float2 t1;` in an `out_vertex` struct that
is both the vertex program's result and the fragment program's input). cgc
accepts that: an unused one is dropped, a used one becomes a global in its GLSL
that carries nothing between the stages. cg2glsl passes it instead:

- Varyings (vertex outputs, fragment inputs): every semantic-less leaf, in
  parameter order and then struct member order, takes the lowest TEXCOORDn
  that no explicitly bound leaf of the same side of the interface uses. The
  rule counts every semantic-less leaf, used or not, so the vertex output and
  the fragment input built from the same struct agree and separately
  translated stages link.
- Vertex attributes: a used semantic-less input is an attribute named after
  its path (the host binds it by name, as with cgc) at the lowest location no
  bound attribute takes; an unused one is left out.

Each assignment is reported as a note and in the `--reflect` JSON
(`"assigned": true`). A leaf that cannot be a varying (a matrix, a struct in
an array) or that finds no free TEXCOORD is left out; if the code uses it,
a warning says it carries nothing, as in cgc.
"""
from __future__ import annotations

from ..diagnostics import Diagnostic, Severity
from ..sema.types import Numeric
from ..tables import semantics as S

MAX_TEXCOORDS = 16       # TEXCOORD0..15 (S.VARYINGS)


def used(iface, slot) -> bool:
    """Whether this stage's code touches the leaf (reads an input, writes an output)."""
    if slot.field_of is not None:
        return slot.field_of in iface.prog.member_reads
    return slot.sym is None or slot.sym.used


def _varying_type(t) -> bool:
    return isinstance(t, Numeric) and not t.is_matrix


def assign(iface) -> None:
    notes: list[str] = []
    if iface.stage == "vertex":
        _attributes(iface, iface.inputs, notes)
    else:
        _varyings(iface, iface.inputs, notes, reading=True)
    _varyings(iface, iface.outputs, notes, reading=False)
    if notes:
        entry = iface.prog.entry
        iface.w.sink.add(Diagnostic(
            Severity.NOTE, f"'{entry.name}' has varyings without a binding semantic; cg2glsl binds them "
            "(the lowest free TEXCOORDn, in parameter and member order, the same in both stages)",
            entry.decl.name_span, notes, code="semantic"))


def _varyings(iface, slots, notes, reading):
    autos = [s for s in slots if s.auto]
    if not autos:
        return
    taken = {s.semantic for s in slots if not s.auto}
    free = iter([f"TEXCOORD{i}" for i in range(MAX_TEXCOORDS) if f"TEXCOORD{i}" not in taken])
    for s in autos:
        name = next(free, None) if _varying_type(s.type) else None
        touched = used(iface, s)
        if name is None:
            s.kind = "unbound"
            if touched:
                why = "no TEXCOORD is left" if _varying_type(s.type) else f"a {s.type} cannot be a varying"
                iface.w.sink.warning(s.span, f"'{_shown(iface, s)}' has no binding semantic and {why}: it "
                                     "carries nothing between the stages (as in cgc)", code="semantic")
            continue
        s.semantic = s.written_as = name
        s.assigned = True
        if reading and not touched:
            s.kind = "unbound"        # counted, so later leaves keep their slot; not declared
            continue
        notes.append(f"'{_shown(iface, s)}' -> {name}")


def _attributes(iface, slots, notes):
    taken = {S.ATTRIBUTE_LOCATIONS[s.semantic] for s in slots
             if not s.auto and s.semantic in S.ATTRIBUTE_LOCATIONS}
    for s in (s for s in slots if s.auto):
        if not used(iface, s):
            s.kind = "unbound"
            continue
        loc = next((i for i in range(16) if i not in taken), None)
        if loc is None or not _varying_type(s.type):
            s.kind = "unbound"
            iface.w.sink.warning(s.span, f"vertex input '{s.path}' has no binding semantic and no attribute "
                                 "is free for it: it reads zero", code="semantic")
            continue
        taken.add(loc)
        s.semantic = s.written_as = f"ATTR{loc}"
        s.assigned = True
        notes.append(f"'{s.path}' -> attribute {loc} (bound by name)")


def _shown(iface, s) -> str:
    return iface.prog.entry.name + s.path[9:] if s.path.startswith("cg_result") else s.path
