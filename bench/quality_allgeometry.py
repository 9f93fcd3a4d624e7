#!/usr/bin/python3
"""The quality stage (issue 18) judged by `checkMesh -allGeometry`, for the issue's quality table.

Part A: the unit cube (tutorials/cube/cube.geo) meshed by Gmsh at three sizes; for each, polyDual
with the stage off (-qualityTarget 0), at its default target (60), at 35 and at 30, and OpenFOAM's
own pipeline (gmshToFoam + polyDualMesh, as the benchmarks run it), every case checked by
`checkMesh -allGeometry`.

Part B: the generated CAD corpus (build/test-work/cad/meshes/*.msh, test/cad/make_meshes.py):
polyDual with the stage off and at its default on every mesh (or the subset --levels names), each
checked by `checkMesh -allGeometry`.

    /usr/bin/python3 bench/quality_allgeometry.py [--part A|B|AB] [--levels 0,3] [--markdown-only]

Raw results go to JSON_OUT (Part A under "cube", Part B under "corpus", one record per mesh and
variant), the tables to MD_OUT. --markdown-only rewrites MD_OUT from JSON_OUT without running
anything. Runs one process at a time (the machine is shared), polyDual with OMP_NUM_THREADS=1,
everything at niceness NICE or more. checkMesh is judged by its stdout, never its exit status.
"""
import argparse
import datetime
import glob
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np

# ------------------------------------------------------------------ parameters

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

POLYDUAL = os.path.join(os.environ.get("POLYDUAL_BIN", os.path.join(ROOT, "build")), "polyDual")  # POLYDUAL_BIN=DIR
OPENFOAM_BASHRC = "/usr/share/openfoam/etc/bashrc"  # OpenFOAM v1912 (Debian)
GMSH = "gmsh"
THREADS = "1"  # OMP_NUM_THREADS for polyDual
NICE = 5  # least niceness of every process this runs
TIMEOUT = 1800  # seconds, any one command

SCRATCH = "/tmp/qa"  # meshes and cases; one case directory per variant, reused
JSON_OUT = "/work/notes/allgeom.json"
MD_OUT = os.path.join(HERE, "QUALITY_ALLGEOMETRY.md")

# Part A
CUBE_GEO = os.path.join(ROOT, "tutorials", "cube", "cube.geo")
CUBE_SIZES = ["0.095", "0.05", "0.03"]  # Gmsh 'size' (cube.geo's DefineConstant)
CUBE_VARIANTS = [  # name, polyDual options
    ("before (target 0)", ["-qualityTarget", "0"]),
    ("default (target 60)", []),
    ("target 35", ["-qualityTarget", "35"]),
    ("target 30", ["-qualityTarget", "30"]),
]
# OpenFOAM's pipeline as test/cad/sweep.py runs it (bench/run_bench.py runs the same with feature
# angle 60; neither passes -concaveMultiCells or -splitAllFaces). The cube's only features are
# its 90-degree edges, caught at either angle.
POLYDUALMESH_ARGS = ["30", "-overwrite"]
OPENFOAM_VARIANT = "gmshToFoam + polyDualMesh 30"

# Part B
CORPUS = os.path.join(ROOT, "build", "test-work", "cad", "meshes")
CORPUS_VARIANTS = [("before", ["-qualityTarget", "0"]), ("default", [])]
MESH_NAME = re.compile(r"^(?P<cls>.+)_(?P<k>\d+)_s(?P<level>\d+)_[0-9a-f]+\.msh$")

sys.path.insert(0, os.path.join(ROOT, "test", "integration"))
import pdtest  # noqa: E402  (ensure_system: minimal system/ files for gmshToFoam's case)


# ------------------------------------------------------------------ running things

def be_nice():
    """Raises this process's niceness (and so its children's) to at least NICE."""
    current = os.nice(0)
    if current < NICE:
        os.nice(NICE - current)


def openfoam_environment():
    """The environment OpenFOAM's bashrc sets up, captured once: its bashrc sourced at the top
    level of a fresh bash (no positional arguments for it to parse, its noise discarded), then
    used for every OpenFOAM command, which saves sourcing it hundreds of times."""
    p = subprocess.run(["bash", "-c", ". %s > /dev/null 2>&1; env -0" % OPENFOAM_BASHRC],
                       capture_output=True, text=True, check=True, env={"HOME": os.environ.get("HOME", "/root"),
                                                                         "PATH": os.environ["PATH"]})
    env = dict(kv.split("=", 1) for kv in p.stdout.split("\0") if "=" in kv)
    if env.get("WM_PROJECT_VERSION") is None or shutil.which("checkMesh", path=env.get("PATH")) is None:
        sys.exit("OpenFOAM environment not found (%s)" % OPENFOAM_BASHRC)
    return env


