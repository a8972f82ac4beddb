#!/usr/bin/env bash
# The main job on a fresh machine: a procedural phantom, a moderate synthetic sequence with a hidden ground truth,
# registration from the perturbed start, the error before and after (the paper's equation 8, also kept in
# errors.yaml), and the dataset step: C3VD-format ground truth for every frame at the registered transform, and an
# HTML page about each (c3reg report).
# It ends by writing README.md in the output folder: one line for each file and folder there.
set -euo pipefail
BUILD=${BUILD:-build}
OUT=${OUT:-demo-out}
SEED=${SEED:-1}
C3REG="$BUILD/bin/c3reg"
mkdir -p "$OUT"
start=$(date +%s)
"$C3REG" synth phantom --out "$OUT/phantom.obj" --seed "$SEED" --overwrite
"$C3REG" synth sequence --mesh "$OUT/phantom.obj" --trajectory moderate --frames ${FRAMES:-100} \
  --out "$OUT/sequence" --seed "$SEED" --overwrite
"$C3REG" register "$OUT/sequence/config.yaml" --out "$OUT/registration" --overwrite
echo
echo "== error against the hidden ground truth (before = initial transform, after = registered) =="
# Through a temporary file, so a failed evaluation leaves no half-written errors.yaml.
{
  echo "# c3reg evaluate registration/result.yaml --gt sequence/gt.yaml --initial: initial_* is the error of the"
  echo "# perturbed start, the others of the registered transform (rotation in deg, translation and mTRE in mm)."
  "$C3REG" evaluate "$OUT/registration/result.yaml" --gt "$OUT/sequence/gt.yaml" --initial
} > "$OUT/errors.yaml.partial"
mv "$OUT/errors.yaml.partial" "$OUT/errors.yaml"
grep -v '^#' "$OUT/errors.yaml"
echo
echo "== ground truth for every frame at the registered transform =="
"$C3REG" rendergt "$OUT/sequence/config.yaml" --transform "$OUT/registration/result.yaml" --out "$OUT/rendergt" \
  --overwrite
echo
echo "== pages to read: the registration and its ground truth =="
"$C3REG" report "$OUT/registration" --overwrite
"$C3REG" report "$OUT/rendergt" --overwrite

# What a file or folder of the demo's output is, by its path under $OUT (per-frame files as NNNN_...); "" = not
# described here, which the README then says, so a new output of a command shows up rather than go unlisted.
describe() {
  case "$1" in
    .c3reg-output|*/.c3reg-output) echo "the marker of a folder c3reg wrote (--overwrite replaces only such folders)" ;;
    errors.yaml) echo "the error before (initial_*) and after registering, against the hidden truth: c3reg evaluate" ;;
    phantom.obj) echo "the procedural colon phantom (Wavefront OBJ, mm): c3reg synth phantom" ;;
    phantom.*) echo "the phantom's companion file from c3reg synth phantom" ;;
    sequence) echo "the synthetic recording, laid out as a C3VD sequence: c3reg synth sequence" ;;
    sequence/config.yaml) echo "the sequence's config: camera, hand-eye X, perturbed initial_transform, registration" ;;
    sequence/gt.yaml) echo "the hidden ground-truth model transform (registration never reads it)" ;;
    sequence/pose.txt) echo "the robot pose log, time and 16 values column-major a line (s, mm)" ;;
    sequence/mask.png) echo "the scope mask (non-zero = image)" ;;
    sequence/rgb) echo "the video frames, NNNN.png" ;;
    sequence/depth) echo "the target depth the registration reads (the files depth estimator), NNNN.png, 16-bit" ;;
    registration) echo "the registration's output: c3reg register" ;;
    registration/result.yaml) echo "the registered transform, how it was found, quality report, resolved config" ;;
    registration/generations.csv) echo "the optimizer's trace, one row per generation of every stage" ;;
    registration/frame_scores.csv) echo "the alignment score of every frame at the result" ;;
    registration/frame_scores.png) echo "the same scores plotted over the frames, keyframes marked" ;;
    registration/report.html) echo "one page to read: verdict, transform, stages, convergence, overlays: c3reg report" ;;
    rendergt/report.html) echo "one page to read: coloured depth, normals, flow, occlusion previews: c3reg report" ;;
    registration/overlays) echo "per keyframe, target and rendered edges at the initial and final transform (PNG)" ;;
    rendergt) echo "C3VD-format ground truth for every frame at the registered transform: c3reg rendergt" ;;
    rendergt/NNNN_depth.tiff) echo "per frame: z-depth, 16-bit TIFF (C3VD's scale)" ;;
    rendergt/NNNN_normals.tiff) echo "per frame: surface normals in the camera frame, 16-bit TIFF" ;;
    rendergt/NNNN_flow.tiff) echo "per frame after the first: optical flow from the frame before, 16-bit TIFF" ;;
    rendergt/NNNN_occlusion.png) echo "per frame: 255 where the surface hides another part of the mesh within 100 mm" ;;
    rendergt/NNNN_diffuse.png) echo "per frame: a Lambertian render with the light at the camera" ;;
    rendergt/pose.txt) echo "the camera pose of every frame in the model's frame (C3VD's pose file)" ;;
    rendergt/rendergt.yaml) echo "what was rendered from which inputs (fingerprints, for a resume), version, machine" ;;
    rendergt/coverage.yaml) echo "how much of the mesh the frames saw" ;;
    rendergt/coverage_mesh.*) echo "the mesh coloured by what the frames saw" ;;
    rendergt/coverage_texture.png) echo "the coverage mesh's texture" ;;
    *) echo "" ;;
  esac
}
# The entries under folder $1 (relative to $OUT; "" = $OUT itself), per-frame files collapsed to one NNNN_... line.
entries() {
  (cd "$OUT/$1" && ls -1A) | sed -E 's/^[0-9]{4,}_/NNNN_/' | grep -Ev '^(README\.md|.*\.partial)$' | sort -u
}
readme_line() {
  local text
  text=$(describe "$1")
  if [ -z "$text" ]; then
    text="(not described by scripts/demo.sh: a newer output of the command that made its folder)"
    echo "demo: $OUT/$1 is not described in README.md; add it to describe() in scripts/demo.sh" >&2
  fi
  echo "$2- \`$(basename "$1")\`: $text"
}
{
  echo "# $OUT: what \`make demo\` (scripts/demo.sh) made"
  echo
  echo "Seed $SEED, $(ls "$OUT/sequence/rgb" | wc -l) frames. One line for each file and folder; a folder's"
  echo "per-frame files are one line (NNNN = the frame's index). The sequence's own folders hold one file a frame."
  echo
  echo "- \`README.md\`: this file, written by scripts/demo.sh from what the folder holds"
  for top in $(entries ""); do
    readme_line "$top" ""
    case "$top" in
      registration|rendergt|sequence)
        for sub in $(entries "$top"); do readme_line "$top/$sub" "  "; done ;;
    esac
  done
} > "$OUT/README.md.partial"
mv "$OUT/README.md.partial" "$OUT/README.md"
echo "demo took $(( $(date +%s) - start )) s on $(nproc) cores; overlays in $OUT/registration/overlays/, ground truth in $OUT/rendergt/"
echo "what each output is: $OUT/README.md; the errors before and after: $OUT/errors.yaml; pages to read:"
echo "$OUT/registration/report.html, $OUT/rendergt/report.html"
