#!/usr/bin/python3
"""Issue 17: polyDual on the generated CAD parts, side by side with OpenFOAM's own pipeline.

    POLYDUAL_BIN=/work/cadbin /usr/bin/python3 test/cad/sweep.py [--jobs 2] [--class C[,C]]
        [--only ID[,ID]] [--levels 0,1] [--slice] [--no-openfoam] [--out FILE] [--json FILE]
        [--compare OLD.json] [--openfoam-from EARLIER.json]

For every mesh of make_meshes.py (meshed first if missing): polyDual with default options into
a fresh case, its exit status, wall time and repair summary; OpenFOAM checkMesh on the result
(verdict, failed checks, non-orthogonality, skewness); the dual's total volume (divergence
theorem over its boundary, pdtest's numpy reader) against the primal's (the tets of the .msh,
numpy). With OpenFOAM: gmshToFoam + polyDualMesh 30 -overwrite + checkMesh on the same mesh,
judged by the same criteria. Acceptance (polyDual): exit status 0, `Mesh OK.`, max
non-orthogonality < 70, max skewness < 4, volume equal to the primal's to 1e-9 relative.

Writes test/cad/RESULTS.md (full, unfiltered runs only, or --out) and WORK/cad/results.json
(every figure, and for failing meshes where the bad cells are: each cell's centre, figures and
the model entity its primal point lies on, from the mesh's sidecar). --compare OLD.json prints
the meshes whose pass/fail changed against an earlier results.json.
"""
import argparse
import concurrent.futures
import datetime
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "test", "integration"))
sys.path.insert(0, os.path.join(ROOT, "test", "corpus"))
sys.path.insert(0, HERE)
import pdtest as t  # noqa: E402
import make_meshes as mm  # noqa: E402
import parts  # noqa: E402

NONORTH_LIMIT = 70.0
SKEW_LIMIT = 4.0
VOLUME_TOL = 1e-9
TIMEOUT = 900
CASES = os.path.join(mm.WORK, "cases")
RESULTS_JSON = os.path.join(mm.WORK, "results.json")
LEVELS = (0, 1, 2, 3)


# ------------------------------------------------------------------ the Alltest slice

def in_slice(mesh_id):
    """The fixed slice: part k of every class at level L <= 2 with (2k + L) % 5 == 0, i.e.
    parts 0 and 5 at level 0, 2 and 7 at level 1, 4 and 9 at level 2: 6 meshes per class."""
    m = re.match(r"(.+)_(\d+)_s(\d)$", mesh_id)
    k, level = int(m.group(2)), int(m.group(3))
    return level <= 2 and (2 * k + level) % 5 == 0


SEED = parts.BASE_SEED  # the parts' base seed of this run (--seed)

def slice_ids():
    return [mm.mesh_id(p, lv) for p in parts.part_ids() for lv in (0, 1, 2) if in_slice(mm.mesh_id(p, lv))]


def mesh_records(ids, cases, seed=parts.BASE_SEED):
    """The manifest records of the meshes `ids` (made if missing) of the parts drawn with base
    seed `seed`, keyed by mesh id ('_failed': the parts Gmsh could not mesh); the polyDual cases
    go under WORK/cad/<cases>, apart from a concurrent sweep's. For the unittest modules that
    check the slice."""
    global CASES
    CASES = os.path.join(mm.WORK, cases)
    partids = sorted({i.rsplit("_s", 1)[0] for i in ids})
    levels = sorted({int(i.rsplit("_s", 1)[1]) for i in ids})
    manifest = mm.ensure(partids, seed=seed, jobs=2, levels=levels, log=lambda *a: None, write_manifest=False)
    recs = {r["mesh"]: r for r in manifest["meshes"]}
    recs["_failed"] = manifest["failed"]
    return recs


def add_mesh_tests(case_class, ids):
    """One test method per mesh id on case_class, each calling case_class.check(mesh_id)."""
    def make(mesh_id):
        def test(self):
            self.check(mesh_id)
        test.__doc__ = mesh_id
        return test
    for mesh_id in ids:
        setattr(case_class, "test_" + mesh_id, make(mesh_id))


# ------------------------------------------------------------------ primal mesh (numpy)

def read_msh22(path):
    """Nodes (tags, xyz) and tetrahedra (node tags) of a Gmsh msh 2.2 ASCII file."""
    with open(path) as f:
        text = f.read()
    a = text.index("$Nodes") + len("$Nodes")
    b = text.index("$EndNodes")
    body = text[a:b].split("\n", 2)[2]
    arr = np.array(body.split(), dtype=float).reshape(-1, 4)
    tags = arr[:, 0].astype(np.int64)
    xyz = arr[:, 1:]
    a = text.index("$Elements") + len("$Elements")
    b = text.index("$EndElements")
    tets = []
    for line in text[a:b].split("\n")[2:]:
        p = line.split()
        if len(p) > 2 and p[1] == "4":
            tets.append(p[-4:])
    tets = np.array(tets, dtype=np.int64).reshape(-1, 4)
    return tags, xyz, tets


