#!/usr/bin/python3
"""polyDual on a busy machine: default threads against one thread, with CPU hogs on the cores.

Usage: bench/busy_bench.py [--bin DIR] [--base-bin DIR [--base-label TEXT]] [--repeat 9] [--hogs N]
                           [--meshes part_3k,cube_3k,cube_40k,cube_300k]
                           [--no-quiet] [--out bench/BUSY.md]

Issue 22's target: with two CPU-bound processes on the 2 cores (CI jobs, parametric sweeps,
shared nodes), polyDual with its default threads takes at most 1.2x the time it takes with
OMP_NUM_THREADS=1, at every size. The script starts --hogs busy loops (default: one a core,
each `python3 -c 'while True: pass'`), then runs every configuration in turn on each mesh,
round-robin (the order rotated every round, so a burst of load hits all of them alike):

  - 1 thread:  OMP_NUM_THREADS=1
  - default:   polyDual's own thread count (--bin)
  - base:      the same with an earlier build (--base-bin, optional), to show the change

Wall time from a monotonic clock around the process, CPU time (user + sys) from the kernel's
accounting of the finished child; the table gives the median with min and max of --repeat
runs, and the ratio default / 1 thread as the median of the per-round ratios. The same block
runs without hogs afterwards (--no-quiet skips it). polyDual's output is checked byte for byte
between the configurations. Writes Markdown to bench/BUSY.md (or --out) with the machine, the
load average before and after (this machine may run other work too) and the builds.

Meshes: cube_3k/40k/300k from bench/make_meshes.sh (Gmsh unit cubes, msh 2.2 ASCII, cached in
bench/cache/); part_3k is test/cad's internal_surface_6 at level 0 (3004 tets, an internal
baffle surface: regions and repair make it run about 35 dual assemblies), from
test/cad/make_meshes.py's cache (made when missing).
"""
import argparse
import datetime
import filecmp
import glob
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CACHE = os.path.join(HERE, "cache")
WORK = os.path.join(CACHE, "work", "busy")
sys.path.insert(0, HERE)
from run_bench import load, machine  # noqa: E402

CAD_WORK = os.path.join(os.environ.get("POLYDUAL_TEST_WORK", os.path.join(ROOT, "build", "test-work")), "cad")
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OMP_DYNAMIC")


def mesh_path(name):
    if name == "part_3k":
        pattern = os.path.join(CAD_WORK, "meshes", "internal_surface_6_s0_*.msh")
        if not glob.glob(pattern):
            subprocess.run([sys.executable, os.path.join(ROOT, "test", "cad", "make_meshes.py"), "--only",
                            "internal_surface_6", "--levels", "0"], check=True)
        return sorted(glob.glob(pattern))[0]
    size = name.split("_", 1)[1]
    path = os.path.join(CACHE, "cube_%s.msh22.msh" % size)
    if not os.path.exists(path):
        subprocess.run([os.path.join(HERE, "make_meshes.sh"), size], check=True)
    return path


def run_once(binary, mesh, case, threads):
    """One polyDual run: {wall, cpu, threads, tets}."""
    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    if os.path.exists(case):
        shutil.rmtree(case)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    p = subprocess.run([binary, mesh, "-case", case, "-quiet"], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode not in (0, 3):
        sys.exit("failed (%d): %s %s\n%s%s" % (p.returncode, binary, mesh, p.stdout[-3000:], p.stderr[-3000:]))
    used = re.search(r"threads (\d+)", p.stdout)
    tets = re.search(r"^\s*primal\s+\d+\s+\d+\s+\d+\s+(\d+)", p.stdout, re.M)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall": wall, "cpu": cpu, "threads": int(used.group(1)) if used else None,
            "tets": int(tets.group(1)) if tets else None}


def same_output(a, b):
    da, db = os.path.join(a, "constant", "polyMesh"), os.path.join(b, "constant", "polyMesh")
    files = sorted(os.listdir(da))
    return files == sorted(os.listdir(db)) and all(
        filecmp.cmp(os.path.join(da, f), os.path.join(db, f), shallow=False) for f in files)


def block(configs, meshes, repeat):
    """Runs every configuration on every mesh, round-robin; returns {mesh: {config: [runs]}}."""
    results = {m: {c[0]: [] for c in configs} for m in meshes}
    for r in range(repeat):
        for m in meshes:
            order = configs[r % len(configs):] + configs[:r % len(configs)]
            for name, binary, threads in order:
                case = os.path.join(WORK, "%s_%s" % (m, name.replace(" ", "_")))
                results[m][name].append(run_once(binary, meshes[m], case, threads))
    for m in meshes:
        names = [c[0] for c in configs]
        ref = os.path.join(WORK, "%s_%s" % (m, names[0].replace(" ", "_")))
        for name in names[1:]:
            if not same_output(ref, os.path.join(WORK, "%s_%s" % (m, name.replace(" ", "_")))):
                sys.exit("%s: output of '%s' differs from '%s'" % (m, name, names[0]))
    return results


