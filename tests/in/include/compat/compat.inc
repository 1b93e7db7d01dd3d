// A header that includes upwards, as RetroArch's compat_includes.inc is reached:
// "../common.cgh" is beside this file's folder, found from here (not from the .cg).
#include "../common.cgh"
#define COMPAT_SAMPLE(s, uv) tex2D(s, uv)