def primal_volume(tags, xyz, tets):
    index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    index[tags] = np.arange(len(tags))
    p = xyz[index[tets]]
    v = np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6.0
    return float(np.abs(v).sum()), int((v < 0).sum())


# ------------------------------------------------------------------ polyDual's report

def parse_polydual(text):
    r = {}
    m = re.search(r"repaired (\d+) cells \((\d+) failed the quality limits; (\d+) split at re-entrant edges into (\d+) cells, "
                  r"(\d+) primal face centres inserted, (\d+) rounds\); (\d+) cells still fail", text)
    if m:
        (r["repaired"], r["badBeforeRepair"], r["split"], r["splitPieces"], r["insertedCentres"], r["repairRounds"],
         r["stillFail"]) = (int(x) for x in m.groups())
    elif "repaired 0 cells" in text:
        r.update(repaired=0, badBeforeRepair=0, stillFail=0)
    m = re.search(r"max non-orthogonality ([-\d.e+]+) deg, max skewness ([-\d.e+]+)", text)
    if m:
        r["pdMaxNonOrth"], r["pdMaxSkew"] = float(m.group(1)), float(m.group(2))
    m = re.search(r"\n\s+cells (\d+)\s+faces (\d+)", text)
    if m:
        r["cells"] = int(m.group(1))
    m = re.search(r"time ([\d.]+) s, peak memory ([\d.]+) MB", text)
    if m:
        r["pdSeconds"], r["pdMB"] = float(m.group(1)), float(m.group(2))
    m = re.search(r"volume ([-\d.e+]+) \(primal ([-\d.e+]+), relative change ([-\d.e+]+)\)", text)
    if m:
        r["pdRelChange"] = float(m.group(3))
    m = re.search(r"\n\s+regions (\d+):", text)
    r["regions"] = int(m.group(1)) if m else None
    r["faceZones"] = re.findall(r"faceZone (\S+): (\d+) faces", text)
    r["summaryLines"] = [line.strip() for line in text.splitlines()
                         if re.search(r"repair|still fail|warning|cap tets|internal surfaces|last resort|split the cell|refined the cell|\.\.\. and \d+ more", line)]
    r["repairSites"] = [(w, int(p), float(x), float(y), float(z)) for w, p, x, y, z in
                        re.findall(r"(split|refined) the cell of point (\d+) at \(([-\d.e+]+) ([-\d.e+]+) ([-\d.e+]+)\)", text)]
    return r


def failed_checks(text):
    """checkMesh's failing checks: its '***' lines and the topology lines that count as failures
    without them ('Faces with invalid vertex labels found, number of faces: 2', '(not OK)')."""
    out = []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("***") or re.search(r"found,\s+number of", s) or "(not OK)" in s:
            out.append(re.sub(r"\s+", " ", s.lstrip("*").strip()))
    return out


def short_check(c):
    for pat, fmt in ((r"Error in face pyramids: (\d+) faces", "pyramids %s"),
                     (r"Number of non-orthogonality errors: (\d+)", "non-orth>90 %s"),
                     (r"Max skewness = [\d.e+-]+, (\d+) highly skew", "skew>4 %s"),
                     (r"Zero or negative cell volume detected.*?(\d+)", "neg. volume"),
                     (r"Open cells found, max cell openness: ([\d.e+-]+), number of open cells (\d+)", "open cells"),
                     (r"Faces with invalid vertex labels found, number of faces: (\d+)", "invalid vertex labels %s"),
                     (r"Number of regions: (\d+)", "regions %s")):
        m = re.match(pat, c)
        if m:
            return fmt % m.group(1) if "%s" in fmt else fmt
    return c[:40]


# ------------------------------------------------------------------ where the bad cells are

