#!/usr/bin/env bash
# Rebuilds the committed robots/ur5/ from example-robot-data 6.0.0: fetches the package
# (fetch-robot-packages.sh), converts the URDF and its collision meshes into convex PLY
# pieces (`binpick assets robot`) and copies the SRDF (the arm's self-collision pairs that
# never touch). Extra arguments go to `binpick assets robot` (e.g. --max-pieces 8).
set -euo pipefail

cd "$(dirname "$0")/.."
scripts/fetch-robot-packages.sh
SHARE=robots-src/cmeel.prefix/share/example-robot-data
UR=$SHARE/robots/ur_description
cargo build --release --bin binpick
rm -rf robots/ur5/collision
./target/release/binpick assets robot \
    --urdf "$UR/urdf/ur5_robot.urdf" \
    --package "example-robot-data=$SHARE" \
    --out robots/ur5 --name ur5.urdf "$@"
cp "$UR/srdf/ur5.srdf" robots/ur5/ur5.srdf
du -sh robots/ur5
