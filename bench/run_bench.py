#!/usr/bin/python3
"""polyDual against the OpenFOAM pipeline (gmshToFoam + polyDualMesh 60) on Gmsh unit cubes.

Usage: bench/run_bench.py [--sizes 40k,300k,2300k] [--repeat 3] [--no-openfoam] [--out FILE]

Meshes come from bench/make_meshes.sh (cached in bench/cache/). Every configuration runs on
the same files, round-robin (sizes included, so a burst of load on the machine hits all of them alike), under
/usr/bin/time -v; the table gives medians of wall time, user time and peak resident memory,
and the per-stage times polyDual prints. It also checks the dual of the largest mesh is the
same, byte for byte, with OMP_NUM_THREADS=1 and 2. Writes the Markdown table to
bench/RESULTS.md (or --out) together with the machine, its load and the build it measured.
"""
import argparse
import datetime
import filecmp
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CACHE = os.path.join(HERE, "cache")
WORK = os.path.join(CACHE, "work")
OPENFOAM_ENV = os.path.join(ROOT, "etc", "openfoam-env")
sys.path.insert(0, os.path.join(ROOT, "test", "integration"))
import pdtest  # noqa: E402  (its ensure_system)

def timed(command, env=None, openfoam=False):
    """Runs a command under /usr/bin/time -v; returns {wall, user, sys, rss (MB), stdout}.
    polyDual (a list) runs straight under time, its wall from a monotonic clock around that
    (time itself rounds to 10 ms, 5 % of a 300k-tet run; its own start adds about 1 ms).
    OpenFOAM (a shell string, after sourcing its environment) takes time's wall, which leaves
    the sourcing out. Peak memory always comes from time: a child of this (large) Python
    process would report Python's resident size as its own peak."""
    tfile = os.path.join(WORK, "time.txt")
    if openfoam:
        full = ["bash", "-c", ". %s && /usr/bin/time -v -o %s %s" % (OPENFOAM_ENV, tfile, command)]
    else:
        full = ["/usr/bin/time", "-v", "-o", tfile] + command
    start = time.perf_counter()
    p = subprocess.run(full, capture_output=True, text=True, env=env)
    clock = time.perf_counter() - start
    if p.returncode != 0:
        sys.exit("failed (%d): %s\n%s%s" % (p.returncode, command, p.stdout[-3000:], p.stderr[-3000:]))
    t = open(tfile).read()

    def field(name):
        return re.search(re.escape(name) + r":\s*(\S+)", t).group(1)

    wall = 0.0
    for part in field("Elapsed (wall clock) time (h:mm:ss or m:ss)").split(":"):
        wall = wall * 60 + float(part)
    return {"wall": wall if openfoam else clock, "user": float(field("User time (seconds)")),
            "sys": float(field("System time (seconds)")),
            "rss": int(field("Maximum resident set size (kbytes)")) / 1024.0, "stdout": p.stdout}


def stage_times(stdout):
    """polyDual's per-stage lines: '  read                     0.123 s'."""
    stages = {}
    for name in ("read", "primal addressing", "dual", "write"):
        m = re.search(r"^  %s\s+([0-9.]+) s\b" % re.escape(name), stdout, re.M)
        if m:
            stages[name] = float(m.group(1))
    return stages


def mesh_counts(path):
    """(tets, nodes) of a .msh 2.2 ASCII file."""
    nodes = tets = 0
    with open(path, "rb") as f:
        section = None
        for line in f:
            if line.startswith(b"$"):
                section = line.strip()
                if section == b"$Nodes":
                    nodes = int(next(f))
                continue
            if section == b"$Elements":
                w = line.split()
                if len(w) > 1 and w[1] == b"4":
                    tets += 1
    return tets, nodes


def machine():
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = "%.1f GB RAM" % (int(line.split()[1]) / 1048576.0)
    except OSError:
        pass
    return "%s, %d cores, %s, %s" % (cpu, os.cpu_count(), mem, platform.platform())


def load():
    return open("/proc/loadavg").read().split()[:3]


