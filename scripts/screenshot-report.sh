#!/usr/bin/env bash
# Screenshots a campaign report (`report.html` of a `binpick trials` run directory) in
# headless Chromium, so it can be checked the way a person sees it in a browser.
#
#   scripts/screenshot-report.sh RUN_DIR [OUT.png] [WIDTH] [HEIGHT]
#
# RUN_DIR holds report.html; OUT.png defaults to RUN_DIR/report.png; the window defaults to
# 1280 x 2400 CSS pixels (the page is cut at the window's height). Needs Chromium: on Debian
# or Ubuntu `apt-get install chromium`. The report loads nothing from the network; the
# browser is told to stay offline all the same.
set -euo pipefail

run_dir=${1:?usage: scripts/screenshot-report.sh RUN_DIR [OUT.png] [WIDTH] [HEIGHT]}
out=${2:-$run_dir/report.png}
width=${3:-1280}
height=${4:-2400}
report=$(realpath "$run_dir/report.html")
[ -f "$report" ] || { echo "no report.html in $run_dir: run binpick trials first" >&2; exit 1; }

browser=""
for candidate in chromium chromium-browser google-chrome; do
    if command -v "$candidate" >/dev/null 2>&1; then browser=$candidate; break; fi
done
[ -n "$browser" ] || { echo "no Chromium found: apt-get install chromium" >&2; exit 1; }

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
out_abs=$(realpath -m "$out")
# --no-sandbox: root in containers has no user namespaces for the sandbox.
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --user-data-dir="$profile" --proxy-server="127.0.0.1:9" --host-resolver-rules="MAP * ~NOTFOUND" \
    --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --window-size="$width,$height" --screenshot="$out_abs" "file://$report" 2>/dev/null
[ -s "$out_abs" ] || { echo "$browser wrote no screenshot" >&2; exit 1; }
echo "wrote $out"