class Locator:
    """Primal nodes of one mesh with the model entity each lies on (from the sidecar)."""

    def __init__(self, rec, tags, xyz):
        side = os.path.splitext(rec["msh"])[0] + ".json"
        with open(side) as f:
            self.side = json.load(f)
        self.tags, self.xyz = tags, xyz
        self.entity = {}
        self.ents = {}
        for e in self.side["entities"]:
            self.ents[(e["dim"], e["tag"])] = e
            for n in e["nodes"]:
                self.entity[n] = (e["dim"], e["tag"])

    def describe_node(self, i):
        tag = int(self.tags[i])
        key = self.entity.get(tag)
        if key is None:
            return {"node": tag, "xyz": [round(float(c), 6) for c in self.xyz[i]], "on": "interior"}
        e = self.ents[key]
        d = {"node": tag, "xyz": [round(float(c), 6) for c in self.xyz[i]],
             "on": {0: "point", 1: "curve", 2: "surface"}[e["dim"]] + " %d" % e["tag"], "type": e["type"]}
        if e["dim"] == 2:
            d["kind"] = e.get("kind")
        elif e["dim"] == 1:
            d["kind"] = e.get("kind")
        else:
            curves = [self.ents.get((1, c)) for c in e["up"]]
            kinds = sorted(set(c.get("kind") for c in curves if c))
            d["kind"] = "corner of %d curves (%s)" % (len(curves), ", ".join(kinds))
            d["curveTypes"] = sorted(c["type"] for c in curves if c)
        if e["physical"]:
            d["physical"] = e["physical"]
        return d

    def near(self, p, lo=None, hi=None):
        """Index of the primal node nearest p (among those inside [lo, hi] when given)."""
        cand = np.arange(len(self.xyz))
        if lo is not None:
            eps = 1e-9 + 1e-6 * float(np.max(hi - lo))
            inside = np.all((self.xyz >= lo - eps) & (self.xyz <= hi + eps), axis=1)
            if inside.any():
                cand = np.nonzero(inside)[0]
        d = np.linalg.norm(self.xyz[cand] - p, axis=1)
        return int(cand[np.argmin(d)]), float(d.min())


def bad_cells(case, locator, top=10):
    """The dual cells with a face failing the acceptance (pyramid < 0, non-orth > 70,
    skewness > 4), worst first, each with the primal point it belongs to."""
    import diagnose
    m = t.PolyMeshData(case)
    g = diagnose.Geometry(m)
    pc = g.per_cell()
    score = (np.maximum(0, -pc["minPyrRel"]) * 100 + np.maximum(0, pc["maxNonOrth"] - NONORTH_LIMIT)
             + 10 * np.maximum(0, pc["maxSkew"] - SKEW_LIMIT))
    bad = (pc["badPyrFaces"] > 0) | (pc["maxNonOrth"] > NONORTH_LIMIT) | (pc["maxSkew"] > SKEW_LIMIT)
    # topology: faces repeating a vertex (checkMesh: 'Faces with invalid vertex labels')
    dup = [f for f in range(m.nFaces) if len(set(m.face(f).tolist())) < len(m.face(f))]
    for f in dup:
        bad[m.owner[f]] = True
        score[m.owner[f]] += 1000
        if f < len(m.neighbour):
            bad[m.neighbour[f]] = True
            score[m.neighbour[f]] += 1000
    idx = np.nonzero(bad)[0]
    idx = idx[np.argsort(-score[idx], kind="stable")]
    offs, cf = g.cell_faces()
    out = []
    kinds = {}
    for n, c in enumerate(idx):
        faces = cf[offs[c]:offs[c + 1]]
        pts = np.unique(np.concatenate([m.face(int(f)) for f in faces]))
        lo, hi = m.points[pts].min(axis=0), m.points[pts].max(axis=0)
        i, dist = locator.near(g.cc[c], lo, hi)
        where = locator.describe_node(i)
        k = where.get("kind") if where["on"] != "interior" else "interior"
        k = "%s%s: %s" % (where["on"].split()[0], " (%s)" % where["type"] if where["on"].startswith("curve") else "", k)
        kinds[k] = kinds.get(k, 0) + 1
        if n < top:
            out.append({"cell": int(c), "centre": [round(float(x), 6) for x in g.cc[c]],
                        "maxNonOrth": round(float(pc["maxNonOrth"][c]), 2), "maxSkew": round(float(pc["maxSkew"][c]), 3),
                        "minPyrRel": float(pc["minPyrRel"][c]), "badPyrFaces": int(pc["badPyrFaces"][c]),
                        "primalPoint": where, "distance": round(dist, 6)})
    return {"count": int(len(idx)), "byKind": kinds, "worst": out, "facesRepeatingAVertex": len(dup)}


def locate_sites(sites, locator):
    out = []
    for w, p, x, y, z in sites:
        i, d = locator.near(np.array([x, y, z]))
        where = locator.describe_node(i)
        where["what"] = w
        out.append(where)
    return out


# ------------------------------------------------------------------ one mesh

def fresh(d):
    if os.path.exists(d):
        shutil.rmtree(d)
    os.makedirs(d)
    return d


def passes(r):
    return bool(r.get("exit") == 0 and r.get("verdict") == "Mesh OK" and r.get("maxNonOrth") is not None
                and r["maxNonOrth"] < NONORTH_LIMIT and (r.get("maxSkewness") or 0) < SKEW_LIMIT
                and r.get("volumeError") is not None and r["volumeError"] < VOLUME_TOL)


