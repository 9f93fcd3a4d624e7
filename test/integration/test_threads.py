#!/usr/bin/python3
"""The dual does not depend on the thread count: the same files, byte for byte, with 1, 2 and
3 OpenMP threads, on each path of the builder: the fast path (a cube), repair by splitting
(the gear with centroids), repair by refinement (a dual of a dual, read back as a polyMesh),
two regions joined, and an internal surface with free edges (the general edge walk). And it
does not depend on the huge-page re-execution either (core/Memory.hpp): same files and same
errors whether polyDual re-executes itself or the user's GLIBC_TUNABLES rules it out.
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

    def test_reexecution_with_huge_pages_changes_nothing(self):
        source = self.msh("cube", os.path.join(t.GEOMETRY, "cube.geo"), "0.1")
        base = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
        variants = {"reexec": base,  # no tunables: polyDual re-executes itself with hugetlb=1
                    "other_tunable": dict(base, GLIBC_TUNABLES="glibc.malloc.arena_max=4"),  # appended to
                    "opted_out": dict(base, GLIBC_TUNABLES="glibc.malloc.hugetlb=0")}  # left alone
        cases = {}
        for name, env in variants.items():
            case = os.path.join(self.work, "reexec_" + name)
            out = t.run([os.path.join(t.BIN, "polyDual"), source, "-case", case, "-format", "ascii", "-centre", "centroid"],
                        env=env).stdout
            self.assertIn("time ", out)
            cases[name] = os.path.join(case, "constant", "polyMesh")
            missing = t.run([os.path.join(t.BIN, "polyDual"), os.path.join(self.work, "no_such.msh")], env=env, check=False)
            self.assertEqual(missing.returncode, 1, name)
            self.assertIn("no_such.msh", missing.stderr, name)
            usage = t.run([os.path.join(t.BIN, "polyDual"), source, "-format", "xml"], env=env, check=False)
            self.assertEqual(usage.returncode, 2, name)
        files = sorted(os.listdir(cases["opted_out"]))
        self.assertIn("faces", files)
        for name in ("reexec", "other_tunable"):
            self.assertEqual(sorted(os.listdir(cases[name])), files)
            for f in files:
                self.assertTrue(filecmp.cmp(os.path.join(cases["opted_out"], f), os.path.join(cases[name], f), shallow=False),
                                "%s: %s differs" % (name, f))


if __name__ == "__main__":
    unittest.main()
