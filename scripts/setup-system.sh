#!/usr/bin/env bash
# System packages cg2glsl needs, installed once (idempotent):
#   glslang-tools        glslangValidator, the validator every output must pass
#   libegl1, libgl1-mesa-dri, libegl-mesa0
#                        headless OpenGL through EGL (Mesa llvmpipe) for render tests
#   nvidia-cg-toolkit    cgc, NVIDIA's compiler: the oracle of differential tests (never used at run time)
#   nvidia-cg-doc        NVIDIA's example programs: the corpus test reads them from the package
#   chromium             headless browser: the tests open the HTML reports and check every image loads
# The last two live in Debian's non-free component, enabled here when missing.
set -euo pipefail

need=()
command -v glslangValidator >/dev/null 2>&1 || need+=(glslang-tools)
[ -e /usr/lib/x86_64-linux-gnu/libEGL.so.1 ] || [ -e /usr/lib/aarch64-linux-gnu/libEGL.so.1 ] || need+=(libegl1)
ls /usr/share/glvnd/egl_vendor.d/50_mesa.json >/dev/null 2>&1 || need+=(libegl-mesa0 libgl1-mesa-dri)
command -v cgc >/dev/null 2>&1 || need+=(nvidia-cg-toolkit)
[ -d /usr/share/doc/nvidia-cg-doc/examples ] || need+=(nvidia-cg-doc)
python3 -c 'import venv, ensurepip' 2>/dev/null || need+=(python3-venv)
command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || need+=(chromium)

if [ ${#need[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "cg2glsl setup: missing system packages: ${need[*]} (run as root, or install them yourself)" >&2
  exit 0
fi
. /etc/os-release 2>/dev/null || true
if [ "${ID:-}" = debian ] && ! grep -rqs 'non-free' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  cat > /etc/apt/sources.list.d/cg2glsl-non-free.sources <<SRC
Types: deb
URIs: http://deb.debian.org/debian
Suites: ${VERSION_CODENAME:-bookworm}
Components: contrib non-free
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/dev/null
# cgc and its documentation are optional extras (non-free): do not fail without them
apt-get install -y -q --no-install-recommends glslang-tools libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
apt-get install -y -q --no-install-recommends nvidia-cg-toolkit nvidia-cg-doc >/dev/null || \
  echo "cg2glsl setup: nvidia-cg-toolkit / nvidia-cg-doc unavailable; cgc tests will be skipped" >&2
# the browser checks of the HTML reports are optional too
command -v chromium >/dev/null 2>&1 || apt-get install -y -q --no-install-recommends chromium >/dev/null || \
  echo "cg2glsl setup: chromium unavailable; the report pages will not be opened in a browser" >&2
