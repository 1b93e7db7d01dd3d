"""Differential comparison of cg2glsl against NVIDIA's cgc.

cgc.py      run cgc, parse its ``//var`` header lines
iface.py    one interface description for both compilers' GLSL (attributes, varyings,
            uniforms, samplers, outputs)
inputs.py   deterministic inputs: uniforms from their names, vertex attributes, varyings,
            procedural textures
gl.py       a small moderngl (+ raw GL for textures) driver: full-screen fragment renders
            and vertex transform-feedback captures
diff.py     compare_fragment / compare_vertex -> Comparison (agree / disagree / cannot compare)
command.py  ``cg2glsl compare`` as a function
report.py   ``python -m cg2glsl.compare.report``: the NVIDIA corpus -> build/compare/index.html
stdlib.py   the standard-library differential suite (many cases per render)
"""
