"""External tools: glslangValidator (and, for tests and comparisons only, cgc)."""
