# cg2glsl as a pre-commit hook: translate and validate the staged Cg files.
# Needs glslangValidator on PATH (Debian/Ubuntu: apt-get install glslang-tools).
- id: cg2glsl-check
  name: cg2glsl check (Cg -> GLSL, validated with glslangValidator)
  description: Translates every entry point of the changed .cg files for each target and validates the GLSL.
  entry: cg2glsl check
  language: python
  files: \.cg$
  require_serial: false