def run(cmd, env=None, cwd=None):
    """Runs cmd (a list) in cwd (default SCRATCH); returns (CompletedProcess, wall seconds). A
    timeout is a failed run (returncode None), never an exception: one stuck mesh must not end
    the sweep."""
    start = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd or SCRATCH, timeout=TIMEOUT)
    except subprocess.TimeoutExpired as e:
        p = subprocess.CompletedProcess(cmd, None, e.stdout or "", e.stderr or "")
        if isinstance(p.stdout, bytes):
            p.stdout, p.stderr = p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
    return p, time.perf_counter() - start


def fresh_mesh_dir(case):
    """Empties case/constant (the previous mesh's polyMesh and sets) and keeps case/system."""
    shutil.rmtree(os.path.join(case, "constant"), ignore_errors=True)


def run_polydual(msh, case, options):
    fresh_mesh_dir(case)
    env = dict(os.environ, OMP_NUM_THREADS=THREADS)
    p, wall = run([POLYDUAL, msh, "-case", case] + options, env=env)
    r = parse_polydual(p.stdout)
    r["exit"] = p.returncode
    r["clockSeconds"] = round(wall, 3)
    if p.returncode not in (0, 3):
        r["stderr"] = p.stderr.strip()[-500:]
    return r


def run_checkmesh(case, ofenv):
    p, wall = run(["checkMesh", "-allGeometry", "-case", case], env=ofenv, cwd=case)
    r = parse_checkmesh(p.stdout)
    r["checkMeshSeconds"] = round(wall, 3)
    return r, p.stdout


def run_openfoam_pipeline(msh, case, ofenv):
    """gmshToFoam + polyDualMesh into a fresh case; returns (wall seconds, error or None). Both
    run in the case directory: polyDualMesh dumps its feature*.obj files into the working one."""
    shutil.rmtree(case, ignore_errors=True)
    pdtest.ensure_system(case, "binary")
    total = 0.0
    for cmd in (["gmshToFoam", msh, "-case", case], ["polyDualMesh", "-case", case] + POLYDUALMESH_ARGS):
        p, wall = run(cmd, env=ofenv, cwd=case)
        total += wall
        if p.returncode != 0 or "FOAM FATAL" in p.stdout + p.stderr:
            return total, "%s failed: %s" % (cmd[0], (p.stdout + p.stderr)[-400:])
    return total, None


# ------------------------------------------------------------------ parsing

NUM = r"(-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)"  # ends at its exponent (not at "1.5e-07.")


def _search(pattern, text, cast=float):
    m = re.search(pattern, text)
    return cast(m.group(1)) if m else None


def parse_polydual(out):
    """polyDual's summary: its run time, the quality stage's line, its own max non-orthogonality
    and the volumes it reports."""
    r = {"time": _search(r"\n  time " + NUM + " s", out),
         "pdMaxNonOrth": _search(r"\n  max non-orthogonality " + NUM + " deg", out),
         "pdVolume": _search(r"\n  volume " + NUM, out),
         "pdPrimalVolume": _search(r"\n  volume \S+ \(primal " + NUM, out)}
    m = re.search(r"^  (quality: .*)$", out, re.M)
    r["qualityLine"] = m.group(1) if m else None
    r["qualityMoved"] = _search(r"quality: (\d+) dual points moved", out, int) or 0
    m = re.search(r"^  (repaired .*)$", out, re.M)
    r["repairLine"] = m.group(1) if m else None
    return r


def _count(text, failing, passing):
    """The count a check prints when it fails (the first group of `failing`), 0 where it prints
    `passing`, None where it prints neither (checkMesh crashed or did not run that check)."""
    m = re.search(failing, text)
    if m:
        return int(m.group(1))
    return 0 if re.search(passing, text) else None


