#!/bin/bash
# Compiles comparePartitioners.cpp against a build tree's libraries (needs libmetis-dev and
# libscotch-dev) and runs it on each CASE (a polyMesh case) for N parts.
# Usage: bench/partitioners/run.sh BUILD_DIR N CASE...
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=$1 n=$2
shift 2
g++ -std=c++20 -O2 -I"$here/../../src" "$here/comparePartitioners.cpp" -o "$build/comparePartitioners" \
    "$build/libpd_decompose.a" "$build/libpd_io.a" "$build/libpd_mesh.a" "$build/libpd_geometry.a" \
    "$build/libpd_core.a" -lmetis -lscotch -lscotcherr -lfmt -lz -fopenmp -lpthread
for c in "$@"; do "$build/comparePartitioners" "$c" "$n"; done