def verdict(c):
    if c["ok"]:
        return "Mesh OK"
    if c["failed"]:
        return "Failed %d" % c["failed"]
    return "crash (checkMesh)"


def check_case(case, res, primalV):
    try:
        c = t.checkMesh(case)
    except subprocess.TimeoutExpired:
        res["verdict"] = "timeout (checkMesh)"
        return
    res["verdict"] = verdict(c)
    res["failedChecks"] = failed_checks(c["text"])
    for k in ("cells", "maxNonOrth", "avgNonOrth", "severeNonOrth", "maxSkewness"):
        res[k] = c[k]
    try:
        v = t.PolyMeshData(case).total_volume()
        res["volume"] = v
        res["volumeError"] = abs(v - primalV) / abs(primalV)
    except Exception as e:
        res["volumeError"] = None
        res["volumeNote"] = repr(e)[:200]


def run_polydual(rec, locate=True):
    """polyDual (default options) + checkMesh + volume on one mesh record of the manifest."""
    msh = rec["msh"]
    tags, xyz, tets = read_msh22(msh)
    pv, inverted = primal_volume(tags, xyz, tets)
    res = {"mesh": rec["mesh"], "part": rec["part"], "class": rec["class"], "level": rec["level"], "size": rec["size"],
           "tets": int(len(tets)), "nodes": int(len(tags)), "primalVolume": pv, "invertedTets": inverted, "msh": msh}
    case = fresh(os.path.join(CASES, rec["mesh"], "polyDual"))
    res["case"] = case
    t0 = time.time()
    try:
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), msh, "-case", case], capture_output=True, text=True, timeout=TIMEOUT)
        res["exit"] = p.returncode
        out = p.stdout
        res["stderr"] = p.stderr.strip()[-500:]
    except subprocess.TimeoutExpired:
        res["exit"], out = "timeout", ""
    res["wallSeconds"] = round(time.time() - t0, 3)
    res.update(parse_polydual(out))
    if os.path.exists(os.path.join(case, "constant", "polyMesh", "faces")) or os.path.exists(os.path.join(case, "constant", "polyMesh", "faces.gz")):
        check_case(case, res, pv)
    else:
        res["verdict"] = "no mesh (polyDual exit %s)" % res["exit"]
    res["pass"] = passes(res)
    if locate and not res["pass"]:
        try:
            loc = Locator(rec, tags, xyz)
            res["repairSitesAt"] = locate_sites(res.get("repairSites", []), loc)
            if res["verdict"].startswith(("Mesh OK", "Failed")):
                res["badCells"] = bad_cells(case, loc)
        except Exception as e:  # the diagnosis must never hide the row
            res["locateError"] = repr(e)[:300]
    return res


def run_openfoam(rec, primalV):
    msh = rec["msh"]
    case = fresh(os.path.join(CASES, rec["mesh"], "polyDualMesh"))
    t.ensure_system(case)
    res = {}
    t0 = time.time()
    try:
        p = t.run(". %s; gmshToFoam -case %s %s" % (t.OPENFOAM_ENV, case, msh), cwd=case, check=False, timeout=TIMEOUT)
        if p.returncode != 0 or "FOAM FATAL" in p.stdout + p.stderr:
            res["verdict"] = "crash (gmshToFoam)"
            res["log"] = (p.stdout + p.stderr)[-600:]
            return res
        p = t.run(". %s; polyDualMesh -case %s 30 -overwrite" % (t.OPENFOAM_ENV, case), cwd=case, check=False, timeout=TIMEOUT)
        if p.returncode != 0 or "FOAM FATAL" in p.stdout + p.stderr:
            res["verdict"] = "crash (polyDualMesh)"
            res["log"] = (p.stdout + p.stderr)[-600:]
            return res
    except subprocess.TimeoutExpired:
        res["verdict"] = "timeout"
        return res
    res["seconds"] = round(time.time() - t0, 2)
    check_case(case, res, primalV)
    res["exit"] = 0
    res["pass"] = passes(res)
    return res


def run_mesh(rec, openfoam=True):
    res = run_polydual(rec)
    if openfoam:
        res["openfoam"] = run_openfoam(rec, res["primalVolume"])
    return res


# ------------------------------------------------------------------ the table

def _f(x, fmt="%.1f"):
    return "-" if x is None else fmt % x


def _pass(r):
    return "yes" if r.get("pass") else "**no**"