def parse_checkmesh(text):
    """The figures of a `checkMesh -allGeometry` report (OpenFOAM v1912's wording)."""
    r = {}
    r["cells"] = _search(r"\n\s+cells:\s+(\d+)", text, int)
    r["maxNonOrth"] = _search(r"Mesh non-orthogonality Max: " + NUM, text)
    r["avgNonOrth"] = _search(r"Mesh non-orthogonality Max: \S+ average: " + NUM, text)
    r["severeNonOrth"] = _search(r"Number of severely non-orthogonal \(> \S+ degrees\) faces: (\d+)", text, int) or 0
    r["maxSkewness"] = _search(r"Max skewness = " + NUM, text)
    r["skewFaces"] = _search(r"(\d+) highly skew faces detected", text, int) or 0
    r["totalVolume"] = _search(r"Total volume = " + NUM, text)
    r["minVolume"] = _search(r"Min volume = " + NUM, text)
    # "***Error in face tets: N faces with low quality or negative volume decomposition tets."
    # N counts face sides (owner and neighbour tested apart, polyMeshTetDecomposition::checkFaceTets);
    # the set written below it holds the distinct faces.
    r["faceTetErrors"] = _count(text, r"Error in face tets: (\d+) faces", r"\n\s+Face tets OK\.")
    r["faceTetFaces"] = _search(r"<<Writing (\d+) faces with low quality or negative volume", text, int) or 0
    # "*There are N faces with concave angles between consecutive edges. Max concave angle = A degrees."
    r["concaveFaces"] = _count(text, r"There are (\d+) faces with concave angles", r"All angles in faces OK\.")
    r["maxConcaveAngle"] = _search(r"Max concave angle = " + NUM, text)
    # "Face flatness (1 = flat, 0 = butterfly) : min = F  average = G", then, when some are below
    # 0.8, "*There are N faces with ratio between projected and actual area < 0.8".
    r["minFlatness"] = _search(r"Face flatness \(1 = flat, 0 = butterfly\) : min = " + NUM, text)
    r["avgFlatness"] = _search(r"Face flatness \(1 = flat, 0 = butterfly\) : min = \S+\s+average = " + NUM, text)
    r["warpedFaces"] = _count(text, r"There are (\d+) faces with ratio between projected and actual area",
                              r"All face flatness OK\.")
    r["minDeterminant"] = _search(r"Cell determinant \(wellposedness\) : minimum: " + NUM, text)
    r["smallDeterminantCells"] = _search(r"Cells with small determinant \([^)]*\) found, number of cells: (\d+)", text, int) or 0
    # " ***Concave cells (using face planes) found, number of cells: N"
    r["concaveCells"] = _count(text, r"Concave cells \(using face planes\) found, number of cells: (\d+)",
                               r"Concave cell check OK\.")
    r["minInterpolationWeight"] = _search(r"Face interpolation weight : minimum: " + NUM, text)
    r["smallWeightFaces"] = _search(r"Faces with small interpolation weight \([^)]*\) found, number of faces: (\d+)", text, int) or 0
    r["minVolumeRatio"] = _search(r"Face volume ratio : minimum: " + NUM, text)
    r["smallVolumeRatioFaces"] = _search(r"Faces with small volume ratio \([^)]*\) found, number of faces: (\d+)", text, int) or 0
    r["failedChecks"] = _search(r"\nFailed (\d+) mesh checks", text, int)
    if "\nMesh OK." in text:
        r["verdict"], r["failedChecks"] = "Mesh OK.", 0
    elif r["failedChecks"] is not None:
        r["verdict"] = "Failed %d mesh checks." % r["failedChecks"]
    else:
        r["verdict"] = "no verdict (crashed?)"
    # The lines checkMesh flags (* warning, *** failure), verbatim, for the record.
    r["flagged"] = [line.strip() for line in text.splitlines() if re.match(r"\s*\*", line)]
    return r


def read_msh22(path):
    """(tets, primal volume) of a Gmsh msh 2.2 ASCII file, computed here with numpy."""
    with open(path) as f:
        text = f.read()
    a = text.index("$Nodes") + len("$Nodes")
    body = text[a:text.index("$EndNodes")].split("\n", 2)[2]
    arr = np.array(body.split(), dtype=float).reshape(-1, 4)
    tags, xyz = arr[:, 0].astype(np.int64), arr[:, 1:]
    a = text.index("$Elements") + len("$Elements")
    tets = [line.split()[-4:] for line in text[a:text.index("$EndElements")].split("\n")[2:]
            if len(line.split()) > 2 and line.split()[1] == "4"]
    tets = np.array(tets, dtype=np.int64).reshape(-1, 4)
    index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    index[tags] = np.arange(len(tags))
    p = xyz[index[tets]]
    v = np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6.0
    return int(len(tets)), float(np.abs(v).sum())


