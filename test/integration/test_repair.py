# ctest-labels: sanitize
"""Issue 5: the validity repair, shown on real meshes (and run under the sanitizers): without it
checkMesh fails, with it checkMesh passes, and the summary says what was repaired and where."""
import os
import re
import unittest

import pdtest as t

CORPUS = os.path.join(t.ROOT, "test", "corpus")


class Repair(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("repair")

    def run_pair(self, source, tag, *options):
        raw = os.path.join(self.work, tag + "_raw")
        fixed = os.path.join(self.work, tag + "_fixed")
        t.polyDual(source, "-case", raw, "-noRepair", *options)
        out = t.polyDual(source, "-case", fixed, *options).stdout
        return t.checkMesh(raw), t.checkMesh(fixed), out, fixed

    def test_re_entrant_edges_are_split(self):
        # Centroid central points: the gear's tooth roots give L-shaped cells whose centre lies
        # beyond a wall (negative face pyramids) unless they are split into sectors.
        msh = t.cached_gmsh("repair_gear.msh", os.path.join(CORPUS, "gear.geo"), "-setnumber", "size", "0.09",
                            "-format", "msh22")
        raw, fixed, out, case = self.run_pair(msh, "gear", "-centre", "centroid")
        self.assertFalse(raw["ok"])
        self.assertIn("face pyramids", raw["text"])
        self.assertTrue(fixed["ok"], fixed["text"][-3000:])
        self.assertEqual(fixed["severeNonOrth"], 0)
        m = re.search(r"repaired (\d+) cells \((\d+) failed the quality limits; (\d+) split at re-entrant edges "
                      r"into (\d+) cells", out)
        self.assertIsNotNone(m, out)
        repaired, failed, split, pieces = map(int, m.groups())
        self.assertGreater(split, 0)
        self.assertGreaterEqual(pieces, 2 * split)
        self.assertIn("0 cells still fail", out)
        self.assertRegex(out, r"split the cell of point \d+ at \(")
        # The split cells are extra cells; the volume is still the primal's.
        self.assertEqual(fixed["cells"], raw["cells"] + pieces - split)
        vol = re.search(r"relative change ([-\d.e+]+)", out)
        self.assertLess(abs(float(vol.group(1))), 1e-12)

    def cube_second_generation(self):
        # Cascading with centroids: near the walls the second generation inverts a few tets
        # of cell centres.
        msh = t.cached_gmsh("cube_coarse.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.1",
                            "-format", "msh22")
        first = os.path.join(self.work, "cube_first")
        t.polyDual(msh, "-case", first, "-centre", "centroid")
        return first

    def test_dual_of_dual_is_refined(self):
        # The barycentric refinement (face centres inserted) repairs them (with -noRelax too:
        # no point is moved).
        raw, fixed, out, _ = self.run_pair(self.cube_second_generation(), "cube_second", "-centre", "centroid",
                                           "-noRelax")
        self.assertFalse(raw["ok"])
        self.assertTrue(fixed["ok"], fixed["text"][-3000:])
        m = re.search(r"(\d+) primal face centres inserted", out)
        self.assertIsNotNone(m, out)
        self.assertGreater(int(m.group(1)), 0)
        self.assertRegex(out, r"refined the cell of point \d+")
        self.assertNotIn("relaxed:", out)

if __name__ == "__main__":
    t.main()
