"""``python -m cg2glsl.demo`` (``make demo``): see `cg2glsl.demo.run`."""
import sys

from cg2glsl.demo.run import main

sys.exit(main())