def _self_intersecting(pts):
    """Whether a polygon (its points in order), projected onto its best-fit plane, crosses
    itself: two edges that share no point intersecting (a 'butterfly', checkMesh's flatness 0)."""
    c = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - c)
    q = (pts - c) @ vt[:2].T
    n = len(q)

    def side(a, b, p):
        return np.sign((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))

    for i in range(n):
        a, b = q[i], q[(i + 1) % n]
        for j in range(i + 2, n):
            if (j + 1) % n == i:
                continue
            c0, d0 = q[j], q[(j + 1) % n]
            if side(a, b, c0) * side(a, b, d0) < 0 and side(c0, d0, a) * side(c0, d0, b) < 0:
                return True
    return False


def folded_faces(before_case, after_case):
    """Compares two duals of one mesh that differ only in where points are (the quality stage
    moves points, never faces): the points moved, the faces touching them, and how many of those
    faces cross themselves before and after. None where the faces differ."""
    m0, m1 = pdtest.PolyMeshData(before_case), pdtest.PolyMeshData(after_case)
    if not (np.array_equal(m0.offsets, m1.offsets) and np.array_equal(m0.values, m1.values)):
        return None
    moved = np.linalg.norm(m1.points - m0.points, axis=1) > 0
    face_of = np.repeat(np.arange(m1.nFaces), np.diff(m1.offsets))
    touched = np.unique(face_of[moved[m1.values]])
    folded = lambda m: [int(f) for f in touched if _self_intersecting(m.points[m.face(f)])]
    after = folded(m1)
    return {"movedPoints": int(moved.sum()), "facesTouched": int(len(touched)), "foldedBefore": len(folded(m0)),
            "foldedAfter": len(after), "foldedFaces": after[:20]}


# ------------------------------------------------------------------ the two parts

def part_a(ofenv, log):
    """The cube at CUBE_SIZES: four polyDual variants and OpenFOAM's pipeline each."""
    work = os.path.join(SCRATCH, "cube")
    os.makedirs(work, exist_ok=True)
    rows = []
    for size in CUBE_SIZES:
        msh = os.path.join(work, "cube_%s.msh" % size)
        if not os.path.exists(msh):
            p, _ = run([GMSH, "-3", CUBE_GEO, "-setnumber", "size", size, "-format", "msh22", "-o", msh, "-v", "2"])
            if p.returncode != 0:
                sys.exit("gmsh failed on size %s: %s" % (size, p.stderr[-500:]))
        tets, primal = read_msh22(msh)
        cases = [(name, opts) for name, opts in CUBE_VARIANTS] + [(OPENFOAM_VARIANT, None)]
        for i, (name, opts) in enumerate(cases):
            case = os.path.join(work, "case_%s_%d" % (size, i))
            row = {"size": size, "tets": tets, "primalVolume": primal, "variant": name, "case": case}
            if opts is None:
                seconds, error = run_openfoam_pipeline(msh, case, ofenv)
                row["pipelineSeconds"] = round(seconds, 3)
                if error:
                    row["error"] = error
            else:
                row["options"] = opts
                row.update(run_polydual(msh, case, opts))
            if opts is not None and i > 0:
                row["folded"] = folded_faces(os.path.join(work, "case_%s_0" % size), case)
            if "error" not in row:
                cm, text = run_checkmesh(case, ofenv)
                row.update(cm)
                with open(os.path.join(work, "checkMesh_%s_%d.log" % (size, i)), "w") as f:
                    f.write(text)
            rows.append(row)
            log("cube %-5s %-28s non-orth max %s avg %s, face tets %s, concave cells %s, warped %s, %s" % (
                size, name, row.get("maxNonOrth"), row.get("avgNonOrth"), row.get("faceTetErrors"),
                row.get("concaveCells"), row.get("warpedFaces"), row.get("verdict", row.get("error"))))
    return rows


def corpus_meshes(levels):
    out = []
    for path in sorted(glob.glob(os.path.join(CORPUS, "*.msh"))):
        m = MESH_NAME.match(os.path.basename(path))
        if not m:
            continue
        if levels is not None and int(m.group("level")) not in levels:
            continue
        out.append((path, m.group("cls"), int(m.group("k")), int(m.group("level"))))
    return out


