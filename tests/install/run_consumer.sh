#!/usr/bin/env bash
# cmake --install into a temporary prefix, then a consumer program built
# against it with find_package(tpdm) and with pkg-config; both run.
# Usage: run_consumer.sh BUILD_DIR SOURCE_DIR MESH
set -euo pipefail
build="$1" source="$2" mesh="$3"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
test -f "$prefix/include/tpdm/tpdm.hpp"
test -f "$prefix/lib/cmake/tpdm/tpdmConfig.cmake"
test -f "$prefix/lib/pkgconfig/tpdm.pc"
test -x "$prefix/bin/tpdm"
# Internals are not installed.
! test -e "$prefix/include/tpdm/ball_walk.hpp"
cmake -S "$source/tests/install" -B "$prefix/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$prefix/configure.log"
cmake --build "$prefix/consumer" > "$prefix/build.log"
cmake_out="$("$prefix/consumer/consumer" "$mesh")"
PKG_CONFIG_PATH="$prefix/lib/pkgconfig" g++ -O1 "$source/tests/install/consumer.cpp" -o "$prefix/pc_consumer" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs tpdm)
pc_out="$("$prefix/pc_consumer" "$mesh")"
echo "find_package: $cmake_out"
echo "pkg-config:   $pc_out"
# The same numbers both ways; identity is 0, the noisy copy is not.
[ "$cmake_out" = "$pc_out" ]
read -r version same noisy <<< "$cmake_out"
[ "$same" = "0" ]
[ "$noisy" != "0" ]
"$prefix/bin/tpdm" --version | grep -q "tpdm $version"
# The installed command finds its demo mesh.
"$prefix/bin/tpdm" demo --json | grep -q '"smooth"'
