# ctest-labels: sanitize
"""Issue 2: malformed input gives 'file:line: what was expected', exit code 1, and writes nothing."""
import os
import unittest

import pdtest as t

GOOD = """$MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
$EndNodes
$Elements
1
1 4 2 0 1 1 2 3 4
$EndElements
"""


class BadInput(unittest.TestCase):
    def setUp(self):
        self.work = t.workdir("bad_input_" + self._testMethodName)

    def convert(self, text, name="bad.msh"):
        path = os.path.join(self.work, name)
        with open(path, "w") as f:
            f.write(text)
        case = os.path.join(self.work, "case")
        p = t.polyDual(path, "-case", case, check=False)
        return path, case, p

    def assertFails(self, text, line, message):
        path, case, p = self.convert(text)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("%s:%d:" % (path, line), p.stderr)
        self.assertRegex(p.stderr, message)
        self.assertFalse(os.path.exists(case), "output directory was created")

    def test_good_file_converts(self):
        _, case, p = self.convert(GOOD)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.isdir(os.path.join(case, "constant", "polyMesh")))

    def test_truncated_file(self):
        # The node count promises more than the file holds: refused at the count, before reading.
        self.assertFails(GOOD[:GOOD.index("3 0 1 0")], 5, r"the file declares 4 nodes, but only 17 bytes follow")
        self.assertFails(GOOD[:GOOD.index("$EndNodes")], 10, r"expected .\$EndNodes. after the node list, found end of file")

    def test_truncated_elements(self):
        self.assertFails(GOOD[:GOOD.index(" 3 4\n$EndElements")], 13, r"expected element node number, found end of file")

    def test_wrong_section(self):
        self.assertFails(GOOD.replace("$EndNodes", "$EndElements", 1), 10, r"expected '\$EndNodes'")

    def test_elements_before_nodes(self):
        text = GOOD[:GOOD.index("$Nodes")] + GOOD[GOOD.index("$Elements"):]
        self.assertFails(text, 4, r"\$Elements before \$Nodes")

    def test_node_out_of_range(self):
        self.assertFails(GOOD.replace("1 4 2 0 1 1 2 3 4", "1 4 2 0 1 1 2 3 9"), 13, r"references node 9, which is not in \$Nodes")

    def test_unsupported_element(self):
        self.assertFails(GOOD.replace("1 4 2 0 1 1 2 3 4", "1 99 2 0 1 1 2 3 4"), 13, r"unsupported element type 99")

    def test_bad_number(self):
        self.assertFails(GOOD.replace("2 1 0 0", "2 1 zero 0"), 7, r"expected node y coordinate, found 'zero'")

    def test_empty_mesh(self):
        text = GOOD.replace("1\n1 4 2 0 1 1 2 3 4", "1\n1 2 2 0 1 1 2 3")
        path, case, p = self.convert(text)
        self.assertEqual(p.returncode, 1)
        self.assertIn(path + ": the mesh has no volume elements", p.stderr)
        self.assertFalse(os.path.exists(case))

    def test_invalid_polyMesh_names_the_case(self):
        # A face turned inside out: the dual cannot walk around its edges.
        msh = t.cached_gmsh("cube_coarse.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.1",
                            "-format", "msh22")
        primal = os.path.join(self.work, "primal")
        t.polyDual("-noDual", msh, "-case", primal, "-format", "ascii")
        faces = os.path.join(primal, "constant", "polyMesh", "faces")
        with open(faces) as f:
            text = f.read()
        head, _, rest = text.partition("\n(\n")
        first, _, others = rest.partition("\n")
        k, inner = first.split("(", 1)
        flipped = "%s(%s)" % (k, " ".join(reversed(inner.rstrip(")").split())))
        with open(faces, "w") as f:
            f.write(head + "\n(\n" + flipped + "\n" + others)
        case = os.path.join(self.work, "case")
        p = t.polyDual(primal, "-case", case, check=False)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn(primal + ": ", p.stderr)
        self.assertIn("not a valid manifold volume mesh", p.stderr)
        self.assertFalse(os.path.exists(case))

    def test_missing_file_and_bad_usage(self):
        p = t.polyDual(os.path.join(self.work, "nope.msh"), "-case", os.path.join(self.work, "c"), check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("no such file", p.stderr)
        p = t.polyDual("-centre", "nowhere", "x.msh", check=False)
        self.assertEqual(p.returncode, 2)
        p = t.polyDual("-noSuchOption", check=False)
        self.assertEqual(p.returncode, 2)
        for shrink in ("-0.1", "1.5"):
            p = t.polyDual("-qualityShrink", shrink, "x.msh", check=False)
            self.assertEqual(p.returncode, 2, shrink)
            self.assertIn("-qualityShrink must be in [0, 1]", p.stderr)

    def test_help_documents_options(self):
        out = t.polyDual("--help").stdout
        for opt in ("-case", "-noDual", "-format", "-compress", "-featureAngle", "-centre", "-boundary"):
            self.assertIn(opt.lstrip("-"), out)


if __name__ == "__main__":
    t.main()
