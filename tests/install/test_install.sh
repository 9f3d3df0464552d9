#!/usr/bin/env bash
# Installs the build into a temporary prefix, moves the prefix, then checks what a user of the
# package relies on: libusolver.so and the tools that run no LibTorch network link none; a C host (pkg-config) and a CMake consumer
# (find_package(usolver)) build and run against it with the default model; the installed tools
# find their models; `cpack -G DEB` makes a package holding it all.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/first" > "$work/install.log"
mv "$work/first" "$work/moved"
p=$work/moved
if ldd "$p/lib/libusolver.so" | grep -i torch; then
  echo "FAIL: libusolver.so links LibTorch"; exit 1
fi
echo "ldd libusolver.so: $(ldd "$p/lib/libusolver.so" | awk '{print $1}' | tr '\n' ' ')"
# Everything that never runs a LibTorch network links none (issue 29 item 1): only train, eval,
# compare, solve and report (and libusolver_window.so, loaded for a window model) may.
for tool in live replay record listen proxy keygen calibrate data ingest vmc view; do
  [ -x "$p/bin/usolver-$tool" ] || { echo "FAIL: usolver-$tool not installed"; exit 1; }
  if ldd "$p/bin/usolver-$tool" | grep -i torch; then
    echo "FAIL: usolver-$tool links LibTorch"; exit 1
  fi
done
echo "torch-free: libusolver.so, usolver-{live,replay,record,listen,proxy,keygen,calibrate,data,ingest,vmc,view}"
# The receiver takes the wire code from the one shared libusolver_wire.so beside it (issue 29), not
# a copy of its own, and from the moved prefix.
ldd "$p/lib/libusolver_receiver.so" | grep -q "libusolver_wire.so.0 => $p/lib/" || {
  echo "FAIL: libusolver_receiver.so does not link $p/lib/libusolver_wire.so"; ldd "$p/lib/libusolver_receiver.so"; exit 1; }
if nm -C --defined-only "$p/lib/libusolver_receiver.so" 2>/dev/null | grep -q " [Tt] usolver::decode("; then
  echo "FAIL: libusolver_receiver.so carries its own copy of the wire codecs"; exit 1
fi
cc -std=c99 -Wall -Werror -o "$work/host" "$src/tests/install/host.c" \
  $(PKG_CONFIG_PATH="$p/lib/pkgconfig" pkg-config --cflags --libs usolver) -Wl,-rpath,"$p/lib"
"$work/host" "$p/"
"$work/host" "$p/" "$p/share/usolver/models/usolver-cmu41.safetensors"
mkdir "$work/alone" && cp -P "$p"/lib/libusolver.so* "$work/alone/"
cc -std=c99 -o "$work/host-alone" "$src/tests/install/host.c" -I"$p/include" -L"$work/alone" -lusolver -Wl,-rpath,"$work/alone"
"$work/host-alone" "$p/" "$p/share/usolver/models/usolver-cmu41.safetensors" missing
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$p" -DCMAKE_BUILD_RPATH="$p/lib" > "$work/consumer.log"
cmake --build "$work/consumer" > "$work/consumer-build.log" || { cat "$work/consumer-build.log"; exit 1; }
"$work/consumer/consumer"
"$p/bin/usolver-solve" "$p/share/usolver/data/cmu_01_01.c3d" -o "$work/solved.csv" 2> "$work/solve.log" || true
grep -q "$p/share/usolver/models/usolver-cmu41.safetensors" "$work/solve.log" || { echo "FAIL: usolver-solve did not run the installed model"; cat "$work/solve.log"; exit 1; }
[ -s "$work/solved.csv" ] || { echo "FAIL: no CSV"; cat "$work/solve.log"; exit 1; }
echo "usolver-solve from the moved prefix: $(wc -l < "$work/solved.csv") CSV lines"
# usolver-calibrate (torch-free) is guided by the installed streaming model (docs/calibration.md).
"$p/bin/usolver-calibrate" "$p/share/usolver/data/cmu_01_01.c3d" -o "$work/actor.json" --end 600 > /dev/null 2> "$work/calibrate.log" || {
  echo "FAIL: usolver-calibrate from the moved prefix"; cat "$work/calibrate.log"; exit 1; }
grep -q "$p/share/usolver/models/usolver-cmu41-stream.safetensors streams guide" "$work/calibrate.log" || {
  echo "FAIL: usolver-calibrate was not guided by the installed streaming model"; cat "$work/calibrate.log"; exit 1; }
echo "usolver-calibrate from the moved prefix: guided by its streaming model"
# The receivers: usolver-view's page (three.js was installed at build, nothing is fetched at run time)
# and the Python package, importable from the moved prefix.
for f in share/usolver/view/index.html share/usolver/view/three.module.js share/usolver/view/addons/controls/OrbitControls.js; do
  [ -s "$p/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
PYTHONPATH="$p/lib/python3/dist-packages" /usr/bin/python3 -c 'import usolver; usolver.Receiver("tcp://127.0.0.1:1").close()' ||
  { echo "FAIL: import usolver from the installed prefix"; exit 1; }
echo "receivers: usolver-view's page and import usolver from the moved prefix"
(cd "$build" && cpack -G DEB -B "$work/deb" > "$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/deb/*.deb)
dpkg-deb -c "$deb" > "$work/deb.txt"
for f in ./usr/lib/libusolver.so ./usr/include/usolver.h ./usr/bin/usolver-live ./usr/bin/usolver-proxy ./usr/bin/usolver-keygen ./usr/share/usolver/models/usolver-cmu41-stream.safetensors ./usr/lib/cmake/usolver/usolverConfig.cmake ./usr/lib/pkgconfig/usolver.pc ./usr/lib/python3/dist-packages/usolver/receiver.py ./usr/lib/python3/dist-packages/usolver/wire/PoseFrame.py ./usr/share/usolver/blender/usolver-blender.zip ./usr/share/usolver/blender/record.py ./usr/share/usolver/blender/usolver_blender/usolver/__init__.py ./usr/bin/usolver-vmc ./usr/bin/usolver-view; do
  grep -q " $f" "$work/deb.txt" || { echo "FAIL: $f not in $(basename "$deb")"; exit 1; }
done
echo "$(basename "$deb"): $(du -h "$deb" | cut -f1), depends: $(dpkg-deb -f "$deb" Depends | cut -c1-200)"
echo "install test passed"
