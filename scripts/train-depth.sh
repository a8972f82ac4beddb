#!/usr/bin/env bash
# Trains c3reg's depth network from scratch, as the shipped model (plugins/depth/onnx/models/) was trained: the
# pairs of python/depth_net/recipe.py made by c3reg synth, the seeded pix2pix training, the ONNX export, and its
# scores on the held-out texture and the unseen meshes. Run by `make train-depth`. Same seed, same machine type:
# the same weights (the test suite checks that on a tiny run).
set -euo pipefail
BUILD=${BUILD:-build}
OUT=${OUT:-$BUILD/depth_net}
SEED=${SEED:-1}
STEPS=${STEPS:-4000}
# Debian's python3-torch lives in /usr/bin/python3's packages, not in another python3 that may come first on PATH.
PYTHON=${PYTHON:-/usr/bin/python3}
HERE=$(cd "$(dirname "$0")/.." && pwd)
"$PYTHON" "$HERE/python/depth_net/make_dataset.py" "$BUILD/bin/c3reg" "$OUT/data" --jobs "${JOBS:-2}"
"$PYTHON" "$HERE/python/depth_net/train.py" "$OUT/data" "$OUT/model" --steps "$STEPS" --seed "$SEED"
"$PYTHON" "$HERE/python/depth_net/evaluate.py" "$OUT/model/depth_pix2pix.onnx" "$OUT/data" --out "$OUT/model/metrics.yaml"
echo "to ship it: cp $OUT/model/{depth_pix2pix.onnx,training.yaml,metrics.yaml} $HERE/plugins/depth/onnx/models/"
