#!/usr/bin/python3
"""The dual does not depend on the thread count: the same files, byte for byte, with 1, 2 and
3 OpenMP threads, on each path of the builder: the fast path (a cube), repair by splitting
(the gear with centroids), repair by refinement (a dual of a dual, read back as a polyMesh),
two regions joined, and an internal surface with free edges (the general edge walk).
"""
import filecmp
import os
import unittest

import pdtest as t

CORPUS = os.path.join(t.ROOT, "test", "corpus")


class Threads(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("threads")

    def msh(self, name, geo, size):
        return t.cached_gmsh("%s_%s.msh" % (name, size), geo, "-setnumber", "size", size, "-format", "msh22")

    def same_for_all_thread_counts(self, tag, source, *options):
        cases = []
        for threads in (1, 2, 3):
            case = os.path.join(self.work, "%s_%d" % (tag, threads))
            env = dict(os.environ, OMP_NUM_THREADS=str(threads))
            t.run([os.path.join(t.BIN, "polyDual"), source, "-case", case, "-quiet"] + list(options), env=env)
            cases.append(case)
        mesh = [os.path.join(c, "constant", "polyMesh") for c in cases]
        files = sorted(os.listdir(mesh[0]))
        self.assertIn("faces", files)
        for other in mesh[1:]:
            self.assertEqual(sorted(os.listdir(other)), files)
            for f in files:
                self.assertTrue(filecmp.cmp(os.path.join(mesh[0], f), os.path.join(other, f), shallow=False),
                                "%s: %s differs between thread counts" % (tag, f))
        return cases[0]

    def test_fast_path(self):
        self.same_for_all_thread_counts("cube", self.msh("cube", os.path.join(t.GEOMETRY, "cube.geo"), "0.05"))

    def test_repair_by_splitting(self):
        self.same_for_all_thread_counts("gear", self.msh("gear", os.path.join(CORPUS, "gear.geo"), "0.09"),
                                        "-centre", "centroid")

    def test_repair_by_refinement_of_a_polyMesh(self):
        first = self.same_for_all_thread_counts("cube_first", self.msh("cube", os.path.join(t.GEOMETRY, "cube.geo"), "0.1"),
                                                "-centre", "centroid")
        self.same_for_all_thread_counts("cube_second", first, "-centre", "centroid")

    def test_regions(self):
        self.same_for_all_thread_counts("regions", self.msh("two_regions", os.path.join(t.GEOMETRY, "two_regions.geo"), "0.15"))

    def test_internal_surface_with_free_edges(self):
        self.same_for_all_thread_counts("plate", self.msh("plate", os.path.join(t.GEOMETRY, "plate_embedded.geo"), "0.1"))


if __name__ == "__main__":
    unittest.main()
