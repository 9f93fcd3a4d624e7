#!/usr/bin/python3
"""polyDual against the OpenFOAM pipeline on extruded slabs: the cylinder tutorial's meshes.

Usage: bench/slab_bench.py [--bin DIR] [--vs DIR [--vs-label NAME]] [--repeat 5] [--out bench/SLAB.md]

A 2-D case in OpenFOAM is a slab one cell thick, and its tet mesh (a triangle mesh extruded in
one layer, each prism cut into 3 tets) is the hardest class for the quality stage: most of its
dual faces start above 40 deg, where a CAD part's few do. The meshes are
tutorials/cylinder/cylinder.geo's: poly15k and poly25k (the tutorial's, 1 mm thick) and
slab91k (h = t = 0.25 mm, 91k dual cells). Each runs, round-robin, under /usr/bin/time -v
(run_bench.timed): polyDual at its default and at -qualityTarget 60 (the default until session
20), the build --vs (an earlier one, at its default) if given, and gmshToFoam + polyDualMesh 60.
The table gives the median wall time and peak memory, and checkMesh's verdict and max / average
non-orthogonality of each dual. Writes the Markdown table to --out.
"""
import argparse
import datetime
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import run_bench  # noqa: E402  (timed, machine, load, median; its WORK directory)

GEO = os.path.join(ROOT, "tutorials", "cylinder", "cylinder.geo")
SLAB_CACHE = os.path.join(run_bench.CACHE, "slab")
# name: (h, t) in metres
MESHES = {"poly15k": (0.629e-3, 1e-3), "poly25k": (0.482e-3, 1e-3), "slab91k": (0.25e-3, 0.25e-3)}


def mesh_file(name):
    path = os.path.join(SLAB_CACHE, name + ".msh")
    if not os.path.exists(path):
        os.makedirs(SLAB_CACHE, exist_ok=True)
        h, t = MESHES[name]
        subprocess.run(["gmsh", "-3", GEO, "-setnumber", "h", str(h), "-setnumber", "t", str(t),
                        "-o", path + ".tmp.msh"], check=True, capture_output=True)
        os.rename(path + ".tmp.msh", path)
    return path


def check_mesh(case):
    """(Mesh OK?, max, average non-orthogonality) from OpenFOAM's checkMesh."""
    p = subprocess.run(["bash", "-c", ". %s && checkMesh -case %s" % (run_bench.OPENFOAM_ENV, case)],
                       capture_output=True, text=True)
    m = re.search(r"Mesh non-orthogonality Max: ([\d.]+) average: ([\d.]+)", p.stdout)
    ok = re.search(r"^Mesh OK\.", p.stdout, re.M) is not None
    return ok, float(m.group(1)) if m else None, float(m.group(2)) if m else None


def openfoam_run(case, msh):
    """gmshToFoam then polyDualMesh 60, timed apart and summed (as run_bench does)."""
    shutil.rmtree(case, ignore_errors=True)
    run_bench.pdtest.ensure_system(case)
    convert = run_bench.timed("gmshToFoam -case %s %s" % (case, msh), openfoam=True)
    dual = run_bench.timed("polyDualMesh -case %s 60 -overwrite" % case, openfoam=True)
    return {"wall": convert["wall"] + dual["wall"], "rss": max(convert["rss"], dual["rss"]),
            "stdout": ""}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.environ.get("POLYDUAL_BIN", os.path.join(ROOT, "build")))
    ap.add_argument("--vs", help="a second build directory, run at its default")
    ap.add_argument("--vs-label", default="--vs build", help="its name in the table (e.g. a commit)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default=os.path.join(HERE, "SLAB.md"))
    args = ap.parse_args()
    os.makedirs(run_bench.WORK, exist_ok=True)
    configs = [("polyDual", [os.path.join(args.bin, "polyDual")]),
               ("polyDual -qualityTarget 60", [os.path.join(args.bin, "polyDual"), "-qualityTarget", "60"])]
    if args.vs:
        configs.append((args.vs_label, [os.path.join(args.vs, "polyDual")]))
    configs.append(("gmshToFoam + polyDualMesh 60", None))
    runs = {}
    for _ in range(args.repeat):
        for name in MESHES:
            msh = mesh_file(name)
            for label, command in configs:
                case = os.path.join(run_bench.WORK, "slab-%s-%d" % (name, configs.index((label, command))))
                if command is None:
                    r = openfoam_run(case, msh)
                else:
                    shutil.rmtree(case, ignore_errors=True)
                    r = run_bench.timed(command[:1] + [msh, "-case", case] + command[1:])
                runs.setdefault((name, label), []).append(r)
    rows = []
    for name in MESHES:
        for i, (label, _) in enumerate(configs):
            case = os.path.join(run_bench.WORK, "slab-%s-%d" % (name, i))
            ok, worst, average = check_mesh(case)
            rs = runs[(name, label)]
            rows.append("| %s | %s | %.2f | %.0f | %s | %s | %s |" % (
                name, label, run_bench.median(rs, "wall"), run_bench.median(rs, "rss"),
                "OK" if ok else "fails", "%.2f" % worst if worst else "", "%.2f" % average if average else ""))
    head = subprocess.run(["git", "-C", ROOT, "log", "-1", "--format=%h %s"], capture_output=True,
                          text=True).stdout.strip()
    with open(args.out, "w") as f:
        f.write("# polyDual on extruded slabs (the cylinder tutorial's meshes)\n\n")
        f.write("Made by `bench/slab_bench.py --repeat %d%s` on %s, load %s, %s.  \n" % (
            args.repeat, " --vs DIR --vs-label '%s'" % args.vs_label if args.vs else "", run_bench.machine(), " ".join(run_bench.load()),
            datetime.date.today().isoformat()))
        f.write("Repository HEAD `%s`. Medians of %d runs, round-robin; checkMesh (OpenFOAM v1912) on "
                "each dual.\n\n" % (head[:100], args.repeat))
        f.write("| mesh | run | wall (s) | peak memory (MB) | checkMesh | max non-orth. (deg) | "
                "average (deg) |\n|---|---|---|---|---|---|---|\n")
        f.write("\n".join(rows) + "\n")
    print(open(args.out).read())


if __name__ == "__main__":
    main()
