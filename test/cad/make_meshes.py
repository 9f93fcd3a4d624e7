#!/usr/bin/python3
"""Issue 17: meshes every part of parts.py at its 4 sizes (Gmsh, msh 2.2 ASCII), cached.

    /usr/bin/python3 test/cad/make_meshes.py [--jobs 2] [--class C[,C]] [--only PART[,PART]]
                                             [--levels 0,1,2,3] [--seed 17] [--list]

Sizes: level 0 = smallest feature / 2 (two elements across it), then geometric steps down to
level 3 = smallest feature / 4 (parts.sizes). Deterministic: one thread, Mesh.RandomSeed 1,
Delaunay 3D, the part rebuilt from its seed for every mesh. Each mesh is cached under
WORK/cad/meshes (WORK = $POLYDUAL_TEST_WORK or build/test-work) as <mesh id>_<key>.msh with a
sidecar .json (the part's metadata and the classification of the mesh's boundary nodes on the
model's points, curves and surfaces), the key a hash of (part id, seed, attempt, size, generator
source, Gmsh version), so a rerun only meshes what changed. Every part is built and meshed in
its own process (an OpenCASCADE crash or a hang costs that part one attempt, not the run); a
part Gmsh cannot mesh at one of its sizes is drawn again with the next attempt's seed (the
failure is cached and reported in the manifest, never dropped silently). Writes
WORK/cad/manifest.json: every mesh, every part's redraws and mesh failures.
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import parts  # noqa: E402

WORK = os.path.join(os.environ.get("POLYDUAL_TEST_WORK", os.path.join(ROOT, "build", "test-work")), "cad")
MESH_DIR = os.path.join(WORK, "meshes")
MANIFEST = os.path.join(WORK, "manifest.json")
PYTHON = "/usr/bin/python3"
# A part's four meshes take at most 6 s here (seed 23's slowest part: 5.4 s); Gmsh hung on
# seeds 22's and 23's thin_wall_5 at its first attempt, which cost 20 min a draw at 1200 s.
WORKER_TIMEOUT = 300

# Gmsh options of every mesh (the rest are Gmsh 4.8 defaults: Frontal-Delaunay 2D, mesh
# optimisation on, no curvature-based sizes, point sizes from Mesh.MeshSizeMax).
MESH_OPTIONS = [
    ("General.NumThreads", 1),
    ("Mesh.RandomSeed", 1),
    ("Mesh.Algorithm", 6),
    ("Mesh.Algorithm3D", 1),
    ("Mesh.MeshSizeMin", 0.0),
    ("Mesh.MeshSizeFromCurvature", 0),
    ("Mesh.MshFileVersion", 2.2),
    ("Mesh.Binary", 0),
    ("Mesh.SaveAll", 0),
]


def generator_hash():
    """The part generator's identity: parts.py, the mesh options, the Gmsh version."""
    import gmsh
    h = hashlib.sha1()
    with open(os.path.join(HERE, "parts.py"), "rb") as f:
        h.update(f.read())
    h.update(repr(MESH_OPTIONS).encode())
    h.update(gmsh.GMSH_API_VERSION.encode() if hasattr(gmsh, "GMSH_API_VERSION") else b"?")
    return h.hexdigest()[:10]


def mesh_id(part_id, level):
    return "%s_s%d" % (part_id, level)


def mesh_key(part_id, seed, attempt, size, level, gen):
    return hashlib.sha1(json.dumps([part_id, seed, attempt, repr(size), level, gen]).encode()).hexdigest()[:10]


def mesh_paths(part_id, level, key):
    base = os.path.join(MESH_DIR, "%s_%s" % (mesh_id(part_id, level), key))
    return base + ".msh", base + ".json"


def failure_marker(part_id, seed, attempt, gen):
    return os.path.join(MESH_DIR, "%s_seed%d_a%d_%s.failed" % (part_id, seed, attempt, gen))


# ------------------------------------------------------------------ the worker (one part)

