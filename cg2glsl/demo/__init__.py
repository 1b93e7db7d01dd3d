"""The GrateShader demo ("Shading Shades", F. Jargstorff 2004) as data.

`scene` holds the camera, the quad, the uniforms of the Cg programs in
``original_cg/`` and the per-variant render settings shared by the GPU
harness, the NumPy reference renderer and the ray-traced ground truth.
"""

from .scene import VARIANTS, PARAMETER_SETS, get_variant  # noqa: F401
