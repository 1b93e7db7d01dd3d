"""Data tables: the Cg standard library, binding semantics, GLSL reserved words."""