def classify(gmsh):
    """The model's points, curves and surfaces: type, adjacency, physical groups, and the mesh
    nodes classified on each (interior nodes are not listed)."""
    m = gmsh.model
    embedded = {}
    for d, v in m.getEntities(3):
        for dd, t in m.mesh.getEmbedded(3, v):
            embedded[(dd, t)] = v
    phys = {}
    for d, t in m.getPhysicalGroups():
        name = m.getPhysicalName(d, t)
        for e in m.getEntitiesForPhysicalGroup(d, t):
            phys.setdefault((d, int(e)), []).append(name)
    vol_phys = {v: tuple(phys.get((3, v), [])) for d, v in m.getEntities(3)}
    ents = []
    for dim in (0, 1, 2):
        for d, t in m.getEntities(dim):
            up, down = m.getAdjacencies(dim, t)
            nodes, _, _ = m.mesh.getNodes(dim, t, includeBoundary=False, returnParametricCoord=False)
            e = {"dim": dim, "tag": int(t), "type": m.getType(dim, t), "up": [int(u) for u in up],
                 "down": [int(x) for x in down], "physical": phys.get((dim, int(t)), []),
                 "embeddedIn": embedded.get((dim, int(t))), "bbox": [round(x, 6) for x in m.getBoundingBox(dim, t)],
                 "nodes": [int(n) for n in nodes]}
            if dim == 2:
                if e["embeddedIn"] is not None:
                    e["kind"] = "embedded"  # inside a volume, free edges
                elif len(up) == 1:
                    e["kind"] = "boundary"
                elif len(up) == 2:
                    same = vol_phys.get(int(up[0])) == vol_phys.get(int(up[1])) and vol_phys.get(int(up[0]))
                    e["kind"] = "internal" if same else "interface"
                else:
                    e["kind"] = "other(%d volumes)" % len(up)
            ents.append(e)
    kinds = {e["tag"]: e.get("kind") for e in ents if e["dim"] == 2}
    for e in ents:
        if e["dim"] == 1:
            sk = sorted(kinds.get(s, "?") for s in e["up"])
            e["surfaceKinds"] = sk
            if e["embeddedIn"] is not None:
                e["kind"] = "embedded curve"
            elif "embedded" in sk and sk.count("embedded") == 1 and len(sk) == 1:
                e["kind"] = "free edge"
            elif "embedded" in sk:
                e["kind"] = "embedded surface edge on " + "+".join(k for k in sk if k != "embedded")
            else:
                e["kind"] = "+".join(sk)
    return ents


def set_options(gmsh, size):
    for k, v in MESH_OPTIONS:
        gmsh.option.setNumber(k, v)
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)


def mesh_one(gmsh, meta, level, size, msh, sidecar):
    """Meshes the current model at `size`; writes msh and its sidecar. Returns the record, or
    raises RuntimeError with Gmsh's error messages."""
    set_options(gmsh, size)
    gmsh.logger.start()
    t0 = time.time()
    err = None
    try:
        gmsh.model.mesh.generate(3)
    except Exception as e:
        err = str(e)
    seconds = time.time() - t0
    log = gmsh.logger.get()
    gmsh.logger.stop()
    errors = [line for line in log if line.startswith("Error")]
    warnings = [line for line in log if line.startswith("Warning")]
    if err or errors:
        raise RuntimeError("Gmsh: %s" % "; ".join(([err] if err else []) + errors)[:600])
    ntets = 0
    for d, v in gmsh.model.getEntities(3):
        types, tags, _ = gmsh.model.mesh.getElements(3, v)
        n = sum(len(t) for ty, t in zip(types, tags) if ty == 4)
        if n == 0:
            raise RuntimeError("Gmsh left volume %d without tetrahedra" % v)
        ntets += n
    node_tags, _, _ = gmsh.model.mesh.getNodes()
    tmp = "%s.tmp%d.msh" % (msh, os.getpid())
    gmsh.write(tmp)
    rec = {"mesh": mesh_id(meta["part"], level), "part": meta["part"], "class": meta["class"], "level": level,
           "size": size, "tets": ntets, "nodes": len(node_tags), "meshSeconds": round(seconds, 2),
           "gmshWarnings": len(warnings), "msh": msh, "meta": meta}
    side = dict(rec)
    side["entities"] = classify(gmsh)
    side["warnings"] = warnings[:20]
    with open(sidecar + ".tmp", "w") as f:
        json.dump(side, f)
    os.replace(sidecar + ".tmp", sidecar)
    os.replace(tmp, msh)
    return rec