def part_b(ofenv, levels, log):
    """Every corpus mesh (of `levels`, or all): the CORPUS_VARIANTS, each checked."""
    cases = {name: os.path.join(SCRATCH, "corpus_%s" % name) for name, _ in CORPUS_VARIANTS}
    rows = []
    meshes = corpus_meshes(levels)
    start = time.perf_counter()
    for n, (path, cls, k, level) in enumerate(meshes):
        tets, primal = read_msh22(path)
        rec = {"mesh": "%s_%d_s%d" % (cls, k, level), "file": os.path.basename(path), "class": cls,
               "level": level, "tets": tets, "primalVolume": primal}
        for name, opts in CORPUS_VARIANTS:
            r = run_polydual(path, cases[name], opts)
            if r["exit"] in (0, 3):
                cm, _ = run_checkmesh(cases[name], ofenv)
                r.update(cm)
            else:
                r["verdict"] = "no mesh (polyDual exit %s)" % r["exit"]
            rec[name] = r
        if rec["default"].get("qualityMoved"):
            rec["default"]["folded"] = folded_faces(cases["before"], cases["default"])
        rows.append(rec)
        b, d = rec["before"], rec["default"]
        log("[%3d/%d %5.0f s] %-24s non-orth %s -> %s, face tets %s -> %s, concave cells %s -> %s, warped %s -> %s" % (
            n + 1, len(meshes), time.perf_counter() - start, rec["mesh"], b.get("maxNonOrth"), d.get("maxNonOrth"),
            b.get("faceTetErrors"), d.get("faceTetErrors"), b.get("concaveCells"), d.get("concaveCells"),
            b.get("warpedFaces"), d.get("warpedFaces")))
    return rows


# ------------------------------------------------------------------ the markdown

def _f(x, digits=1):
    if x is None:
        return "-"
    if isinstance(x, int):
        return str(x)
    return "%.*f" % (digits, x)


def worst_median(rows, key, worst=max, digits=1):
    values = [r[key] for r in rows if r.get(key) is not None]
    if not values:
        return "-"
    return "%s / %s" % (_f(worst(values), digits), _f(statistics.median(values), digits))


def failed_checks(r):
    """The names of the `***` checks a checkMesh report failed, from its flagged lines."""
    return [re.split(r":| found| = ", line[3:])[0].strip() for line in r.get("flagged", []) if line.startswith("***")]


def folded_cell(f):
    """'after (before)' of folded_faces' count, '-' where there was nothing to compare."""
    return "-" if not f else "%d (%d) of %d touched" % (f["foldedAfter"], f["foldedBefore"], f["facesTouched"])