def spread(values):
    return "%.3f (%.3f-%.3f)" % (statistics.median(values), min(values), max(values))


def table(results, configs):
    names = [c[0] for c in configs]
    head = "| mesh | tets |" + "".join(" %s wall s | %s cpu s |" % (n, n) for n in names)
    head += "".join(" %s / 1 thread |" % n for n in names[1:]) + " threads |\n"
    head += "|---|---:|" + "---:|---:|" * len(names) + "---:|" * (len(names) - 1) + "---:|\n"
    rows = []
    for m, runs in results.items():
        one = runs[names[0]]
        row = "| %s | %s |" % (m, one[0]["tets"])
        for n in names:
            row += " %s | %.3f |" % (spread([x["wall"] for x in runs[n]]), statistics.median(x["cpu"] for x in runs[n]))
        for n in names[1:]:
            ratios = [b["wall"] / a["wall"] for a, b in zip(one, runs[n])]
            row += " %.2fx (%.2f-%.2f) |" % (statistics.median(ratios), min(ratios), max(ratios))
        used = sorted({x["threads"] for n in names for x in runs[n] if x["threads"] is not None})
        row += " %s |" % "/".join(str(u) for u in used)
        rows.append(row)
    return head + "\n".join(rows) + "\n"


def commit_of(binary):
    p = subprocess.run([binary, "-version"], capture_output=True, text=True)
    m = re.search(r"git (\S+)\)", p.stdout)
    return m.group(1) if m else "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.environ.get("POLYDUAL_BIN", os.path.join(ROOT, "build")))
    ap.add_argument("--base-bin", default=None, help="an earlier build to compare (its default threads)")
    ap.add_argument("--base-label", default=None, help="what the earlier build is (its commit when -version cannot tell)")
    ap.add_argument("--meshes", default="part_3k,cube_3k,cube_40k,cube_300k")
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--hogs", type=int, default=os.cpu_count())
    ap.add_argument("--no-quiet", action="store_true", help="skip the block without hogs")
    ap.add_argument("--out", default=os.path.join(HERE, "BUSY.md"))
    args = ap.parse_args()
    binary = os.path.join(args.bin, "polyDual")
    configs = [("1 thread", binary, 1), ("default", binary, None)]
    if args.base_bin:
        configs.append(("base", os.path.join(args.base_bin, "polyDual"), None))
    os.makedirs(WORK, exist_ok=True)
    meshes = {m: mesh_path(m) for m in args.meshes.split(",")}
    for m in meshes:  # warm the page cache and the binaries
        for _, b, t in configs:
            run_once(b, meshes[m], os.path.join(WORK, "warm"), t)

    load_before = load()
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.hogs)]
    try:
        time.sleep(2)
        busy = block(configs, meshes, args.repeat)
    finally:
        for h in hogs:
            h.kill()
        for h in hogs:
            h.wait()
    load_busy = load()
    quiet = None if args.no_quiet else block(configs, meshes, args.repeat)
    load_after = load()

    out = ["# polyDual on a busy machine: default threads against one thread\n",
           "Generated by `bench/busy_bench.py` on %s.\n" % datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
           "- Machine: %s" % machine(),
           "- Load average (1, 5, 15 min) before: %s, after the busy block: %s, at the end: %s (the machine "
           "may be running other work as well: this is the load of the whole machine)"
           % (" ".join(load_before), " ".join(load_busy), " ".join(load_after)),
           "- polyDual build: %s (commit %s)" % (binary, commit_of(binary))]
    if args.base_bin:
        out.append("- base build: %s (%s)" % (configs[2][1], args.base_label or "commit " + commit_of(configs[2][1])))
    out += ["- %d runs of each configuration, round-robin; wall: median (min-max), cpu: median user + sys; "
            "ratio: median (min-max) of the per-round ratios; threads: what polyDual's summary reports"
            % args.repeat,
            "- Output byte-identical between the configurations (the last round's polyMesh files compared).", ""]
    out += ["## Busy: %d CPU hogs (`python3 -c 'while True: pass'`) on the %d cores\n" % (args.hogs, os.cpu_count()),
            table(busy, configs)]
    if quiet:
        out += ["## No hogs\n", table(quiet, configs)]
    text = "\n".join(out)
    with open(args.out, "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
