"""Fuzzing the compiler: well-typed random Cg programs and mutated real shaders.

    gen.py      a generator of well-typed Cg programs, driven by any `Chooser` (hypothesis or random.Random)
    mutate.py   token and line mutations of real shaders, random bytes
    oracle.py   one case -> verdict (ok, unsupported, rejected, internal, crash, hang), with a time budget
    run.py      `python -m tests.fuzz.run --minutes N` (what `make fuzz` calls), saves failures under build/fuzz/
    test_fuzz.py  the bounded, derandomized run inside `make test`
"""
