#!/usr/bin/env bash
# The learning-signal ablation of docs/granet.md ("Ablations"): the CPU-sized GraNet trained
# with each option of its learning signal on the same subset of the training set, then its AP
# on held-out `seen` scenes, all with one binary, the same seed and the same scenes.
#
#   scripts/granet-ablation.sh DATASET OUT [SCENES] [EPOCHS]
#
# DATASET is a folder of `binpick dataset generate --spec config/dataset-train.yaml`; the
# subset is its first SCENES piles (default 200) with every view, linked into OUT/subset.
# Variants: paper (config/granet.yaml with the paper's signal), view (normalised view targets), dov (value
# classes from object quantiles), tilt (approaches within 90 deg of straight down), all, and
# score (dov's classes, the score trained over the labelled view's whole grid).
# Each trains for EPOCHS (default 2, the learning rate constant) into OUT/<variant> and is
# evaluated on the 30 scenes of each of scenes/{seen,similar,novel}.yaml into OUT/eval-<variant>; an interrupted run resumes (training from its last epoch, finished
# evaluations are kept). Prints the validation loss and the AP per split of every variant.
# SEED (default 0) seeds the training runs; VARIANTS (default "paper view dov tilt all") picks
# the variants, e.g. SEED=1 VARIANTS="paper dov" for a second seed of two of them.
set -euo pipefail

dataset=${1:?usage: scripts/granet-ablation.sh DATASET OUT [SCENES] [EPOCHS]}
out=${2:?usage: scripts/granet-ablation.sh DATASET OUT [SCENES] [EPOCHS]}
scenes=${3:-200}
epochs=${4:-2}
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
    local view=paper dov=paper tilt=null score=paper
    case $name in
        view) view=normalised ;;
        dov) dov=object_quantiles ;;
        tilt) tilt=90.0 ;;
        all) view=normalised dov=object_quantiles tilt=90.0 ;;
        score) dov=object_quantiles score=whole_grid ;;
    esac
    sed -e "s/^\(  view_targets: \)[a-z_]*/\1$view/" -e "s/^\(  value_classes_from: \)[a-z_]*/\1$dov/" \
        -e "s/^\(  max_tilt_deg: \)[0-9a-z.]*/\1$tilt/" -e "s/^\(  score_targets: \)[a-z_]*/\1$score/" \
        "$repo/config/granet.yaml" > "$file"
    echo "$file"
}

seed=${SEED:-0}
read -r -a variants <<< "${VARIANTS:-paper view dov tilt all}"
for v in "${variants[@]}"; do
    config=$(variant_config "$v")
    "$binpick" train --config "$config" --dataset "$out/subset" --out "$out/$v" --epochs "$epochs" \
        --late-from "$epochs" --eval-limit 0 --seed "$seed"
    [ -f "$out/eval-$v/table.json" ] ||
        "$binpick" eval --predictor granet --model "$out/$v" --scenes "$repo/scenes/seen.yaml" \
            --scenes "$repo/scenes/similar.yaml" --scenes "$repo/scenes/novel.yaml" --out "$out/eval-$v"
done

python3 - "$out" "${variants[@]}" <<'EOF'
import json, sys
out, variants = sys.argv[1], sys.argv[2:]
print("| variant | validation loss (last epoch) | AP seen | AP similar | AP novel |")
print("|---|---:|---:|---:|---:|")
for v in variants:
    history = json.load(open(f"{out}/{v}/history.json"))
    table = json.load(open(f"{out}/eval-{v}/table.json"))
    ap = {r["split"]: 100 * r["summary"]["ap"] for r in table["rows"] if r["scenes"] > 0}
    cells = " | ".join(f"{ap[s]:.2f}" if s in ap else "-" for s in ("seen", "similar", "novel"))
    print(f"| {v} | {history[-1]['validation']['total']:.4f} | {cells} |")
EOF
