"""The quality stage's bound on shortening cells (-qualityShrink, CellShrinkGuard): below a
target of 60 no move shortens a cell through any of 13 directions by more than the fraction of
its length, so that a transient run keeps its time step. On the cylinder tutorial's slab (the
tutorial's own cylinder.geo, coarse), where every cell touches a slip face: unbounded, the stage
at 40 deg shortens cells beside the cylinder by more than a tenth along the flow (the poly15k
dual's time step fell by a quarter, bench/QUALITY_SOLVERS.md); bounded at the default 5 %, no
cell is shorter than 0.95 of its length after the stage's first pass (-qualityTarget 60, the
pass the bounded ones start from), the worst face is still lower than that pass leaves it, and
checkMesh passes with the volume exact; and the stage's rungs below 60 (40 by 50)."""
import os
import re
import unittest

import numpy as np

import pdtest as t

CYLINDER_GEO = os.path.join(t.ROOT, "tutorials", "cylinder", "cylinder.geo")


def directions():
    """One of each opposite pair of the 26 directions from a cube's centre (13), unit."""
    d = [(x, y, z) for x in (-1, 0, 1) for y in (-1, 0, 1) for z in (-1, 0, 1)
         if x > 0 or (x == 0 and y > 0) or (x == 0 and y == 0 and z > 0)]
    d = np.array(d, dtype=float)
    return d / np.linalg.norm(d, axis=1)[:, None]


def cell_lengths(mesh):
    """(nCells, 13) each cell's length through each direction: its volume over the area it
    shows along it (half the sum of |u . S| over its faces)."""
    S, _ = mesh.face_geometry()
    seen = np.abs(S @ directions().T)  # (nFaces, 13)
    nI = len(mesh.neighbour)
    area = np.zeros((mesh.nCells, len(seen[0])))
    np.add.at(area, mesh.owner, seen)
    np.add.at(area, mesh.neighbour, seen[:nI])
    return mesh.cell_volumes()[:, None] / (0.5 * area)


class QualityShrink(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("quality_shrink")
        cls.msh = t.cached_gmsh("cylinder_slab_coarse.msh", CYLINDER_GEO, "-setnumber", "h", "0.9e-3",
                                "-setnumber", "t", "1e-3")
        cls.results = {}
        for name, options in (("first", ["-qualityTarget", "60"]), ("default", []),
                              ("unbounded", ["-qualityShrink", "1"]),
                              ("rung50", ["-qualityTarget", "50"])):
            case = os.path.join(cls.work, name)
            out = t.polyDual(cls.msh, "-case", case, *options).stdout
            cls.results[name] = (out, t.PolyMeshData(case), case)

    def worst(self, name):
        out = self.results[name][0]
        return float(re.search(r"\n  max non-orthogonality ([\d.]+) deg", out).group(1))

    def least_ratio(self, name):
        first = cell_lengths(self.results["first"][1])
        return (cell_lengths(self.results[name][1]) / first).min()

    def test_unbounded_shortens_cells(self):
        self.assertLess(self.least_ratio("unbounded"), 0.9)

    def test_bounded_shortens_none_beyond_the_bound(self):
        self.assertGreaterEqual(self.least_ratio("default"), 0.95 * (1 - 1e-9))
        self.assertLess(self.worst("default"), self.worst("first") - 1)
        self.assertLess(self.worst("unbounded"), self.worst("default"))

    def test_bounded_dual_is_valid_and_exact(self):
        out, mesh, case = self.results["default"]
        self.assertIn("toward non-orthogonality 40 deg", out)
        report = t.checkMesh(case)
        self.assertTrue(report["ok"], report["text"][-2000:])
        self.assertAlmostEqual(report["maxNonOrth"], self.worst("default"), delta=0.006)
        first = self.results["first"][1]
        self.assertAlmostEqual(mesh.total_volume() / first.total_volume(), 1, delta=1e-12)
        self.assertTrue(np.array_equal(mesh.values, first.values))

    def test_the_slab_is_named_as_one(self):
        """A slab of split prisms gets a note pointing to the prisms dualled whole."""
        out = self.results["default"][0]
        self.assertIn("note: every point lies on one of two planes normal to z: one layer of "
                      "cells, an extruded 2-D mesh", out)
        self.assertIn("-keep none", out)

    def test_a_missed_rung_ends_the_stage(self):
        """Below 60 the stage aims at the target 10 deg at a time (40: by 50) and the first
        target it misses ends it: this slab misses 50 (51.52 deg), so the default's dual is,
        point for point, the dual a target of 50 gives, where aimed at 40 straight from 60 the
        search went on polishing the faces between 40 and 50 along the cells' bound
        (bench/QUALITY.md, "Session 21": the 91k-cell slab 6.1 s against 1.4)."""
        out50 = self.results["rung50"][0]
        self.assertIn("quality target 50 deg not reached", out50)
        self.assertIn("quality target 40 deg not reached", self.results["default"][0])
        self.assertEqual(self.worst("default"), self.worst("rung50"))
        self.assertTrue(np.array_equal(self.results["default"][1].points,
                                       self.results["rung50"][1].points))


if __name__ == "__main__":
    unittest.main()
