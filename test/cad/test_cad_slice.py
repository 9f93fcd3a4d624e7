"""Issue 17: valid duals on generated CAD parts, the fixed slice. For each mesh of the slice
(sweep.in_slice: 6 meshes per part class, size levels 0-2, 54 in all), polyDual with default
options must exit 0 and give a dual on which OpenFOAM's checkMesh prints `Mesh OK.`, with max
non-orthogonality below 70 degrees, max skewness below 4, and the primal's total volume (the
.msh tets, numpy) to 1e-9 relative (the dual's by the divergence theorem, pdtest's reader).

Run alone as
    POLYDUAL_BIN=build POLYDUAL_TEST_WORK=build/test-work /usr/bin/python3 test/cad/test_cad_slice.py
(CAD_ONLY=mesh_id,mesh_id narrows it). Meshes come from make_meshes.py's cache (made if
missing: about half a minute on 2 cores); the whole sweep with OpenFOAM's pipeline beside it is
test/cad/sweep.py. Expected to fail on some meshes today (see test/cad/RESULTS.md)."""
import os
import sys
import unittest
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "integration"))
sys.path.insert(0, HERE)
import pdtest as t  # noqa: E402,F401
import sweep  # noqa: E402

IDS = os.environ["CAD_ONLY"].split(",") if os.environ.get("CAD_ONLY") else sweep.slice_ids()
RECS = {}


def setUpModule():
    RECS.update(sweep.mesh_records(IDS, "slice-cases"))


def _where(res):
    lines = []
    rep = [s for s in res.get("summaryLines", []) if s.startswith("repaired")]
    if rep:
        lines.append("polyDual: " + rep[0])
    bc = res.get("badCells")
    if bc:
        lines.append("failing cells %d: %s" % (bc["count"], "; ".join("%s x%d" % kv for kv in sorted(bc["byKind"].items()))))
        for c in bc["worst"][:3]:
            p = c["primalPoint"]
            lines.append("  cell %d at %s: non-orth %.1f, skew %.2f, bad pyramids %d; primal point %s on %s (%s)" % (
                c["cell"], c["centre"], c["maxNonOrth"], c["maxSkew"], c["badPyrFaces"], p["xyz"], p["on"], p.get("kind", "")))
    if res.get("locateError"):
        lines.append("locating failed: " + res["locateError"])
    return "\n".join(lines)


class CadSlice(unittest.TestCase):
    def check(self, mesh_id):
        rec = RECS.get(mesh_id)
        if rec is None:
            self.fail("%s was not meshed: %s" % (mesh_id, RECS.get("_failed")))
        res = sweep.run_polydual(rec)
        problems = []
        if res.get("exit") != 0:
            problems.append("polyDual exit status %s %s" % (res.get("exit"), res.get("stderr", "")[-200:]))
        if res.get("verdict") != "Mesh OK":
            problems.append("checkMesh: %s (%s)" % (res.get("verdict"), "; ".join(res.get("failedChecks", []))))
        if res.get("maxNonOrth") is None or not res["maxNonOrth"] < sweep.NONORTH_LIMIT:
            problems.append("max non-orthogonality %s, %s faces > 70" % (res.get("maxNonOrth"), res.get("severeNonOrth")))
        if res.get("maxSkewness") is None or not res["maxSkewness"] < sweep.SKEW_LIMIT:
            problems.append("max skewness %s" % res.get("maxSkewness"))
        if res.get("volumeError") is None or not res["volumeError"] < sweep.VOLUME_TOL:
            problems.append("volume error %s (dual %s, primal %.12g)" % (res.get("volumeError"), res.get("volume"), res["primalVolume"]))
        if problems:
            self.fail("%s (%d tets, case %s):\n  %s\n%s" % (mesh_id, res["tets"], res["case"], "\n  ".join(problems), _where(res)))


sweep.add_mesh_tests(CadSlice, IDS)


if __name__ == "__main__":
    warnings.simplefilter("ignore", ResourceWarning)  # pdtest's reader leaves files to the GC
    unittest.main(verbosity=2)