def median(runs, key):
    return statistics.median(r[key] for r in runs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="40k,300k,2300k")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--openfoam-repeat", type=int, default=None, help="runs of the OpenFOAM pipeline (default --repeat)")
    ap.add_argument("--no-openfoam", action="store_true")
    ap.add_argument("--bin", default=os.environ.get("POLYDUAL_BIN", os.path.join(ROOT, "build-perf")))
    ap.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    args = ap.parse_args()
    sizes = args.sizes.split(",")
    polydual = os.path.join(args.bin, "polyDual")
    ofRepeat = args.openfoam_repeat or args.repeat
    # The smaller meshes run in a fraction of a second, where a moment's load on the machine
    # weighs most: three times the runs for them (cheap), the median of more.
    pdRepeat = lambda size: args.repeat if size == sizes[-1] else 3 * args.repeat
    subprocess.run([os.path.join(HERE, "make_meshes.sh")] + sizes, check=True)
    os.makedirs(WORK, exist_ok=True)
    threads = os.environ.get("OMP_NUM_THREADS", "unset (all %d cores)" % os.cpu_count())
    loadBefore = load()
    started = datetime.datetime.now()

    configs = [  # name, input file suffix, polyDual format
        ("polyDual msh2.2 ASCII -> binary", "msh22", "binary"),
        ("polyDual msh4.1 binary -> binary", "msh41b", "binary"),
        ("polyDual msh2.2 ASCII -> ASCII", "msh22", "ascii"),
    ]
    results = {}
    info = {}
    # Round-robin over everything, sizes included: a slow spell of the machine (a shared VM
    # here) then hits every size alike instead of whichever mesh was running, which matters
    # most for the per-tet comparison between sizes.
    files = {size: {s: os.path.join(CACHE, "cube_%s.%s.msh" % (size, s)) for s in ("msh22", "msh41b")} for size in sizes}
    for size in sizes:
        info[size] = mesh_counts(files[size]["msh22"])
        results[size] = ({c[0]: [] for c in configs}, {"gmshToFoam": [], "polyDualMesh": [], "total": []})
    rounds = max([pdRepeat(size) for size in sizes] + [0 if args.no_openfoam else ofRepeat])
    for rep in range(rounds):
        for size in sizes:
            runs, of = results[size]
            for name, suffix, fmt in configs:
                if rep >= pdRepeat(size):
                    continue
                case = os.path.join(WORK, "pd_%s_%s_%s" % (size, suffix, fmt))
                r = timed([polydual, files[size][suffix], "-case", case, "-format", fmt])
                r["stages"] = stage_times(r["stdout"])
                runs[name].append(r)
                print("%-6s %-34s wall %7.3f s  user %7.3f s  %7.1f MB  %s" %
                      (size, name, r["wall"], r["user"], r["rss"], r["stages"]), flush=True)
            if not args.no_openfoam and rep < ofRepeat:
                case = os.path.join(WORK, "of_%s" % size)
                shutil.rmtree(case, ignore_errors=True)
                # Binary writes: the fastest OpenFOAM can do, as polyDual's default.
                pdtest.ensure_system(case, "binary")
                g = timed("gmshToFoam -case %s %s" % (case, files[size]["msh22"]), openfoam=True)
                d = timed("polyDualMesh -case %s 60 -overwrite" % case, openfoam=True)
                of["gmshToFoam"].append(g)
                of["polyDualMesh"].append(d)
                of["total"].append({"wall": g["wall"] + d["wall"], "user": g["user"] + d["user"],
                                    "sys": g["sys"] + d["sys"], "rss": max(g["rss"], d["rss"])})
                print("%-6s OpenFOAM gmshToFoam %7.3f s %7.1f MB, polyDualMesh %7.3f s %7.1f MB" %
                      (size, g["wall"], g["rss"], d["wall"], d["rss"]), flush=True)

    # Byte-identical dual whatever the thread count (largest mesh).
    big = sizes[-1]
    src = os.path.join(CACHE, "cube_%s.msh22.msh" % big)
    cases = {}
    for n in ("1", "2"):
        env = dict(os.environ, OMP_NUM_THREADS=n)
        cases[n] = os.path.join(WORK, "threads_%s" % n)
        timed([polydual, src, "-case", cases[n], "-quiet"], env=env)
    pm = lambda n: os.path.join(cases[n], "constant", "polyMesh")
    names = sorted(os.listdir(pm("1")))
    same = names == sorted(os.listdir(pm("2"))) and all(
        filecmp.cmp(os.path.join(pm("1"), f), os.path.join(pm("2"), f), shallow=False) for f in names)

    loadAfter = load()
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "src", "applications"],
                           capture_output=True, text=True).stdout.strip()

    out = []
    out.append("# polyDual benchmark: Gmsh unit cubes, polyDual vs gmshToFoam + polyDualMesh 60\n")
    out.append("Generated by `bench/run_bench.py` on %s.\n" % started.strftime("%Y-%m-%d %H:%M"))
    out.append("- Machine: %s" % machine())
    out.append("- Load average (1, 5, 15 min) before: %s, after: %s" % (" ".join(loadBefore), " ".join(loadAfter)))
    out.append("- OMP_NUM_THREADS: %s" % threads)
    out.append("- polyDual build: %s (commit %s%s)" % (polydual, commit, ", with uncommitted changes in src/" if dirty else ""))
    out.append("- Medians of %s runs (OpenFOAM: %d), run round-robin (over sizes too); user time and peak resident memory from `/usr/bin/time -v`, wall "
               "from it for OpenFOAM and from a monotonic clock for polyDual (time rounds to 10 ms); stages are polyDual's own timers (wall): read = parse + faces from elements, primal addr. = what "
               "polyDual does before the dual (the primal's edges are built by the dual stage, together with its "
               "edge links), dual = edges, classification, central points, assembly and quality assessment." % (
                   " / ".join("%d (%s)" % (pdRepeat(size), size) for size in sizes), ofRepeat))
    out.append("- sys is the kernel's time, nearly all of it zeroing fresh pages (`clear_page_erms` in perf). "
               "On this VM a page the guest has not touched for a few seconds costs several times more "
               "(presumably the host reclaiming memory the guest left idle): the same 2.2M-tet run takes 0.1-0.3 s of "
               "sys right after another one and 0.6-0.9 s after a 5 s pause, as a user's first run would; the "
               "round-robin puts every large run after the small ones, so these are the slower figures.")
    out.append("- OpenFOAM: gmshToFoam then `polyDualMesh 60 -overwrite`, writeFormat binary, reading the "
               ".msh 2.2 ASCII file; memory is the larger of the two peaks.\n")
    out.append("| mesh | tets | run | wall s | user s | sys s | peak MB | read | primal addr. | dual | write | "
               "µs/tet | bytes/tet | speed-up |")
    out.append("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for size in sizes:
        tets, nodes = info[size]
        runs, of = results[size]
        ofWall = median(of["total"], "wall") if of["total"] else None
        for name, _, _ in configs:
            rs = runs[name]
            if not rs:
                continue
            st = [statistics.median(r["stages"].get(s, 0) for r in rs) for s in ("read", "primal addressing", "dual", "write")]
            wall = median(rs, "wall")
            rss = median(rs, "rss")
            out.append("| cube_%s | %d | %s | %.3f | %.3f | %.3f | %.0f | %.3f | %.3f | %.3f | %.3f | %.2f | %.0f | %s |" % (
                size, tets, name, wall, median(rs, "user"), median(rs, "sys"), rss, *st, 1e6 * wall / tets, rss * 1048576 / tets,
                "%.1fx" % (ofWall / wall) if ofWall else "-"))
        for key in ("gmshToFoam", "polyDualMesh", "total"):
            rs = of[key]
            if not rs:
                continue
            wall = median(rs, "wall")
            rss = median(rs, "rss")
            label = "OpenFOAM " + ("gmshToFoam + polyDualMesh" if key == "total" else key)
            out.append("| cube_%s | %d | %s | %.3f | %.3f | %.3f | %.0f | | | | | %.2f | %.0f | %s |" % (
                size, tets, label, wall, median(rs, "user"), median(rs, "sys"), rss, 1e6 * wall / tets, rss * 1048576 / tets,
                "1.0x" if key == "total" else ""))
    out.append("")
    # Linearity: per-tet time and memory of each run, between the two largest meshes.
    if len(sizes) >= 2:
        small, large = sizes[-2], sizes[-1]
        out.append("Linearity, cube_%s against cube_%s (per tet; the larger over the smaller, minus one):\n" % (small, large))
        out.append("| run | time per tet apart | memory per tet apart |")
        out.append("|---|---:|---:|")
        for name, _, _ in configs:
            a, b = results[small][0][name], results[large][0][name]
            if not a or not b:
                continue
            ta, tb = median(a, "wall") / info[small][0], median(b, "wall") / info[large][0]
            ma, mb = median(a, "rss") / info[small][0], median(b, "rss") / info[large][0]
            out.append("| %s | %.0f %% | %.0f %% |" % (name, 100 * (max(ta, tb) / min(ta, tb) - 1),
                                                       100 * (max(ma, mb) / min(ma, mb) - 1)))
        out.append("")
    out.append("Dual of cube_%s with OMP_NUM_THREADS=1 and 2: %s (%s).\n" % (
        big, "byte-identical" if same else "DIFFERENT", ", ".join(names)))
    text = "\n".join(out)
    with open(args.out, "w") as f:
        f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