def fail_kind(r):
    """A short description of why a polyDual row fails."""
    bits = []
    if r.get("exit") != 0:
        bits.append("exit %s" % r.get("exit"))
    if r.get("verdict") != "Mesh OK":
        bits.append("%s (%s)" % (r.get("verdict"), "; ".join(short_check(c) for c in r.get("failedChecks", [])) or "-"))
    if r.get("maxNonOrth") is not None and r["maxNonOrth"] >= NONORTH_LIMIT:
        bits.append("non-orth %.1f (%d > 70)" % (r["maxNonOrth"], r.get("severeNonOrth") or 0))
    if r.get("maxSkewness") is not None and r["maxSkewness"] >= SKEW_LIMIT:
        bits.append("skew %.2f" % r["maxSkewness"])
    if r.get("volumeError") is None or r["volumeError"] >= VOLUME_TOL:
        bits.append("volume error %s" % _f(r.get("volumeError"), "%.1e"))
    return ", ".join(bits)


def header(command, results, times):
    lines = ["# Issue 17: polyDual on generated CAD parts, side by side with OpenFOAM's pipeline\n"]
    lines.append("Made by `%s`  " % command)
    lines.append("on %s, %s (%d cores), %s.  " % (platform.node(), platform.platform(), os.cpu_count(),
                                                 datetime.datetime.now().strftime("%Y-%m-%d %H:%M")))
    try:
        commit = subprocess.run(["git", "-C", ROOT, "log", "-1", "--format=%h %s"], capture_output=True, text=True).stdout.strip()
        status = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no", "src", "applications"],
                                capture_output=True, text=True).stdout.strip()
    except Exception:
        commit, status = "?", ""
    pd = os.path.join(t.BIN, "polyDual")
    built = datetime.datetime.fromtimestamp(os.path.getmtime(pd)).strftime("%Y-%m-%d %H:%M")
    import hashlib
    with open(pd, "rb") as f:
        built += ", sha1 " + hashlib.sha1(f.read()).hexdigest()[:12]
    gv = subprocess.run(["gmsh", "--version"], capture_output=True, text=True)
    lines.append("Repository HEAD `%s`%s; polyDual binary `%s` built %s; Gmsh %s (Python API, OpenCASCADE); "
                 "OpenFOAM v1912 (Debian) for checkMesh, gmshToFoam and polyDualMesh.\n" % (
                     commit, " (src/applications modified in the work tree)" if status else "", pd, built,
                     (gv.stdout + gv.stderr).strip()))
    lines.append("Meshes: `test/cad/make_meshes.py` (parts from `test/cad/parts.py`, base seed %d; %s). "
                 "Each part at 4 uniform sizes: level 0 = smallest feature / 2 (two elements across it; walls 1.33 "
                 "elements thick), level 3 = smallest feature / 4, geometric in between. Gmsh: one thread, Mesh.RandomSeed 1, "
                 "Delaunay 3D, msh 2.2 ASCII.\n" % (SEED, times))
    lines.append("Acceptance (polyDual, default options): exit status 0, plain `checkMesh` prints `Mesh OK.`, max "
                 "non-orthogonality < 70, max skewness < 4, total volume equal to the primal's to 1e-9 relative (dual: "
                 "divergence theorem over its boundary faces, pdtest's numpy reader; primal: the .msh tets, numpy). "
                 "`gmshToFoam` + `polyDualMesh 30 -overwrite` (pDM30) is judged by the same four criteria.\n")
    return lines


