import shutil

import pytest


def pytest_addoption(parser):
    parser.addoption("--update-snapshots", action="store_true",
                     help="rewrite tests/out/ and tests/errors/*.stderr from the current compiler")
    parser.addoption("--update-goldens", action="store_true",
                     help="rewrite the golden images under tests/golden/ from the current renders")


@pytest.fixture
def update_snapshots(request):
    return request.config.getoption("--update-snapshots")


@pytest.fixture
def update_goldens(request):
    return request.config.getoption("--update-goldens")


needs_glslang = pytest.mark.skipif(shutil.which("glslangValidator") is None,
                                   reason="glslangValidator not installed (apt-get install glslang-tools)")


@pytest.fixture(scope="module")
def ctx():
    """The shared EGL context of the render tests (test_harness.py makes and releases its own)."""
    from cg2glsl.render import harness
    try:
        return harness.get_context()
    except harness.RenderUnavailable as exc:
        pytest.skip(f"no OpenGL context: {exc}")
