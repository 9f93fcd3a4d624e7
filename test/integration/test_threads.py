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
import re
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

    def test_parallel_parse_of_a_large_ascii_file(self):
        # Above 1 MB the msh 2.2 ASCII sections are cut into one chunk per thread, each counted,
        # then parsed into its place (io/readGmsh.cpp): same files for 1, 2, 3 threads; element
        # numbers that stop running consecutively inside a later chunk still name the right
        # elements; a bad line in a later chunk sends the whole section to the serial parser,
        # which reports that line whatever the thread count.
        source = self.msh("cube", os.path.join(t.GEOMETRY, "cube.geo"), "0.03")
        with open(source) as f:
            text = f.read()
        for section in ("Nodes", "Elements"):
            size = text.index("$End" + section) - text.index("$" + section)
            self.assertGreater(size, 1 << 20, "$%s too small to be cut into chunks" % section)
        self.same_for_all_thread_counts("cube_large", source)

        lines = text.split("\n")
        body = lines.index("$Elements") + 2
        last = lines.index("$EndElements") - 1
        tets = [i for i in range(body, last + 1) if lines[i].split()[1] == "4"]
        self.assertGreater(tets[-1] - body, 0.9 * (last - body), "the last tet is not in the last chunk")
        # Renumber the last 100 tets (in reverse, far above the rest), then make the last one a
        # copy of the one before: an overlap that polyDual refuses, naming both elements.
        for k, i in enumerate(tets[-100:]):
            words = lines[i].split()
            words[0] = str(10**8 - k)
            lines[i] = " ".join(words)
        overlapping = {int(lines[i].split()[0]) for i in tets[-2:]}
        previous, final = lines[tets[-2]].split(), lines[tets[-1]].split()
        lines[tets[-1]] = " ".join(final[:5] + previous[5:])
        overlap = os.path.join(self.work, "overlap.msh")
        with open(overlap, "w") as f:
            f.write("\n".join(lines))
        # A node number that does not exist, in the element line before the last.
        words = lines[tets[-2]].split()
        words[-1] = "999999999"
        lines[tets[-2]] = " ".join(words)
        missing = os.path.join(self.work, "missing_node.msh")
        with open(missing, "w") as f:
            f.write("\n".join(lines))

        for path, expected in ((overlap, None), (missing, r"missing_node\.msh:%d: " % (tets[-2] + 1))):
            errors = set()
            for threads in (1, 2, 3):
                env = dict(os.environ, OMP_NUM_THREADS=str(threads))
                p = t.run([os.path.join(t.BIN, "polyDual"), path, "-case", os.path.join(self.work, "refused")], env=env,
                          check=False)
                self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
                errors.add(p.stderr)
            self.assertEqual(len(errors), 1, "messages differ between thread counts: %s" % errors)
            message = errors.pop()
            if expected:
                self.assertRegex(message, expected)
            else:
                self.assertEqual({int(n) for n in re.findall(r"element (\d+)", message)}, overlapping, message)

    def test_reexecution_with_huge_pages_changes_nothing(self):
        source = self.msh("cube", os.path.join(t.GEOMETRY, "cube.geo"), "0.1")
        base = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
        variants = {"reexec": base,  # no tunables: polyDual re-executes itself with hugetlb=1
                    "other_tunable": dict(base, GLIBC_TUNABLES="glibc.malloc.arena_max=4"),  # appended to
                    "opted_out": dict(base, GLIBC_TUNABLES="glibc.malloc.hugetlb=0")}  # kept (top_pad appended)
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
