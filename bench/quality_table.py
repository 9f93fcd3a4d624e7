#!/usr/bin/python3
"""Writes bench/QUALITY.md's corpus table from two test/cad/sweep.py results files: polyDual
without the quality stage (-qualityTarget 0, or a binary from before it) and with it (default),
with OpenFOAM's gmshToFoam + polyDualMesh 30 figures that sweep.py records beside them.

    /usr/bin/python3 bench/quality_table.py BEFORE.json AFTER.json > bench/QUALITY.md
"""
import json
import statistics
import sys


def load(path):
    doc = json.load(open(path))
    return doc, {r["mesh"]: r for r in doc["results"]}


def figures(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None]
    return (max(values), statistics.median(values)) if values else (None, None)


def fmt(pair, digits=1):
    worst, median = pair
    return "-" if worst is None else f"{worst:.{digits}f} / {median:.{digits}f}"


def main():
    before_doc, before = load(sys.argv[1])
    after_doc, after = load(sys.argv[2])
    classes = sorted({r["class"] for r in after.values()})
    print("# Dual quality: the quality stage (issue 18)\n")
    print(f"Made by `bench/quality_table.py {sys.argv[1]} {sys.argv[2]}` from two `test/cad/sweep.py` "
          f"runs of the 360-mesh CAD corpus (before: {before_doc['date']}, `{before_doc['bin']}`; "
          f"after: {after_doc['date']}, `{after_doc['bin']}`). Figures are OpenFOAM `checkMesh`'s "
          "(plain, v1912). Before = polyDual valid but without the quality stage; after = the default "
          "(`-qualityTarget 40 -qualityShrink 0.05 -qualitySweeps 4` since session 20; 60 before); pDM30 = `gmshToFoam` + `polyDualMesh 30` on the same "
          "mesh, over the meshes where it passes checkMesh (it fails or loses volume on others).\n")
    print("Each cell: worst / median over the class's meshes.\n")
    print("| class | meshes | max non-orth before | after | pDM30 | avg non-orth before | after | max skewness before | after |")
    print("|---|---:|---|---|---|---|---|---|---|")
    for c in classes + ["**all**"]:
        ids = [m for m in after if c == "**all**" or after[m]["class"] == c]
        b = [before[m] for m in ids if m in before]
        a = [after[m] for m in ids]
        of = [dict(r["openfoam"]) for r in a if (r.get("openfoam") or {}).get("pass")]
        print(f"| {c} | {len(ids)} | {fmt(figures(b, 'maxNonOrth'))} | {fmt(figures(a, 'maxNonOrth'))} | "
              f"{fmt(figures(of, 'maxNonOrth'))} | {fmt(figures(b, 'avgNonOrth'), 2)} | "
              f"{fmt(figures(a, 'avgNonOrth'), 2)} | {fmt(figures(b, 'maxSkewness'), 2)} | "
              f"{fmt(figures(a, 'maxSkewness'), 2)} |")
    above = lambda rows, t: sum(1 for r in rows if r["maxNonOrth"] > t)
    a, b = list(after.values()), list(before.values())
    print()
    print(f"Meshes above 60 deg: {above(b, 60)} before, {above(a, 60)} after; above 65: {above(b, 65)} -> "
          f"{above(a, 65)}; above 69: {above(b, 69)} -> {above(a, 69)}. polyDual passes "
          f"{sum(1 for r in a if r['pass'])} of {len(a)} after (volume exact, boundary kept).")
    worse = sorted((r["mesh"], r["maxNonOrth"], r["openfoam"]["maxNonOrth"]) for r in a
                   if (r.get("openfoam") or {}).get("pass") and r["maxNonOrth"] > r["openfoam"]["maxNonOrth"])
    print(f"\nMeshes where both pass and polyDual's max is above pDM30's: {len(worse)}"
          + "".join(f"; {m} {x:.1f} vs {y:.1f}" for m, x, y in worse) + ".")


if __name__ == "__main__":
    main()
