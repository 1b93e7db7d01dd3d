"""RetroArch presets rendered headless: the multi-pass pipeline, render-preset, preset compare and report.

    chain.py     the render plan of a preset (passes, look-up textures, parameters)
    programs.py  one pass's GL program: RetroArch GLSL, or cgc's GLSL of a Cg pass (the oracle)
    render.py    the frame loop with RetroArch's semantics
    command.py   `cg2glsl render-preset`
    compare.py   `cg2glsl compare PRESET.cgp`: cgc's passes vs ours, .glslp vs .cgp
    report.py    `make preset-report`: the corpus into build/presets/index.html
"""
