#!/usr/bin/env bash
# Copies the header-only dependencies of usolver-train (Eigen, nlohmann-json, CLI11, spdlog, fmt)
# from this Debian machine into DIR, for a trainer-only build on a machine without them:
#   scripts/trainer_headers.sh build-trainer-headers
#   cmake -S . -B build-trainer -DUSOLVER_TRAINER_ONLY=ON -DUSOLVER_HEADER_DIR=$PWD/build-trainer-headers \
#     -DCMAKE_PREFIX_PATH="$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)')"
#   cmake --build build-trainer -j --target usolver-train
set -euo pipefail
dest=${1:?usage: scripts/trainer_headers.sh DIR}
mkdir -p "$dest"
for d in eigen3 nlohmann CLI spdlog fmt; do
  [ -d "/usr/include/$d" ] || { echo "trainer_headers: /usr/include/$d is missing (scripts/setup.sh installs it)" >&2; exit 1; }
  rm -rf "${dest:?}/$d"
  cp -r "/usr/include/$d" "$dest/$d"
done
echo "trainer_headers: $(du -sh "$dest" | cut -f1) of headers in $dest"
