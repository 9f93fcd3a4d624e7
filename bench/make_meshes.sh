#!/bin/bash
# Makes the benchmark meshes: Gmsh unit cubes (test/integration/geometry/cube.geo) of about
# 3k (bench/busy_bench.py only), 40k, 300k and 2.3M tets, each as .msh 2.2 ASCII (what
# gmshToFoam reads) and the same mesh re-saved as .msh 4.1 binary.  Meshing 2.3M tets takes minutes, so the files are cached in
# bench/cache/ (gitignored) and only made when missing.  Usage: bench/make_meshes.sh [name...]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
geo="$here/../test/integration/geometry/cube.geo"
cache="$here/cache"
mkdir -p "$cache"
# name and mesh size (tets ~ 4.9 / size^3 with Gmsh's default 3D algorithm)
declare -A sizes=([3k]=0.118 [40k]=0.0487 [300k]=0.0254 [2300k]=0.0128)
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(40k 300k 2300k)
for n in "${names[@]}"; do
    s=${sizes[$n]}
    m22="$cache/cube_$n.msh22.msh"
    m41="$cache/cube_$n.msh41b.msh"
    if [ ! -s "$m22" ]; then
        echo "meshing cube_$n (size $s)"
        gmsh -3 "$geo" -setnumber size "$s" -format msh22 -o "$cache/tmp22_$n.msh" > "$cache/cube_$n.gmsh.log" 2>&1
        mv "$cache/tmp22_$n.msh" "$m22"
    fi
    if [ ! -s "$m41" ]; then
        # The same mesh re-saved, so both formats hold identical nodes and elements.
        gmsh "$m22" -0 -format msh41 -bin -o "$cache/tmp41_$n.msh" > /dev/null 2>&1
        mv "$cache/tmp41_$n.msh" "$m41"
    fi
done
