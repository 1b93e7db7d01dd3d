"""Semantic analysis: names, types, overloads, implicit conversions."""