def summary_tables(results):
    lines = []
    classes = list(parts.CLASSES)
    have_of = any(r.get("openfoam") for r in results)
    lines.append("## Pass counts by class and size level\n")
    lines.append("polyDual passes / meshes" + (" (pDM30 passes)" if have_of else "") + "; level 0 is the coarsest.\n")
    lines.append("| class | " + " | ".join("s%d" % lv for lv in LEVELS) + " | total |")
    lines.append("|---|" + "---|" * (len(LEVELS) + 1))

    def cell(rs):
        if not rs:
            return "-"
        s = "%d/%d" % (sum(r["pass"] for r in rs), len(rs))
        if have_of:
            s += " (%d)" % sum(bool((r.get("openfoam") or {}).get("pass")) for r in rs)
        return s
    for c in classes + ["all"]:
        rc = [r for r in results if c == "all" or r["class"] == c]
        if not rc:
            continue
        row = [cell([r for r in rc if r["level"] == lv]) for lv in LEVELS] + [cell(rc)]
        lines.append("| %s | %s |" % ("**all**" if c == "all" else c, " | ".join(row)))
    if have_of:
        lines.append("\npDM30 `Mesh OK.` (checkMesh alone, whatever the volume error) / meshes:\n")
        lines.append("| class | " + " | ".join("s%d" % lv for lv in LEVELS) + " | total |")
        lines.append("|---|" + "---|" * (len(LEVELS) + 1))
        for c in classes + ["all"]:
            rc = [r for r in results if c == "all" or r["class"] == c]
            if not rc:
                continue

            def okc(rs):
                return "%d/%d" % (sum((r.get("openfoam") or {}).get("verdict") == "Mesh OK" for r in rs), len(rs)) if rs else "-"
            lines.append("| %s | %s |" % ("**all**" if c == "all" else c,
                                          " | ".join([okc([r for r in rc if r["level"] == lv]) for lv in LEVELS] + [okc(rc)])))
    n = len(results)
    npass = sum(r["pass"] for r in results)
    lines.append("\npolyDual passes **%d of %d** meshes (exit 0 on %d; `Mesh OK.` on %d)." % (
        npass, n, sum(r.get("exit") == 0 for r in results), sum(r.get("verdict") == "Mesh OK" for r in results)))
    if have_of:
        of = [r.get("openfoam") or {} for r in results]
        lines.append("gmshToFoam + polyDualMesh 30: all four criteria on **%d of %d**; `Mesh OK.` on %d; crashes or timeouts on %d." % (
            sum(bool(o.get("pass")) for o in of), n, sum(o.get("verdict") == "Mesh OK" for o in of),
            sum(str(o.get("verdict", "")).startswith(("crash", "timeout")) for o in of)))
    lines.append("\n## Worst figures per class\n")
    lines.append("| class | meshes | tets | max non-orth | max skew | worst vol. error | max us/tet | max repaired | pDM30 max non-orth | pDM30 max skew | pDM30 worst vol. error |")
    lines.append("|---|" + "---|" * 10)
    for c in classes + ["all"]:
        rc = [r for r in results if c == "all" or r["class"] == c]
        if not rc:
            continue

        def mx(key, rows):
            v = [r.get(key) for r in rows if r.get(key) is not None]
            return max(v) if v else None
        of = [r.get("openfoam") or {} for r in rc]
        us = [1e6 * r["pdSeconds"] / r["tets"] for r in rc if r.get("pdSeconds")]
        lines.append("| %s | %d | %d-%d | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            "**all**" if c == "all" else c, len(rc), min(r["tets"] for r in rc), max(r["tets"] for r in rc),
            _f(mx("maxNonOrth", rc)), _f(mx("maxSkewness", rc), "%.2f"), _f(mx("volumeError", rc), "%.1e"),
            _f(max(us) if us else None, "%.1f"), mx("repaired", rc) if mx("repaired", rc) is not None else "-",
            _f(mx("maxNonOrth", of)), _f(mx("maxSkewness", of), "%.2f"), _f(mx("volumeError", of), "%.1e")))
    lines.append("\nus/tet: polyDual's own reported run time (read, dual, write) per primal tet; the coarse meshes "
                 "are dominated by fixed costs.")
    return lines


def failure_section(results):
    lines = ["\n## Failing polyDual meshes\n"]
    fails = [r for r in results if not r["pass"]]
    if not fails:
        lines.append("None.")
        return lines
    lines.append("Why each fails, polyDual's repair summary, and where the failing cells are: the model entity "
                 "(Gmsh point/curve/surface of the part, with its kind: boundary, interface between volumes, internal "
                 "surface cutting a volume, embedded surface with free edges) that the failing cell's primal point "
                 "lies on, counted over all failing cells (`results.json` has the worst cells' centres and figures).\n")
    for r in fails:
        bc = r.get("badCells") or {}
        where = "; ".join("%s x%d" % kv for kv in sorted(bc.get("byKind", {}).items(), key=lambda kv: -kv[1]))
        rep = [s for s in r.get("summaryLines", []) if s.startswith("repaired")]
        lines.append("- `%s` (%d tets): %s. %s%s" % (
            r["mesh"], r["tets"], fail_kind(r), ("polyDual: " + rep[0] + ". ") if rep else "",
            ("Failing cells: %d, at %s." % (bc.get("count", 0), where)) if bc else ""))
    return lines


