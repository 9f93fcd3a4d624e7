#!/usr/bin/python3
"""polyDual -decompose 8 against polyDual followed by decomposePar (hierarchical 2 2 2), issue 23.

Usage: bench/decompose_bench.py [--sizes 300k,2300k] [--repeat 3] [--out bench/DECOMPOSE.md]

Meshes from bench/make_meshes.sh (the .msh 4.1 binary files, cached in bench/cache/). Each
configuration runs round-robin under /usr/bin/time -v; the table gives medians of wall time,
user time and peak resident memory (for polyDual + decomposePar: the two runs' times added, the
larger peak), and the processor faces (internal faces between two processors: what a parallel
run communicates) each one's own output reports. Also polyDual alone (the baseline) and
-method morton. Appends nothing: writes the Markdown table to --out with the machine and load.
"""
import argparse
import os
import platform
import re
import shutil
import statistics
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CACHE = os.path.join(HERE, "cache")
WORK = os.path.join(CACHE, "work-decompose")
OPENFOAM_ENV = os.path.join(ROOT, "etc", "openfoam-env")
HIERARCHICAL = """FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains 8;
method hierarchical;
hierarchicalCoeffs { n (2 2 2); delta 0.001; order xyz; }
"""


def timed(command):
    """Runs a shell command under /usr/bin/time -v; returns (wall, user, rss MB, stdout)."""
    tfile = os.path.join(WORK, "time.txt")
    p = subprocess.run(["bash", "-c", ". %s; /usr/bin/time -v -o %s %s" % (OPENFOAM_ENV, tfile, command)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("failed: %s\n%s%s" % (command, p.stdout[-2000:], p.stderr[-2000:]))
    t = open(tfile).read()
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", t)
    seconds = (int(wall.group(1) or 0) * 3600 + int(wall.group(2)) * 60 + float(wall.group(3)))
    user = float(re.search(r"User time \(seconds\): ([\d.]+)", t).group(1))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
    return seconds, user, rss, p.stdout


def run_config(name, msh, polydual):
    case = os.path.join(WORK, name)
    shutil.rmtree(case, ignore_errors=True)
    os.makedirs(case)
    if name == "alone":
        wall, user, rss, _ = timed("%s %s -case %s -quiet" % (polydual, msh, case))
        return wall, user, rss, None
    if name in ("metis", "morton"):
        wall, user, rss, out = timed("%s %s -case %s -decompose 8 -method %s" % (polydual, msh, case, name))
        faces = int(re.search(r"(\d+) processor faces", out).group(1))
        return wall, user, rss, faces
    wall, user, rss, _ = timed("%s %s -case %s -quiet" % (polydual, msh, case))
    with open(os.path.join(case, "system", "decomposeParDict"), "w") as f:
        f.write(HIERARCHICAL)
    wall2, user2, rss2, out = timed("decomposePar -case %s" % case)
    faces = int(re.findall(r"Number of processor faces = (\d+)", out)[-1])
    return wall + wall2, user + user2, max(rss, rss2), faces, wall2, rss2


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="300k,2300k")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=os.path.join(HERE, "DECOMPOSE.md"))
    ap.add_argument("--bin", default=os.path.join(ROOT, "build"))
    args = ap.parse_args()
    os.makedirs(WORK, exist_ok=True)
    polydual = os.path.join(args.bin, "polyDual")
    sizes = args.sizes.split(",")
    subprocess.run([os.path.join(HERE, "make_meshes.sh")] + sizes, check=True)
    configs = ("alone", "metis", "morton", "decomposePar")
    results = {(s, c): [] for s in sizes for c in configs}
    load = []
    for _ in range(args.repeat):
        for s in sizes:
            msh = os.path.join(CACHE, "cube_%s.msh41b.msh" % s)
            for c in configs:
                results[(s, c)].append(run_config(c, msh, polydual))
                load.append(os.getloadavg()[0])
    med = lambda rows, i: statistics.median(r[i] for r in rows)
    lines = ["| tets | run | wall s | user s | peak MB | processor faces |", "|---|---|---|---|---|---|"]
    label = {"alone": "polyDual alone (no decomposition)", "metis": "polyDual -decompose 8 (metis)",
             "morton": "polyDual -decompose 8 -method morton",
             "decomposePar": "polyDual, then decomposePar (hierarchical 2 2 2)"}
    for s in sizes:
        for c in configs:
            rows = results[(s, c)]
            faces = rows[0][3]
            lines.append("| %s | %s | %.2f | %.2f | %.0f | %s |" % (
                s, label[c], med(rows, 0), med(rows, 1), med(rows, 2), "-" if faces is None else faces))
        rows = results[(s, "decomposePar")]
        lines.append("| %s | (decomposePar alone) | %.2f | | %.0f | |" % (s, med(rows, 4), med(rows, 5)))
    cpu = platform.processor() or platform.machine()
    with open(args.out, "w") as f:
        f.write("# polyDual -decompose: benchmark\n\n")
        f.write("Written by `bench/decompose_bench.py --repeat %d`: medians of %d runs each, round-robin, "
                "under `/usr/bin/time -v`; Gmsh unit cubes from `bench/make_meshes.sh` (.msh 4.1 binary), "
                "8 processors. **Shared machine**: %d cores (%s), shared with other builds and tests "
                "while this ran (1-min load average %.1f to %.1f), so absolute times are noisy; "
                "compare rows of one size.\n\n"
                % (args.repeat, args.repeat, os.cpu_count(), cpu, min(load), max(load)))
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