def worker(part_id, seed, start_attempt, levels):
    """Builds and meshes one part; prints 'ATTEMPT n' lines while working and 'RESULT {json}'."""
    import gmsh
    gen = generator_hash()
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    os.makedirs(MESH_DIR, exist_ok=True)
    failures = []
    for a in range(start_attempt):  # the earlier attempts' failures, for the report
        if os.path.exists(failure_marker(part_id, seed, a, gen)):
            with open(failure_marker(part_id, seed, a, gen)) as f:
                failures.append(f.read().strip())
    attempt = start_attempt
    redraws = []
    while attempt < parts.MAX_ATTEMPTS:
        marker = failure_marker(part_id, seed, attempt, gen)
        if os.path.exists(marker):
            with open(marker) as f:
                failures.append(f.read().strip())
            attempt += 1
            continue
        print("ATTEMPT %d" % attempt, flush=True)
        try:
            meta = parts.build_part(gmsh, part_id, seed, attempt)
        except RuntimeError as e:  # no valid draw left
            failures.append(str(e))
            break
        redraws += meta["redraws"]
        attempt = meta["attempt"]
        built = True  # the model in Gmsh is freshly built for this attempt
        records, failed = [], None
        for level in levels:
            size = meta["sizes"][level]
            key = mesh_key(part_id, seed, attempt, size, level, gen)
            msh, side = mesh_paths(part_id, level, key)
            if os.path.exists(msh) and os.path.exists(side):
                with open(side) as f:
                    s = json.load(f)
                records.append({k: s[k] for k in ("mesh", "part", "class", "level", "size", "tets", "nodes",
                                                  "meshSeconds", "gmshWarnings", "msh")})
                continue
            if not built:
                m2 = parts.build_part(gmsh, part_id, seed, attempt)
                assert m2["attempt"] == attempt and m2["feature"] == meta["feature"], "the rebuild differs"
            built = False
            try:
                rec = mesh_one(gmsh, meta, level, size, msh, side)
            except RuntimeError as e:
                failed = "attempt %d, level %d (size %.4g): %s" % (attempt, level, size, e)
                break
            rec.pop("meta")
            records.append(rec)
        if failed is None:
            meta["redraws"] = redraws
            meta["meshFailures"] = failures
            print("RESULT " + json.dumps({"part": part_id, "meta": meta, "meshes": records}), flush=True)
            gmsh.finalize()
            return 0
        with open(marker, "w") as f:
            f.write(failed + "\n")
        # Gmsh is not reliable after a failed generate(): a fresh process takes the next attempt
        print("RETRY %d" % (attempt + 1), flush=True)
        gmsh.finalize()
        return 0
    print("RESULT " + json.dumps({"part": part_id, "meta": None, "meshes": [], "meshFailures": failures,
                                  "redraws": redraws, "error": "no attempt could be meshed"}), flush=True)
    gmsh.finalize()
    return 0


# ------------------------------------------------------------------ the parent

def run_part(part_id, seed, levels, log=print):
    """Runs the worker of one part in a subprocess, relaunching it after a crash or a timeout
    from the next attempt on. Returns the worker's result dict."""
    start = 0
    notes = []
    while start < parts.MAX_ATTEMPTS:
        cmd = [PYTHON, os.path.abspath(__file__), "--worker", part_id, "--seed", str(seed), "--start-attempt", str(start),
               "--levels", ",".join(map(str, levels))]
        t0 = time.time()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=WORKER_TIMEOUT)
            out, rc = p.stdout, p.returncode
            why = "exit %d: %s" % (rc, p.stderr.strip()[-300:])
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            rc, why = None, "timeout after %d s" % WORKER_TIMEOUT
        retry = [int(line.split()[1]) for line in out.splitlines() if line.startswith("RETRY ")]
        if retry:
            start = retry[-1]
            continue
        for line in out.splitlines():
            if line.startswith("RESULT "):
                res = json.loads(line[7:])
                res["seconds"] = round(time.time() - t0, 1)
                if notes:
                    res["workerNotes"] = notes
                    if res.get("meta"):
                        res["meta"]["meshFailures"] = notes + res["meta"].get("meshFailures", [])
                return res
        attempts = [int(line.split()[1]) for line in out.splitlines() if line.startswith("ATTEMPT ")]
        last = attempts[-1] if attempts else start
        note = "attempt %d: worker died (%s)" % (last, why)
        log("  %s: %s" % (part_id, note))
        notes.append(note)
        # cache the crash like a mesh failure, so the rerun goes straight to the next attempt
        import gmsh  # noqa: F401  (only for the generator hash)
        with open(failure_marker(part_id, seed, last, generator_hash()), "w") as f:
            f.write(note + "\n")
        start = last + 1
    return {"part": part_id, "meta": None, "meshes": [], "meshFailures": notes, "error": "every attempt crashed"}


