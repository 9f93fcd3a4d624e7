"""Issue 7: the tutorials run real flows on the dual. The cube tutorial runs end to end (Gmsh,
polyDual, blockMesh, simpleFoam on tet, poly and hex meshes) and its iteration table must show
the polyhedral mesh converging in fewer iterations than the tet mesh; the cylinder tutorial runs
its first 20 time steps on the coarse mesh (the full study is run by hand, results committed).

Each tutorial runs in a copy under the test work directory (a copy needs nothing of the
checkout), with POLYDUAL_BIN pointing at this build tree; test_install.py runs the installed
tutorial with only PATH."""
import math
import os
import re
import shutil
import unittest

import pdtest as t

TUTORIALS = os.path.join(t.ROOT, "tutorials")
# what Allrun/Allclean make: never copied from the source tree
GENERATED = shutil.ignore_patterns("run", "results", "tet", "poly", "hex", "log.*", "*.msh")


def tutorial_copy(name):
    """A fresh copy of tutorials/<name> in <work>/tutorials/<name>/<name>."""
    case = os.path.join(t.workdir("tutorials/" + name), name)
    shutil.copytree(os.path.join(TUTORIALS, name), case, ignore=GENERATED)
    return case


def allrun(case, *args, timeout=900):
    env = dict(os.environ, POLYDUAL_BIN=t.BIN)
    p = t.run(["bash", os.path.join(case, "Allrun")] + list(args), env=env, timeout=timeout)
    return p.stdout


def read(*path):
    with open(os.path.join(*path)) as f:
        return f.read()


def assert_mesh_ok(test, case):
    log = read(case, "log.checkMesh")
    test.assertIn("\nMesh OK.", log, "%s: checkMesh did not say Mesh OK" % case)


class AllcleanLast:
    """Allclean returns the copy to its state before Allrun (named to run after the class's other
    tests, which read what Allrun wrote: unittest runs a class's tests in name order)."""

    def test_zz_allclean_returns_the_copy_to_pristine(self):
        self.assertNotEqual(t.tree_snapshot(self.case), self.pristine)
        t.run(["bash", os.path.join(self.case, "Allclean")])
        self.assertEqual(t.tree_snapshot(self.case), self.pristine)


class CubeTutorial(AllcleanLast, unittest.TestCase):
    PATTERN = r"^RESULT (?P<mesh>tet|poly|hex) cells=(?P<cells>\d+) iterations=(?P<iterations>\S+)$"

    @classmethod
    def setUpClass(cls):
        cls.case = tutorial_copy("cube")
        cls.pristine = t.tree_snapshot(cls.case)
        cls.out = allrun(cls.case)
        cls.results = {m.group("mesh"): m.groupdict() for m in re.finditer(cls.PATTERN, cls.out, re.M)}

    def test_result_lines_for_three_meshes(self):
        self.assertEqual(set(self.results), {"tet", "poly", "hex"}, self.out[-2000:])
        cells = {k: int(v["cells"]) for k, v in self.results.items()}
        self.assertEqual(cells["hex"], 1331)
        self.assertTrue(5000 < cells["tet"] < 8000, cells)       # ~6k tets, thesis 6168
        self.assertTrue(1000 < cells["poly"] < 2000, cells)      # ~1.3k dual cells, thesis 1336
        for m in self.results.values():
            self.assertRegex(m["iterations"], r"^\d+$", "mesh %s never reached the tet level" % m["mesh"])

    def test_poly_converges_in_fewer_iterations_than_tet(self):
        it = {k: int(v["iterations"]) for k, v in self.results.items()}
        self.assertLess(it["poly"], it["tet"], it)
        self.assertLess(it["hex"], it["tet"], it)

    def test_meshes_pass_checkMesh_and_solver_ran(self):
        for m in ("tet", "poly", "hex"):
            case = os.path.join(self.case, m)
            assert_mesh_ok(self, case)
            log = read(case, "log.simpleFoam")
            self.assertNotIn("FOAM FATAL", log)
            self.assertTrue(log.rstrip().endswith("End"), m)

    def test_results_md_and_plot(self):
        md = read(self.case, "results", "results.md")
        for line in re.findall(r"^RESULT .*$", self.out, re.M):
            self.assertIn(line, md)
        png = os.path.join(self.case, "results", "residuals.png")
        self.assertTrue(os.path.getsize(png) > 5000)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


class CylinderTutorial(AllcleanLast, unittest.TestCase):
    PATTERN = r"^RESULT (?P<mesh>poly|hex) cells=(?P<cells>\d+) St=(?P<St>\S+) Cd=(?P<Cd>\S+)$"

    @classmethod
    def setUpClass(cls):
        cls.case = tutorial_copy("cylinder")
        cls.pristine = t.tree_snapshot(cls.case)
        cls.out = allrun(cls.case, "-steps", "20")
        cls.results = [m.groupdict() for m in re.finditer(cls.PATTERN, cls.out, re.M)]

    def test_coarse_mesh_runs_20_time_steps(self):
        self.assertEqual(len(self.results), 1, self.out[-2000:])
        r = self.results[0]
        self.assertEqual(r["mesh"], "poly")
        self.assertTrue(12000 < int(r["cells"]) < 18000, r)      # the coarse mesh, ~15k cells
        run = os.path.join(self.case, "run", "poly15k")
        assert_mesh_ok(self, run)
        log = read(run, "log.pimpleFoam")
        self.assertNotIn("FOAM FATAL", log)
        self.assertEqual(len(re.findall(r"^Time = ", log, re.M)), 20)
        self.assertTrue(log.rstrip().endswith("End"))

    def test_forces_are_sensible(self):
        r = self.results[0]
        cd = float(r["Cd"])
        self.assertFalse(math.isnan(cd))
        self.assertTrue(0.5 < cd < 5.0, cd)  # impulsive start: Cd of order 1.5
        self.assertEqual(r["St"], "nan")      # 20 steps: no shedding cycle yet

    def test_results_md_and_pictures(self):
        md = read(self.case, "results", "results.md")
        self.assertIn(re.search(r"^RESULT .*$", self.out, re.M).group(0), md)
        for png in ("coefficients.png", "velocity.png"):
            path = os.path.join(self.case, "results", png)
            self.assertTrue(os.path.exists(path) and os.path.getsize(path) > 5000, png)


if __name__ == "__main__":
    t.main()
