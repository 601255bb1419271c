#!/usr/bin/env bash
# Screenshots a Rerun recording (`binpick trials --rerun`, `binpick plan --rerun`) in the
# viewer of the rerun-sdk PyPI package, headless, without a display or a GPU: the viewer
# renders offscreen on Mesa's software Vulkan driver (llvmpipe).
#
#   scripts/screenshot-rerun.sh RUN.rrd [OUT.png] [WIDTH]x[HEIGHT]
#
# OUT.png defaults to RUN.png beside the recording; the window to 1600x1000 logical points
# (the picture has twice as many pixels). Needs the viewer (`pip install 'rerun-sdk==0.36.*'`;
# set RERUN to its `rerun` when it is not on PATH) and the driver (Debian or Ubuntu:
# `apt-get install mesa-vulkan-drivers libvulkan1`). The viewer serves gRPC while it runs: it
# is bound to 127.0.0.1, and it is told not to send usage analytics.
set -euo pipefail

rrd=${1:?usage: scripts/screenshot-rerun.sh RUN.rrd [OUT.png] [WIDTHxHEIGHT]}
out=${2:-${rrd%.rrd}.png}
size=${3:-1600x1000}
[ -f "$rrd" ] || { echo "no recording $rrd: run binpick trials --rerun first" >&2; exit 1; }
rerun=${RERUN:-rerun}
command -v "$rerun" >/dev/null 2>&1 || { echo "no rerun viewer: pip install 'rerun-sdk==0.36.*' (or set RERUN)" >&2; exit 1; }
icd=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
[ -f "$icd" ] || { echo "no software Vulkan driver: apt-get install mesa-vulkan-drivers libvulkan1" >&2; exit 1; }

"$rerun" analytics disable >/dev/null
runtime=$(mktemp -d)
trap 'rm -rf "$runtime"' EXIT
XDG_RUNTIME_DIR=$runtime VK_ICD_FILENAMES=$icd RERUN_TELEMETRY_ENABLED=false \
    timeout 300 "$rerun" --headless --renderer vulkan --bind 127.0.0.1 --port auto \
    --window-size "$size" --screenshot-to "$out" "$rrd" >"$runtime/viewer.log" 2>&1 ||
    { tail -20 "$runtime/viewer.log" >&2; echo "the viewer failed" >&2; exit 1; }
[ -s "$out" ] || { tail -20 "$runtime/viewer.log" >&2; echo "the viewer wrote no screenshot" >&2; exit 1; }
echo "wrote $out"