def select_parts(classes=None, only=None):
    ids = parts.part_ids()
    if classes:
        ids = [p for p in ids if parts.split_id(p)[0] in classes]
    if only:
        keep = set()
        for o in only:
            keep |= {p for p in ids if p == o or o.startswith(p + "_s")}
        ids = [p for p in ids if p in keep]
    return ids


def ensure(part_list=None, seed=parts.BASE_SEED, jobs=2, levels=(0, 1, 2, 3), log=print, write_manifest=True):
    """Meshes (or finds in the cache) every part of part_list at `levels`; returns the manifest
    dict {'meshes': [...], 'parts': {...}, 'failed': [...]}."""
    os.makedirs(MESH_DIR, exist_ok=True)
    # Imported here, in the main thread: the module installs a signal handler when first
    # imported, which Python refuses in a worker thread (run_part needs it after a crash).
    import gmsh  # noqa: F401
    part_list = part_list or parts.part_ids()
    t0 = time.time()
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as ex:
        futs = {ex.submit(run_part, p, seed, list(levels), log): p for p in part_list}
        for fut in concurrent.futures.as_completed(futs):
            res = fut.result()
            results[res["part"]] = res
            m = res.get("meta") or {}
            log("%-20s %s  %s  %.1fs%s%s" % (
                res["part"], ("attempt %d" % m["attempt"]) if m.get("attempt") is not None else "FAILED",
                " ".join("s%d:%d" % (r["level"], r["tets"]) for r in res["meshes"]), res.get("seconds", 0),
                ("  redraws %d" % len(m.get("redraws", []))) if m.get("redraws") else "",
                ("  mesh failures: " + " | ".join(m.get("meshFailures") or res.get("meshFailures") or [])) if (m.get("meshFailures") or res.get("meshFailures")) else ""))
    manifest = {"seed": seed, "generator": generator_hash(), "levels": list(levels), "seconds": round(time.time() - t0, 1),
                "meshes": [], "parts": {}, "failed": []}
    for p in part_list:
        res = results[p]
        if not res.get("meta") or not res["meshes"]:
            manifest["failed"].append({"part": p, "why": res.get("error"), "meshFailures": res.get("meshFailures")})
            continue
        manifest["parts"][p] = res["meta"]
        manifest["meshes"] += sorted(res["meshes"], key=lambda r: r["level"])
    if write_manifest:
        tmp = MANIFEST + ".tmp"
        with open(tmp, "w") as f:
            json.dump(manifest, f, indent=1)
        os.replace(tmp, MANIFEST)
    return manifest


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--class", dest="classes", default=None, help="comma-separated part classes")
    ap.add_argument("--only", default=None, help="comma-separated part ids (or mesh ids)")
    ap.add_argument("--levels", default="0,1,2,3")
    ap.add_argument("--seed", type=int, default=parts.BASE_SEED)
    ap.add_argument("--list", action="store_true", help="print the meshes of the manifest and exit")
    ap.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--start-attempt", type=int, default=0, help=argparse.SUPPRESS)
    a = ap.parse_args()
    levels = [int(x) for x in a.levels.split(",")]
    if a.worker:
        return worker(a.worker, a.seed, a.start_attempt, levels)
    if a.list:
        with open(MANIFEST) as f:
            m = json.load(f)
        for r in m["meshes"]:
            print("%-24s %7d tets  size %.4g  %s" % (r["mesh"], r["tets"], r["size"], r["msh"]))
        return 0
    ids = select_parts(a.classes.split(",") if a.classes else None, a.only.split(",") if a.only else None)
    partial = bool(a.classes or a.only or levels != [0, 1, 2, 3])
    m = ensure(ids, a.seed, a.jobs, levels, write_manifest=not partial)
    n = len(m["meshes"])
    tets = [r["tets"] for r in m["meshes"]]
    print("%d meshes of %d parts (%d parts failed) in %.0f s; tets %d-%d, median %d, %d above 30k, %d above 60k%s" % (
        n, len(m["parts"]), len(m["failed"]), m["seconds"], min(tets) if tets else 0, max(tets) if tets else 0,
        sorted(tets)[len(tets) // 2] if tets else 0, sum(t > 30000 for t in tets), sum(t > 60000 for t in tets),
        "" if partial else "; wrote " + MANIFEST))
    return 0


if __name__ == "__main__":
    sys.exit(main())
