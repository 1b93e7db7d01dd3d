"""The GLSL back end: target table, name assignment, writer."""
