#!/usr/bin/python3
"""Issue 17's "no slow path": polyDual's time per tet on every mesh of the generated corpus.

    POLYDUAL_BIN=DIR /usr/bin/python3 test/cad/speed.py [--repeats 3] [--seed N] [--out FILE]

Each mesh (made or found in the cache by make_meshes.py) is converted with default options, one
thread (OMP_NUM_THREADS=1, so the figure is the work, not the scheduling), `repeats` times; the
figures are the smallest of the repeats: CPU time (user + system, from wait4, so it holds on a
busy machine too), wall time of the whole process, and polyDual's own reported time. Writes
test/cad/SPEED.md: per class and size level the median and the worst CPU microseconds per tet,
every mesh above 20 us/tet, and the ten slowest. Not a test: a benchmark table (timings are
never asserted)."""
import argparse
import datetime
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import make_meshes as mm  # noqa: E402
import parts  # noqa: E402

LIMIT_US = 20.0


def run_once(binary, msh, case):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.perf_counter()
    p = subprocess.Popen([binary, msh, "-case", case],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True)
    out = p.stdout.read()
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    own = re.search(r"^  time ([\d.]+) s", out, re.M)
    return {"cpu": usage.ru_utime + usage.ru_stime, "wall": wall, "own": float(own.group(1)) if own else None,
            "exit": os.waitstatus_to_exitcode(status)}


def measure(binary, rec, repeats, work):
    best = None
    for i in range(repeats):
        case = os.path.join(work, "%s_%d" % (rec["mesh"], i))
        r = run_once(binary, rec["msh"], case)
        subprocess.run(["rm", "-rf", case])
        best = r if best is None else {k: (min(best[k], r[k]) if k != "exit" and r[k] is not None else r[k])
                                       for k in r}
    best.update(mesh=rec["mesh"], tets=rec["tets"], cls=rec["mesh"].rsplit("_", 2)[0],
                level=int(rec["mesh"].rsplit("_s", 1)[1]))
    best["usPerTet"] = best["cpu"] / rec["tets"] * 1e6
    best["wallUsPerTet"] = best["wall"] / rec["tets"] * 1e6
    return best


def table(results, binary, repeats, seconds, seed):
    lines = ["# Issue 17: polyDual's time per tet on the generated corpus", "",
             "Made by `POLYDUAL_BIN=%s /usr/bin/python3 test/cad/speed.py --repeats %d%s` on %s (%d cores), %s, "
             "in %.0f s; load average before/after: %s." % (
                 os.path.dirname(binary), repeats, " --seed %d" % seed if seed != parts.BASE_SEED else "",
                 platform.node(), os.cpu_count(), datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), seconds,
                 LOAD),
             "",
             "Each mesh: default options, one thread, the smallest of %d runs. CPU = user + system time of "
             "the whole process (start-up, read, dual, repair, write), from wait4; wall likewise, and "
             "includes the process start (a few ms, which dominates below ~1000 tets). Target (issue 17): "
             "under %g us per tet on every mesh (the 2.2M-tet cube: about 0.8, bench/RESULTS.md)." % (
                 repeats, LIMIT_US), "",
             "| class | meshes | tets | median CPU us/tet | worst CPU us/tet | worst wall us/tet |",
             "|---|---:|---|---:|---:|---:|"]
    classes = sorted({r["cls"] for r in results}, key=lambda c: list(parts.CLASSES).index(c)
                     if hasattr(parts, "CLASSES") and c in parts.CLASSES else c)
    for c in classes + ["**all**"]:
        rs = results if c == "**all**" else [r for r in results if r["cls"] == c]
        lines.append("| %s | %d | %d-%d | %.1f | %.1f | %.1f |" % (
            c, len(rs), min(r["tets"] for r in rs), max(r["tets"] for r in rs),
            statistics.median(r["usPerTet"] for r in rs), max(r["usPerTet"] for r in rs),
            max(r["wallUsPerTet"] for r in rs)))
    over = [r for r in results if r["usPerTet"] > LIMIT_US]
    lines += ["", "Meshes above %g CPU us/tet: **%d of %d**." % (LIMIT_US, len(over), len(results)), "",
              "The ten slowest per tet:", "", "| mesh | tets | CPU s | wall s | polyDual's time s | CPU us/tet | exit |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(results, key=lambda r: -r["usPerTet"])[:10]:
        lines.append("| %s | %d | %.3f | %.3f | %s | %.1f | %d |" % (
            r["mesh"], r["tets"], r["cpu"], r["wall"], "%.3f" % r["own"] if r["own"] is not None else "-",
            r["usPerTet"], r["exit"]))
    return "\n".join(lines) + "\n"


LOAD = ""


def main():
    global LOAD
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=parts.BASE_SEED)
    ap.add_argument("--out", default=os.path.join(HERE, "SPEED.md"))
    a = ap.parse_args()
    binary = os.path.join(os.environ.get("POLYDUAL_BIN", os.path.join(ROOT, "build")), "polyDual")
    manifest = mm.ensure(seed=a.seed, log=lambda *x: None, write_manifest=False)
    load0 = " ".join("%.2f" % x for x in os.getloadavg())
    t0 = time.time()
    results = []
    with tempfile.TemporaryDirectory(prefix="pd-speed-") as work:
        for rec in manifest["meshes"]:
            results.append(measure(binary, rec, a.repeats, work))
            r = results[-1]
            print("%-28s %7d tets  cpu %.3f s  %.1f us/tet  exit %d" % (r["mesh"], r["tets"], r["cpu"], r["usPerTet"],
                                                                      r["exit"]), flush=True)
    LOAD = "%s / %s" % (load0, " ".join("%.2f" % x for x in os.getloadavg()))
    text = table(results, binary, a.repeats, time.time() - t0, a.seed)
    with open(a.out + ".tmp", "w") as f:
        f.write(text)
    os.replace(a.out + ".tmp", a.out)
    print(text)


if __name__ == "__main__":
    main()
