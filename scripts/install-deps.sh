#!/usr/bin/env bash
# Installs the Debian 12 packages c3reg builds with, skipping what is already there (README says why each is needed).
set -euo pipefail
packages=(
  build-essential cmake git pkg-config
  libeigen3-dev        # linear algebra: poses, CMA-ES
  libembree-dev        # CPU raycasting (the renderer plugin)
  libopencv-dev        # Canny, Gaussian blur, image codecs; videoio with FFMPEG (sequence.video: mp4, avi, mkv)
  libopencv-dnn-dev    # the onnx depth estimator: a depth network run in-process (libopencv-dev pulls it in too)
  libyaml-cpp-dev      # configs and results, with line numbers for errors
  libtinyobjloader-dev # Wavefront OBJ parsing
  libmeshoptimizer-dev # simplified meshes for the coarse registration stages (fewer BVH levels per ray)
  libopenexr-dev       # lossless float ground truth (rendergt --exr)
  libnlopt-dev         # the nlopt optimizer plugin (BOBYQA, Nelder-Mead, CRS, ...)
  libceres-dev         # the ceres optimizer plugin (L-BFGS/BFGS line search, the polish after CMA-ES)
  libcli11-dev         # command-line parsing
  nlohmann-json3-dev   # JSON: nerfstudio's transforms.json (c3reg export nerfstudio)
  zlib1g-dev           # CRC-32 fingerprints of rendergt's inputs, so a resume refuses a changed mesh or pose log
  xvfb xauth           # a virtual X server, so the test suite can open c3reg align's window
  catch2               # the test suite
  python3-numpy python3-yaml  # python/c3reg_io, the Python reader of every output (and its ctest test)
  python3-opencv       # its PNG/TIFF decoder: 16-bit RGB TIFFs as stored, by the OpenCV the C++ side writes with
  python3-onnx         # the tiny ONNX models of the onnx depth estimator's tests (tests/onnx/make_test_models.py)
  python3-torch        # training the depth network and exporting it to ONNX (python/depth_net, make train-depth)
  clang libclang-rt-14-dev libomp-dev  # the fuzz harnesses (tests/fuzz): clang's libFuzzer runtime, its OpenMP
  slurm-wlm munge      # c3reg sweep --slurm's test: a single-node cluster on localhost (scripts/slurm-local.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
