"""Issue 17 in CI: valid duals of generated CAD parts never used to develop the repair, and an
honest exit status. The fixed slice of test/cad (sweep.slice_ids: 6 meshes per part class, size
levels 0-2, 54 meshes of Gmsh OpenCASCADE parts, made by test/cad/make_meshes.py and cached):
for each, polyDual with default options must give a dual on which OpenFOAM's checkMesh prints
`Mesh OK.`, with the primal's total volume to 1e-9 relative; and polyDual's exit status must be
0 exactly when the quality limits hold (non-orthogonality < 70, skewness < 4, by checkMesh's
own figures), else 3 with the failing cells in CASE/postProcessing/polyDual/failingCells.vtu.

The full quality criterion on the slice (every mesh below 70 deg and skewness 4: issue 17's
goal) is test/cad/test_cad_slice.py; the whole corpus with OpenFOAM's pipeline beside it is
test/cad/sweep.py (test/cad/RESULTS.md). CAD_ONLY=mesh_id,mesh_id narrows the run."""
import os
import sys
import unittest
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))
CAD = os.path.join(os.path.dirname(HERE), "cad")
sys.path.insert(0, HERE)
sys.path.insert(0, CAD)
import pdtest as t  # noqa: E402,F401
import sweep  # noqa: E402

IDS = os.environ["CAD_ONLY"].split(",") if os.environ.get("CAD_ONLY") else sweep.slice_ids()
RECS = {}


def setUpModule():
    RECS.update(sweep.mesh_records(IDS, "validity-cases"))


class CadValidity(unittest.TestCase):
    def check(self, mesh_id):
        rec = RECS.get(mesh_id)
        if rec is None:
            self.fail("%s was not meshed: %s" % (mesh_id, RECS.get("_failed")))
        res = sweep.run_polydual(rec, locate=False)
        where = "%s (%d tets, case %s)" % (mesh_id, res["tets"], res["case"])
        self.assertIn(res.get("exit"), (0, 3), "%s: polyDual exit %s %s" % (where, res.get("exit"), res.get("stderr", "")[-300:]))
        self.assertEqual(res.get("verdict"), "Mesh OK", "%s: checkMesh %s (%s)" % (where, res.get("verdict"), "; ".join(res.get("failedChecks", []))))
        self.assertIsNotNone(res.get("volumeError"), where)
        self.assertLess(res["volumeError"], sweep.VOLUME_TOL, "%s: volume error" % where)
        quality = res["maxNonOrth"] < sweep.NONORTH_LIMIT and (res.get("maxSkewness") or 0) < sweep.SKEW_LIMIT
        self.assertEqual(res["exit"], 0 if quality else 3,
                         "%s: exit %s but checkMesh's max non-orthogonality %.1f, skewness %.2f" % (
                             where, res["exit"], res["maxNonOrth"], res.get("maxSkewness") or 0))
        vtu = os.path.join(res["case"], "postProcessing", "polyDual", "failingCells.vtu")
        self.assertEqual(os.path.exists(vtu), res["exit"] == 3, "%s: failingCells.vtu" % where)


sweep.add_mesh_tests(CadValidity, IDS)


if __name__ == "__main__":
    warnings.simplefilter("ignore", ResourceWarning)  # pdtest's reader leaves files to the GC
    unittest.main(verbosity=2)
