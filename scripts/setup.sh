#!/usr/bin/env bash
# Installs usolver's build and run dependencies from Debian 12 packages. Idempotent: does
# nothing when everything is already there.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libtorch-dev libopenblas0-openmp
  libzmq3-dev cppzmq-dev
  libflatbuffers-dev flatbuffers-compiler flatbuffers-compiler-dev
  libeigen3-dev libconcurrentqueue-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev libspdlog-dev nlohmann-json3-dev
  zlib1g-dev chromium fonts-dejavu-core
  libwebsocketpp-dev libasio-dev
  python3-zmq python3-flatbuffers python3-numpy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm installs usolver-view's three.js at build. A Node.js that brings its own npm (NodeSource's)
# conflicts with Debian's npm package, so the command is what counts.
command -v npm > /dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all dependencies are installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  sudo=""
elif command -v sudo >/dev/null 2>&1; then
  sudo="sudo"
else
  echo "setup: these Debian packages are missing: ${missing[*]}" >&2
  echo "setup: you are not root and sudo is not available; ask an administrator to run:" >&2
  echo "  apt-get install -y ${missing[*]}" >&2
  exit 1
fi
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
