#!/usr/bin/env bash
# Fetches the PyPI package the UR5 description is built from into robots-src/ (gitignored)
# and extracts its ur_description folder. Idempotent: a finished extraction is kept.
set -euo pipefail

cd "$(dirname "$0")/.."
SRC=robots-src
PACKAGE=example-robot-data
VERSION=6.0.0
SHARE="$SRC/cmeel.prefix/share/example-robot-data"
mkdir -p "$SRC/pkg"

if [ ! -f "$SHARE/robots/ur_description/urdf/ur5_robot.urdf" ]; then
    # A pure-Python wheel (131 MB); only the UR part (7 MB) and the licence are extracted.
    pip download --quiet --no-deps --only-binary :all: "$PACKAGE==$VERSION" -d "$SRC/pkg"
    python3 - "$SRC" "$VERSION" <<'PY'
import glob, sys, zipfile
src, version = sys.argv[1], sys.argv[2]
wheel = glob.glob(f"{src}/pkg/example_robot_data-{version}-*.whl")[0]
keep = ("cmeel.prefix/share/example-robot-data/robots/ur_description/",
        "cmeel.prefix/share/example-robot-data/package.xml",
        f"example_robot_data-{version}.dist-info/")
with zipfile.ZipFile(wheel) as z:
    members = [n for n in z.namelist() if n.startswith(keep)]
    z.extractall(src, members)
print(f"extracted {len(members)} files from {wheel}")
PY
fi
echo "UR5 URDF: $SHARE/robots/ur_description/urdf/ur5_robot.urdf"