def markdown(doc):
    out = ["# Dual quality under `checkMesh -allGeometry`: the quality stage (issue 18)\n"]
    meta = doc["meta"]
    runs = doc.get("runs", {})
    out.append("Made by `bench/quality_allgeometry.py` (raw results: `%s`). %s.\n" % (meta["json"], "; ".join(
        "Part %s run %s to %s (%.1f min, load average %s before, %s after)" % (
            part, r["started"], r["finished"], r["minutes"], r["loadBefore"], r["loadAfter"]) for part, r in sorted(runs.items()))))
    out.append("- Machine: %s; **shared with other work** (2 cores; the load averages above include it), every "
               "process at niceness %d or more, one at a time." % (meta["machine"], NICE))
    out.append("- polyDual: `%s` (%s), OMP_NUM_THREADS=%s. OpenFOAM %s (Debian): `checkMesh -allGeometry`, "
               "`gmshToFoam`, `polyDualMesh %s`. Gmsh %s." % (meta["polyDual"], meta["polyDualVersion"], THREADS,
                                                            meta["openfoam"], " ".join(POLYDUALMESH_ARGS), meta["gmsh"]))
    out.append("- Figures are checkMesh's stdout, quoted as printed (its exit status is 0 whatever it finds). "
               "Face tets = the N of `***Error in face tets: N faces with low quality or negative volume "
               "decomposition tets.`, which counts face *sides* (owner and neighbour tets are tested apart); "
               "the number of distinct faces (the `lowQualityTetFaces` set it writes) follows in brackets. "
               "Concave faces = `*There are N faces with concave angles between consecutive edges`; warped = "
               "`*There are N faces with ratio between projected and actual area < 0.8` (0 where it prints "
               "`All face flatness OK.`), min flatness from `Face flatness (1 = flat, 0 = butterfly) : min`; "
               "concave cells = `***Concave cells (using face planes) found, number of cells: N`. "
               "Face tets and concave cells are `***` checks, counted in `Failed N mesh checks.` (as are small "
               "interpolation weight, volume ratio and determinant, which appear in part B's totals); "
               "concave faces and warped faces are `*` notes, not counted.\n")

    # Part A
    cube = doc.get("cube") or []
    if cube:
        out.append("## A. The unit cube (`tutorials/cube/cube.geo`) at three Gmsh sizes\n")
        out.append("polyDual: `polyDual cube_S.msh -case DIR [options]`; before = `-qualityTarget 0`, default = "
                   "target 60. OpenFOAM: `gmshToFoam cube_S.msh` then `polyDualMesh %s`, as `test/cad/sweep.py` "
                   "runs it (`bench/run_bench.py` uses 60: the same on a cube, whose features are its 90-degree edges; "
                   "neither passes `-concaveMultiCells` or `-splitAllFaces`).\n" % " ".join(POLYDUALMESH_ARGS))
        out.append("| size | tets | variant | cells | non-orth max | average | max skewness | face tets (faces) | "
                   "concave faces (max angle) | warped faces (min flatness) | concave cells | total volume | verdict |")
        out.append("|---|---:|---|---:|---:|---:|---:|---|---|---|---:|---|---|")
        for r in cube:
            if r.get("error"):
                out.append("| %s | %d | %s | %s |" % (r["size"], r["tets"], r["variant"], r["error"][:80]))
                continue
            vol = r.get("totalVolume")
            rel = "" if vol is None else " (%+.1e)" % ((vol - r["primalVolume"]) / r["primalVolume"])
            out.append("| %s | %d | %s | %s | %s | %s | %s | %s (%s) | %s (%s) | %s (%s) | %s | %s%s | %s |" % (
                r["size"], r["tets"], r["variant"], r.get("cells"), _f(r.get("maxNonOrth"), 2),
                _f(r.get("avgNonOrth"), 2), _f(r.get("maxSkewness"), 3), _f(r.get("faceTetErrors")),
                r.get("faceTetFaces"), _f(r.get("concaveFaces")), _f(r.get("maxConcaveAngle"), 1),
                _f(r.get("warpedFaces")), _f(r.get("minFlatness"), 3), _f(r.get("concaveCells")),
                "%.10g" % vol if vol is not None else "-", rel, r.get("verdict")))
        failing = {tuple(failed_checks(r)) for r in cube if not r.get("error")}
        if len(failing) == 1:
            out.append("\nEvery cube case, polyDual's and OpenFOAM's, fails the same checks: %s." % ", ".join(
                "`%s`" % c for c in failing.pop()))
        else:
            out.append("\nFailed checks: %s." % "; ".join("%s %s: %s" % (r["size"], r["variant"], ", ".join(failed_checks(r)))
                                                        for r in cube if not r.get("error")))
        out.append("\nTotal volume: checkMesh's `Total volume`, in brackets its relative difference from the primal "
                   "tets' volume (computed from the .msh with numpy).\n")
        out.append("polyDual's own summary (`time` = its wall time, one run each on the shared machine; the "
                   "quality line is absent where no face is above the target, or the stage is off):\n")
        out.append("| size | variant | time s | polyDual's quality line | self-crossing faces |")
        out.append("|---|---|---:|---|---|")
        for r in cube:
            if "options" in r:
                out.append("| %s | %s | %s | %s | %s |" % (r["size"], r["variant"], _f(r.get("time"), 3),
                                                           ("`%s`" % r["qualityLine"]) if r.get("qualityLine") else "-",
                                                           folded_cell(r.get("folded"))))
            elif "pipelineSeconds" in r:
                out.append("| %s | %s | %s (both tools, wall) | - | - |" % (r["size"], r["variant"], _f(r["pipelineSeconds"], 2)))
        out.append("\nSelf-crossing faces: of the faces with a point the stage moved, how many cross themselves "
                   "(two edges that share no point intersect, in the face's best-fit plane: a 'butterfly', "
                   "checkMesh's flatness near 0), after the stage (before it, same faces); computed by this "
                   "script with numpy from the two polyMesh directories, not by checkMesh.\n")
        out.append("")

    # Part B
    corpus = doc.get("corpus") or []
    if corpus:
        names = [n for n, _ in CORPUS_VARIANTS]
        b_name, d_name = names[0], names[1]
        levels = sorted({r["level"] for r in corpus})
        out.append("## B. The generated CAD corpus (`build/test-work/cad/meshes`)\n")
        out.append("%d meshes (levels %s; %s), each dualled %s (`-qualityTarget 0`) and %s (target 60). "
                   "Each cell: worst / median over the class's meshes (worst = max, or min for flatness), "
                   "%s -> %s.\n" % (len(corpus), ", ".join("s%d" % lv for lv in levels), runs.get("B", {}).get("subset", "all"),
                                   b_name, d_name, b_name, d_name))
        classes = sorted({r["class"] for r in corpus})
        figs = [("maxNonOrth", "max non-orth", max, 1), ("avgNonOrth", "avg non-orth", max, 2),
                ("maxSkewness", "max skewness", max, 2), ("faceTetErrors", "face tets", max, 0),
                ("concaveCells", "concave cells", max, 0), ("warpedFaces", "warped faces", max, 0),
                ("minFlatness", "min flatness", min, 3)]
        out.append("| class | meshes | " + " | ".join("%s %s | %s" % (label, b_name, d_name) for _, label, _, _ in figs) + " |")
        out.append("|---|---:|" + "---|---|" * len(figs))
        for c in classes + ["**all**"]:
            rs = [r for r in corpus if c == "**all**" or r["class"] == c]
            cells = []
            for key, _, worst, digits in figs:
                for n in names:
                    cells.append(worst_median([r[n] for r in rs], key, worst, digits))
            out.append("| %s | %d | %s |" % (c, len(rs), " | ".join(cells)))
        out.append("")

        # Totals: sums of the counts, meshes with any, meshes where the stage raised / lowered it.
        out.append("Totals over the %d meshes (sum over meshes; meshes with any; meshes where %s has more "
                   "/ fewer than %s):\n" % (len(corpus), d_name, b_name))
        out.append("| figure | sum %s | sum %s | meshes with any, %s | %s | %s higher | %s lower |" % (
            b_name, d_name, b_name, d_name, d_name, d_name))
        out.append("|---|---:|---:|---:|---:|---:|---:|")
        for key, label in (("faceTetErrors", "face tets (face sides)"), ("faceTetFaces", "face tets (distinct faces)"),
                           ("concaveCells", "concave cells"), ("warpedFaces", "warped faces"),
                           ("concaveFaces", "concave faces"), ("skewFaces", "highly skew faces (> 4)"),
                           ("smallWeightFaces", "faces with small interpolation weight (< 0.05)"),
                           ("smallVolumeRatioFaces", "faces with small volume ratio (< 0.01)"),
                           ("smallDeterminantCells", "cells with small determinant (< 0.001)"),
                           ("severeNonOrth", "severely non-orthogonal faces (> 70)"), ("failedChecks", "failed checks")):
            bv = [r[b_name].get(key) or 0 for r in corpus]
            dv = [r[d_name].get(key) or 0 for r in corpus]
            out.append("| %s | %d | %d | %d | %d | %d | %d |" % (
                label, sum(bv), sum(dv), sum(1 for x in bv if x), sum(1 for x in dv if x),
                sum(1 for x, y in zip(bv, dv) if y > x), sum(1 for x, y in zip(bv, dv) if y < x)))
        above = lambda n, t: sum(1 for r in corpus if (r[n].get("maxNonOrth") or 0) > t)
        out.append("")
        out.append("Max non-orthogonality above 60 deg: %d meshes %s, %d %s; above 65: %d -> %d; above 70: %d -> %d. "
                   "Meshes the stage changed (moved at least one point): %d." % (
                       above(b_name, 60), b_name, above(d_name, 60), d_name, above(b_name, 65), above(d_name, 65),
                       above(b_name, 70), above(d_name, 70), sum(1 for r in corpus if r[d_name].get("qualityMoved"))))
        fl = [r[d_name]["folded"] for r in corpus if r[d_name].get("folded")]
        out.append("Self-crossing faces among those with a moved point (numpy, see part A): %d after the stage, in %d "
                   "meshes (the same faces before it: %d)." % (sum(f["foldedAfter"] for f in fl),
                                                                sum(1 for f in fl if f["foldedAfter"]),
                                                                sum(f["foldedBefore"] for f in fl)))
        verdicts = lambda n: ", ".join("%s %d" % (v, c) for v, c in sorted(
            {v: sum(1 for r in corpus if r[n].get("verdict") == v) for v in {r[n].get("verdict") for r in corpus}}.items()))
        out.append("\n`checkMesh -allGeometry` verdicts, %s: %s; %s: %s. polyDual exit status other than 0: %s %d, %s %d.\n" % (
            b_name, verdicts(b_name), d_name, verdicts(d_name), b_name, sum(1 for r in corpus if r[b_name].get("exit") != 0),
            d_name, sum(1 for r in corpus if r[d_name].get("exit") != 0)))

        # The meshes the stage moved, one row each: what it did to every figure.
        moved = [r for r in corpus if r[d_name].get("qualityMoved")]
        if moved:
            out.append("The meshes the stage moved points in (%s -> %s):\n" % (b_name, d_name))
            out.append("| mesh | tets | points moved | max non-orth | avg non-orth | max skewness | face tets | "
                       "concave cells | warped faces | min flatness | self-crossing faces | verdict |")
            out.append("|---|---:|---:|---|---|---|---|---|---|---|---|---|")
            arrow = lambda r, key, digits: "%s -> %s" % (_f(r[b_name].get(key), digits), _f(r[d_name].get(key), digits))
            for r in moved:
                out.append("| %s | %d | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    r["mesh"], r["tets"], r[d_name]["qualityMoved"], arrow(r, "maxNonOrth", 2), arrow(r, "avgNonOrth", 3),
                    arrow(r, "maxSkewness", 3), arrow(r, "faceTetErrors", 0), arrow(r, "concaveCells", 0),
                    arrow(r, "warpedFaces", 0), arrow(r, "minFlatness", 3), folded_cell(r[d_name].get("folded")),
                    "%s -> %s" % (r[b_name].get("verdict"), r[d_name].get("verdict"))))
            out.append("")
    if doc.get("findings"):
        out.append("## What the numbers say\n")
        out.append("(Written by hand from the figures above; `--findings FILE` supplies it.)\n")
        out.append(doc["findings"].strip() + "\n")
    return "\n".join(out)


