#!/usr/bin/python3
"""Byte-identity of polyDual's output across a change (refactors must not move a byte).

Runs one polyDual binary over every mesh in a directory with a set of option variants, and
records for each run the exit status, the SHA-256 of every file written (polyMesh files,
DOLFYN, VTK) and of stdout and stderr with the run's time and memory lines removed. A second
binary's record is compared with --compare.

    /usr/bin/python3 test/regression/hash_outputs.py --bin OLD_BIN_DIR --meshes DIR --out old.json
    /usr/bin/python3 test/regression/hash_outputs.py --bin NEW_BIN_DIR --meshes DIR --out new.json \\
        --compare old.json

--extra ARGS appends options to every run of the binary (recorded under the same keys), e.g.
--extra="-keep none" to compare a binary that has -keep with one from before it.

Meshes: every .msh, .vol and .neu file in DIR (the integration tests leave theirs in
build/test-work/meshes). Small meshes (< SMALL bytes) get every variant, the others the
default run and -format ascii; every default run's case is dualled again (OpenFOAM polyMesh
input, the dual of a dual).
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SMALL = 3_000_000
VARIANTS_ALL = [
    [],
    ["-format", "ascii"],
    ["-compress"],
    ["-numbering", "input"],
    ["-centre", "centroid"],
    ["-centre", "circumcentre"],
    ["-boundary", "smooth"],
    ["-noRepair"],
    ["-noDual"],
    ["-regions", "split"],
    ["-regions", "ignore"],
    ["-baffles"],
    ["-featureAngle", "60"],
    ["-dolfyn", "DOLFYN", "-vtk", "VTK"],
]
VARIANTS_LARGE = [[], ["-format", "ascii"]]
VOLATILE = re.compile(r"^\s*time [0-9.]+ s, peak memory .*\n|^.* [0-9]+\.[0-9]{3} s +peak +[0-9]+ MB\n", re.M)


def digest(data):
    return hashlib.sha256(data).hexdigest()


def scrub(text, case):
    """stdout/stderr without what changes between runs: timings, memory, the temporary path."""
    text = re.sub(r"/[^ ]*/hash_outputs_[^/ ]+/case_[^/ ]+", "CASE", text.replace(case, "CASE"))
    return VOLATILE.sub("", text)


EXTRA = []


def run_one(binary, mesh, variant, workroot):
    case = tempfile.mkdtemp(prefix="case_", dir=workroot)
    args = [a if a not in ("DOLFYN", "VTK") else os.path.join(case, a.lower()) for a in variant]
    cmd = [os.path.join(binary, "polyDual"), mesh, "-case", case] + args + EXTRA
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1800)
    files = {}
    for root, _, names in os.walk(case):
        for n in names:
            path = os.path.join(root, n)
            rel = os.path.relpath(path, case)
            with open(path, "rb") as f:
                files[rel] = digest(f.read())
    record = {"exit": p.returncode, "stdout": digest(scrub(p.stdout, case).encode()),
              "stderr": digest(scrub(p.stderr, case).encode()), "files": files}
    return record, case, p


def runs_for(binary, mesh, workroot):
    name = os.path.basename(mesh)
    variants = VARIANTS_ALL if os.path.getsize(mesh) < SMALL else VARIANTS_LARGE
    out = {}
    for v in variants:
        rec, case, p = run_one(binary, mesh, v, workroot)
        key = name + " " + " ".join(v)
        out[key.strip()] = rec
        if not v and p.returncode == 0 and os.path.isdir(os.path.join(case, "constant", "polyMesh")):
            rec2, case2, _ = run_one(binary, case, [], workroot)
            out[name + " (dual of dual)"] = rec2
            shutil.rmtree(case2, ignore_errors=True)
        shutil.rmtree(case, ignore_errors=True)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="directory holding polyDual")
    ap.add_argument("--meshes", required=True, nargs="+", help="directories or mesh files")
    ap.add_argument("--out", required=True)
    ap.add_argument("--compare", help="an earlier --out to compare with")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--extra", default="", help="options appended to every run")
    a = ap.parse_args()
    EXTRA[:] = a.extra.split()
    meshes = []
    for m in a.meshes:
        if os.path.isdir(m):
            meshes += sorted(os.path.join(m, n) for n in os.listdir(m) if n.endswith((".msh", ".vol", ".neu")))
        else:
            meshes.append(m)
    workroot = tempfile.mkdtemp(prefix="hash_outputs_")
    result = {}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for part in pool.map(lambda m: runs_for(a.bin, m, workroot), meshes):
            result.update(part)
    shutil.rmtree(workroot, ignore_errors=True)
    with open(a.out, "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    print("%d runs on %d meshes -> %s" % (len(result), len(meshes), a.out))
    if a.compare:
        with open(a.compare) as f:
            old = json.load(f)
        differ = [k for k in sorted(set(old) | set(result)) if old.get(k) != result.get(k)]
        for k in differ:
            o, n = old.get(k, {}), result.get(k, {})
            what = [f for f in sorted(set(o.get("files", {})) | set(n.get("files", {})))
                    if o.get("files", {}).get(f) != n.get("files", {}).get(f)]
            what += [x for x in ("exit", "stdout", "stderr") if o.get(x) != n.get(x)]
            print("DIFFERS %s: %s" % (k, ", ".join(what)))
        print("%d of %d runs identical" % (len(result) - len(differ), len(result)))
        return 1 if differ else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