def per_mesh_table(results, descs):
    lines = ["\n## Every mesh\n"]
    have_of = any(r.get("openfoam") for r in results)
    lines.append("| mesh | tets | cells | exit | checkMesh | failed checks | max non-orth | > 70 | max skew | vol. error | repaired | still fail | s | pass"
                 + (" | pDM30 checkMesh | non-orth | skew | vol. error | pass |" if have_of else " |"))
    lines.append("|---|" + "---|" * (13 + (5 if have_of else 0)))
    for r in results:
        of = r.get("openfoam") or {}
        fc = "; ".join(short_check(c) for c in r.get("failedChecks", [])) or "-"
        row = "| %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["mesh"], r["tets"], r.get("cells", "-"), r.get("exit"), r.get("verdict"), fc, _f(r.get("maxNonOrth")),
            r.get("severeNonOrth", "-"), _f(r.get("maxSkewness"), "%.2f"), _f(r.get("volumeError"), "%.1e"),
            r.get("repaired", "-"), r.get("stillFail", "-"), _f(r.get("pdSeconds"), "%.2f"), _pass(r))
        if have_of:
            row += " %s | %s | %s | %s | %s |" % (of.get("verdict", "-"), _f(of.get("maxNonOrth")), _f(of.get("maxSkewness"), "%.2f"),
                                                 _f(of.get("volumeError"), "%.1e"), _pass(of) if of else "-")
        lines.append(row)
    lines.append("\n## The parts\n")
    for p, d in descs.items():
        lines.append("- `%s`: %s (smallest feature %.3g; sizes %s; physical groups: %s%s)" % (
            p, d["desc"], d["feature"], "/".join("%.3g" % s for s in d["sizes"]),
            ", ".join(g.split(":", 1)[1] for g in d["groups"]) or "none",
            "; drawn at attempt %d" % d["attempt"] if d.get("attempt") else ""))
    return lines


def compare(old_path, results):
    with open(old_path) as f:
        old = {r["mesh"]: r for r in json.load(f)["results"]}
    changed = []
    for r in results:
        o = old.get(r["mesh"])
        if o is None:
            changed.append("%-26s new: %s" % (r["mesh"], "pass" if r["pass"] else "FAIL " + fail_kind(r)))
        elif bool(o.get("pass")) != bool(r["pass"]):
            changed.append("%-26s %s -> %s%s" % (r["mesh"], "pass" if o.get("pass") else "FAIL", "pass" if r["pass"] else "FAIL",
                                                 "" if r["pass"] else " (" + fail_kind(r) + ")"))
        of_o, of_n = (o.get("openfoam") or {}) if o else {}, r.get("openfoam") or {}
        if o and of_o and of_n and bool(of_o.get("pass")) != bool(of_n.get("pass")):
            changed.append("%-26s pDM30 %s -> %s" % (r["mesh"], "pass" if of_o.get("pass") else "FAIL", "pass" if of_n.get("pass") else "FAIL"))
    gone = sorted(set(old) - {r["mesh"] for r in results})
    print("compared with %s: %d changes%s" % (old_path, len(changed), (", %d meshes not in this run" % len(gone)) if gone else ""))
    for c in changed:
        print("  " + c)
    return changed


