#!/usr/bin/env bash
# The learning-signal ablation of docs/granet.md ("Ablations"): the CPU-sized GraNet trained
# with each option of its learning signal on the same subset of the training set, then its AP
# on held-out `seen` scenes, all with one binary, the same seed and the same scenes.
#
#   scripts/granet-ablation.sh DATASET OUT [SCENES] [EPOCHS] [EVAL_SCENES]
#
# DATASET is a folder of `binpick dataset generate --spec config/dataset-train.yaml`; the
# subset is its first SCENES piles (default 200) with every view, linked into OUT/subset.
# Variants: paper (config/granet.yaml as shipped), view (normalised view targets), dov (value
# classes from object quantiles), tilt (approaches within 90 deg of straight down), all.
# Each trains for EPOCHS (default 2, the learning rate constant) into OUT/<variant> and is
# evaluated on the first EVAL_SCENES (default 10) scenes of scenes/seen.yaml into
# OUT/eval-<variant>; an interrupted run resumes (training from its last epoch, finished
# evaluations are kept). Prints a table of the validation loss and AP per variant.
set -euo pipefail

dataset=${1:?usage: scripts/granet-ablation.sh DATASET OUT [SCENES] [EPOCHS] [EVAL_SCENES]}
out=${2:?usage: scripts/granet-ablation.sh DATASET OUT [SCENES] [EPOCHS] [EVAL_SCENES]}
scenes=${3:-200}
epochs=${4:-2}
eval_scenes=${5:-10}
repo=$(cd "$(dirname "$0")/.." && pwd)
binpick=${BINPICK:-$repo/target/release/binpick}
[ -x "$binpick" ] || { echo "no $binpick: cargo build --release first (or set BINPICK)" >&2; exit 1; }
[ -f "$dataset/dataset.json" ] || { echo "$dataset holds no dataset.json" >&2; exit 1; }

mkdir -p "$out/subset"
cp "$dataset/dataset.json" "$out/subset/"
for ((i = 0; i < scenes; i++)); do
    for sample in "$dataset"/train-pile-$(printf %03d "$i")-v*.bpds; do
        [ -f "$sample" ] || { echo "missing samples of train-pile-$(printf %03d "$i") in $dataset" >&2; exit 1; }
        ln -sf "$(realpath "$sample")" "$out/subset/"
    done
done

# One config file per variant: the shipped one with the option switched.
variant_config() {
    local name=$1 file=$out/config-$1.yaml
    local view=paper dov=paper tilt=null
    case $name in
        view) view=normalised ;;
        dov) dov=object_quantiles ;;
        tilt) tilt=90.0 ;;
        all) view=normalised dov=object_quantiles tilt=90.0 ;;
    esac
    sed -e "s/^\(  view_targets: \)paper/\1$view/" -e "s/^\(  value_classes_from: \)paper/\1$dov/" \
        -e "s/^\(  max_tilt_deg: \)null/\1$tilt/" "$repo/config/granet.yaml" > "$file"
    echo "$file"
}

variants=(paper view dov tilt all)
for v in "${variants[@]}"; do
    config=$(variant_config "$v")
    "$binpick" train --config "$config" --dataset "$out/subset" --out "$out/$v" --epochs "$epochs" \
        --late-from "$epochs" --eval-limit 0
    [ -f "$out/eval-$v/table.json" ] ||
        "$binpick" eval --predictor granet --model "$out/$v" --scenes "$repo/scenes/seen.yaml" \
            --limit "$eval_scenes" --out "$out/eval-$v"
done

python3 - "$out" "${variants[@]}" <<'EOF'
import json, sys
out, variants = sys.argv[1], sys.argv[2:]
print("| variant | validation loss (last epoch) | AP | AP_0.8 | AP_0.4 |")
print("|---|---:|---:|---:|---:|")
for v in variants:
    history = json.load(open(f"{out}/{v}/history.json"))
    table = json.load(open(f"{out}/eval-{v}/table.json"))
    seen = next(r for r in table["rows"] if r["split"] == "seen")["summary"]
    ap = [100 * seen[k] for k in ("ap", "ap_08", "ap_04")]
    print(f"| {v} | {history[-1]['validation']['total']:.4f} | {ap[0]:.2f} | {ap[1]:.2f} | {ap[2]:.2f} |")
EOF