# ------------------------------------------------------------------ main

def machine():
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), "CPU")
    mem = next((int(line.split()[1]) / 1048576.0 for line in open("/proc/meminfo") if line.startswith("MemTotal")), 0)
    return "%s, %d cores, %.1f GB RAM, %s" % (cpu, os.cpu_count(), mem, platform.platform())


def main():
    global JSON_OUT, MD_OUT
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--part", default="AB", help="A (cube), B (corpus) or AB (default)")
    ap.add_argument("--levels", default=None, help="Part B: only these size levels, e.g. 0,3 (default: all)")
    ap.add_argument("--markdown-only", action="store_true", help="rewrite MD_OUT from JSON_OUT, run nothing")
    ap.add_argument("--findings", default=None, help="a Markdown file whose text becomes the closing section")
    ap.add_argument("--json", default=None, help="raw results (default %s)" % JSON_OUT)
    ap.add_argument("--out", default=None, help="the tables (default %s)" % MD_OUT)
    args = ap.parse_args()
    JSON_OUT = args.json or JSON_OUT
    MD_OUT = args.out or MD_OUT

    if args.markdown_only:
        doc = json.load(open(JSON_OUT))
    else:
        be_nice()
        os.makedirs(SCRATCH, exist_ok=True)
        ofenv = openfoam_environment()
        log = lambda s: print(s, flush=True)
        levels = [int(x) for x in args.levels.split(",")] if args.levels else None
        # A run of one part keeps the other part's results from an earlier run, but not the
        # closing text, written for the figures it replaces (--findings gives it again).
        doc = json.load(open(JSON_OUT)) if os.path.exists(JSON_OUT) else {}
        doc.pop("findings", None)
        runs = doc.setdefault("runs", {})
        for part, fn in (("A", lambda: part_a(ofenv, log)), ("B", lambda: part_b(ofenv, levels, log))):
            if part not in args.part:
                continue
            started = datetime.datetime.now()
            load_before = " ".join(open("/proc/loadavg").read().split()[:3])
            doc["cube" if part == "A" else "corpus"] = fn()
            finished = datetime.datetime.now()
            runs[part] = {"started": started.strftime("%Y-%m-%d %H:%M"), "finished": finished.strftime("%Y-%m-%d %H:%M"),
                          "minutes": round((finished - started).total_seconds() / 60, 1), "loadBefore": load_before,
                          "loadAfter": " ".join(open("/proc/loadavg").read().split()[:3])}
            if part == "B":
                runs[part]["subset"] = ("levels %s only" % args.levels) if args.levels else "all"
        version = subprocess.run([POLYDUAL, "-version"], capture_output=True, text=True).stdout.strip().replace("\n", " ")
        gmsh = subprocess.run([GMSH, "--version"], capture_output=True, text=True)
        doc["meta"] = {"json": JSON_OUT, "machine": machine(), "polyDual": POLYDUAL, "polyDualVersion": version,
                       "openfoam": ofenv.get("WM_PROJECT_VERSION"), "gmsh": (gmsh.stdout + gmsh.stderr).strip()}
        os.makedirs(os.path.dirname(JSON_OUT), exist_ok=True)
    if args.findings:
        doc["findings"] = open(args.findings).read()
    with open(JSON_OUT, "w") as f:
        json.dump(doc, f, indent=1)
    with open(MD_OUT, "w") as f:
        f.write(markdown(doc) + "\n")
    print("wrote %s and %s" % (JSON_OUT, MD_OUT))


if __name__ == "__main__":
    main()