def line_of(r):
    of = r.get("openfoam") or {}
    return "%-26s %6d tets exit %-3s %-9s nonOrth %5s skew %5s vol %8s %s%s" % (
        r["mesh"], r["tets"], r.get("exit"), r.get("verdict"), _f(r.get("maxNonOrth")), _f(r.get("maxSkewness"), "%.2f"),
        _f(r.get("volumeError"), "%.1e"), "PASS" if r["pass"] else "FAIL " + fail_kind(r),
        ("  | pDM30 %s %s/%s %s" % (of.get("verdict"), _f(of.get("maxNonOrth")), _f(of.get("maxSkewness"), "%.2f"),
                                    "pass" if of.get("pass") else "fail")) if of else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--class", dest="classes", default=None)
    ap.add_argument("--only", default=None, help="comma-separated part or mesh ids")
    ap.add_argument("--levels", default=None, help="comma-separated size levels")
    ap.add_argument("--slice", action="store_true", help="only the fixed Alltest slice")
    ap.add_argument("--no-openfoam", action="store_true")
    ap.add_argument("--seed", type=int, default=parts.BASE_SEED,
                    help="base seed of the parts (default: the committed corpus's); another seed draws a fresh corpus (use its own POLYDUAL_TEST_WORK)")
    ap.add_argument("--openfoam-from", default=None,
                    help="an earlier results.json of the same meshes: OpenFOAM's figures from it instead of running its pipeline again (it does not depend on polyDual)")
    ap.add_argument("--out", default=None, help="table (default test/cad/RESULTS.md for a full run, else none; '-': stdout)")
    ap.add_argument("--json", default=None, help="results file (default WORK/cad/results.json)")
    ap.add_argument("--compare", default=None, help="an earlier results.json")
    a = ap.parse_args()
    global SEED
    SEED = a.seed
    classes = a.classes.split(",") if a.classes else None
    only = a.only.split(",") if a.only else None
    levels = [int(x) for x in a.levels.split(",")] if a.levels else list(LEVELS)
    full = not (classes or only or a.levels or a.slice or a.seed != parts.BASE_SEED)
    t0 = time.time()
    ids = mm.select_parts(classes, only)
    if a.slice:
        keep = {i.rsplit("_s", 1)[0] for i in slice_ids()}
        ids = [p for p in ids if p in keep]
    manifest = mm.ensure(ids, seed=a.seed, jobs=a.jobs, levels=(0, 1, 2, 3) if full else sorted(set(levels) | ({0, 1, 2} if a.slice else set())),
                         log=lambda *x: None, write_manifest=full)
    mesh_seconds = time.time() - t0
    recs = [r for r in manifest["meshes"] if r["level"] in levels]
    if only:
        recs = [r for r in recs if r["part"] in only or r["mesh"] in only or any(r["part"] == o for o in only)]
    if a.slice:
        recs = [r for r in recs if in_slice(r["mesh"])]
    print("%d meshes (meshing/cache check %.0f s; %d parts failed to mesh)" % (len(recs), mesh_seconds, len(manifest["failed"])), flush=True)
    t1 = time.time()
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(run_mesh, r, not (a.no_openfoam or a.openfoam_from)): r["mesh"] for r in recs}
        for fut in concurrent.futures.as_completed(futs):
            try:
                res = fut.result()
            except Exception as e:
                rec = next(r for r in recs if r["mesh"] == futs[fut])
                res = {"mesh": rec["mesh"], "part": rec["part"], "class": rec["class"], "level": rec["level"],
                       "tets": rec["tets"], "pass": False, "verdict": "sweep error", "error": repr(e)[:500]}
            results[res["mesh"]] = res
            print(line_of(res), flush=True)
    sweep_seconds = time.time() - t1
    if a.openfoam_from:
        with open(a.openfoam_from) as f:
            earlier = {r["mesh"]: r for r in json.load(f)["results"]}
        missing = [m for m in results if not (earlier.get(m) or {}).get("openfoam")]
        if missing:
            sys.exit("sweep: %s has no OpenFOAM figures for %d meshes (e.g. %s)" % (a.openfoam_from, len(missing), missing[0]))
        for m, res in results.items():
            res["openfoam"] = earlier[m]["openfoam"]
    ordered = [results[r["mesh"]] for r in recs]
    order = {p: i for i, p in enumerate(parts.part_ids())}
    ordered.sort(key=lambda r: (order[r["part"]], r["level"]))
    out_json = a.json or RESULTS_JSON
    gen_seconds = manifest.get("seconds")
    doc = {"date": datetime.datetime.now().isoformat(timespec="seconds"), "bin": t.BIN, "argv": sys.argv[1:],
           "meshSeconds": round(mesh_seconds, 1), "sweepSeconds": round(sweep_seconds, 1), "generator": manifest.get("generator"),
           "failedParts": manifest["failed"], "results": ordered}
    if a.compare:
        compare(a.compare, ordered)
    with open(out_json + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, default=float)
    os.replace(out_json + ".tmp", out_json)
    print("wrote", out_json)
    out = a.out if a.out else (os.path.join(HERE, "RESULTS.md") if full else None)
    if out:
        command = "POLYDUAL_BIN=%s /usr/bin/python3 test/cad/sweep.py %s" % (t.BIN, " ".join(sys.argv[1:]))
        times = "%d meshes of %d parts; %d parts could not be meshed%s; this run: meshing/cache check %.0f s, sweep %.0f s with %d jobs" % (
            len(manifest["meshes"]), len(manifest["parts"]), len(manifest["failed"]),
            (" (" + ", ".join(f["part"] for f in manifest["failed"]) + ")") if manifest["failed"] else "",
            mesh_seconds, sweep_seconds, a.jobs) + (
            "; OpenFOAM's figures from the earlier run %s of the same meshes (its pipeline does not depend on polyDual)" % os.path.basename(a.openfoam_from)
            if a.openfoam_from else "")
        descs = {p: manifest["parts"][p] for p in sorted({r["part"] for r in ordered}, key=lambda p: order[p])}
        lines = header(command.strip(), ordered, times) + summary_tables(ordered) + failure_section(ordered)
        if manifest["failed"]:
            lines.append("\n## Parts Gmsh could not mesh\n")
            for f in manifest["failed"]:
                lines.append("- `%s`: %s" % (f["part"], " | ".join(f.get("meshFailures") or [f.get("why") or "?"])[:600]))
        redrawn = [(p, d) for p, d in descs.items() if d.get("meshFailures")]
        if redrawn:
            lines.append("\n## Parts redrawn because Gmsh could not mesh a draw\n")
            for p, d in redrawn:
                lines.append("- `%s`: %s" % (p, " | ".join(d["meshFailures"])[:600]))
        lines += per_mesh_table(ordered, descs)
        text = "\n".join(lines) + "\n"
        if out == "-":
            print(text)
        else:
            with open(out, "w") as f:
                f.write(text)
            print("wrote", out)
    n = len(ordered)
    print("polyDual passes %d of %d; sweep %.0f s" % (sum(r["pass"] for r in ordered), n, sweep_seconds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
