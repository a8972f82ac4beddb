#!/usr/bin/env bash
# The paper's depth-domain path from colour alone: a phantom and a sequence in the texture the shipped network never
# saw (heldout), the network's depth for every frame (c3reg depth, the onnx plugin's shipped model), registration
# from that depth instead of the sequence's depth/ folder, its error against the hidden truth, and the ground truth
# rendered at the result. Run by `make demo-depth`.
set -euo pipefail
BUILD=${BUILD:-build}
OUT=${OUT:-demo-depth-out}
SEED=${SEED:-1}
C3REG="$BUILD/bin/c3reg"
NETWORK=(--set depth_estimator.plugin=onnx)  # the shipped model is the plugin's default
mkdir -p "$OUT"
"$C3REG" synth phantom --out "$OUT/phantom.obj" --seed "$SEED" --overwrite
"$C3REG" synth sequence --mesh "$OUT/phantom.obj" --trajectory moderate --frames ${FRAMES:-60} --scale 0.5 \
  --texture heldout --true-depth --out "$OUT/sequence" --seed "$SEED" --overwrite
echo
echo "== the network's depth for every frame (colour in, mm out) =="
"$C3REG" depth "$OUT/sequence/config.yaml" "${NETWORK[@]}" --out "$OUT/network-depth" --overwrite
echo
echo "== registration from the network's depth =="
"$C3REG" register "$OUT/sequence/config.yaml" "${NETWORK[@]}" --out "$OUT/registration" --overwrite
{
  echo "# c3reg evaluate registration/result.yaml --gt sequence/gt.yaml --initial (deg, mm): registered from the"
  echo "# shipped network's depth of colour frames in a texture it never saw."
  "$C3REG" evaluate "$OUT/registration/result.yaml" --gt "$OUT/sequence/gt.yaml" --initial
} > "$OUT/errors.yaml.partial"
mv "$OUT/errors.yaml.partial" "$OUT/errors.yaml"
grep -v '^#' "$OUT/errors.yaml"
echo
echo "== ground truth for every frame at the registered transform =="
"$C3REG" rendergt "$OUT/sequence/config.yaml" --transform "$OUT/registration/result.yaml" --out "$OUT/rendergt" \
  --overwrite --quiet
"$C3REG" report "$OUT/registration" --overwrite
echo "wrote $OUT: network-depth/ (the network's frames), registration/ (result.yaml, report.html), rendergt/, errors.yaml"
