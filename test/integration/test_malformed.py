# ctest-labels: sanitize
"""Issue 10: the malformed-input catalogue. Every case is a broken file for one of the readers
(Gmsh msh 2.2/4.1 ASCII and binary, NETGEN .vol and neutral, OpenFOAM polyMesh ASCII, binary
and gzip); each must end in exit code 1 with the exact error (file, line or what is wrong, what
was expected), no output directory, and a peak resident memory below 100 MB (so a header that
claims 10^12 nodes is refused before anything is allocated)."""
import gzip
import os
import random
import re
import shutil
import struct
import subprocess
import unittest

import pdtest as t

MEMORY_LIMIT_MB = 100

MSH22 = """$MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "walls"
3 2 "fluid"
$EndPhysicalNames
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 1
$EndNodes
$Elements
3
1 2 2 1 1 1 3 2
2 4 2 2 1 1 2 3 4
3 4 2 2 1 2 3 4 5
$EndElements
"""

MSH41 = """$MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
0 0 0 1
1 0 0 0 1 1 1 0 0
$EndEntities
$Nodes
1 4 1 4
3 1 0 4
1
2
3
4
0 0 0
1 0 0
0 1 0
0 0 1
$EndNodes
$Elements
1 1 1 1
3 1 4 1
1 1 2 3 4
$EndElements
"""

VOL = """mesh3d
dimension
3
geomtype
0

surfaceelements
1
1 1 0 1 3 1 3 2

volumeelements
1
1 4 1 2 3 4

points
4
0 0 0
1 0 0
0 1 0
0 0 1

endmesh
"""

NEU = """4
0 0 0
1 0 0
0 1 0
0 0 1
1
1 1 2 3 4
1
1 1 3 2
"""


def msh22_binary(marker=1, nodes=None):
    """A one-tet msh 2.2 binary file; `marker` is the endianness int, `nodes` overrides the count."""
    points = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    out = b"$MeshFormat\n2.2 1 8\n" + struct.pack("<i", marker) + b"\n$EndMeshFormat\n"
    out += b"$Nodes\n%d\n" % (len(points) if nodes is None else nodes)
    for i, p in enumerate(points):
        out += struct.pack("<i3d", i + 1, *p)
    out += b"\n$EndNodes\n$Elements\n1\n" + struct.pack("<3i", 4, 1, 2) + struct.pack("<7i", 1, 0, 0, 1, 2, 3, 4)
    return out + b"\n$EndElements\n"


def replace_line(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


def line_of(text, needle):
    return text[:text.index(needle)].count("\n") + 1


def run_measured(cmd):
    """(returncode, stdout, stderr, peak resident MB) of one child, from its own rusage."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    out, err = p.communicate(timeout=120)
    # communicate() has reaped the child; its rusage is the last one added to RUSAGE_CHILDREN,
    # so the child is run again under wait4 to get its own figure.
    q = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, _, usage = os.wait4(q.pid, 0)
    return p.returncode, out.decode(errors="replace"), err.decode(errors="replace"), usage.ru_maxrss / 1024.0


class Catalogue(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("malformed")
        # A valid tiny polyMesh in ASCII and in binary, to break in the polyMesh cases.
        src = os.path.join(cls.work, "good.msh")
        with open(src, "w") as f:
            f.write(MSH22)
        cls.foam = {}
        for fmt in ("ascii", "binary"):
            case = os.path.join(cls.work, "good_" + fmt)
            t.polyDual("-noDual", "-quiet", src, "-case", case, "-format", fmt)
            cls.foam[fmt] = os.path.join(case, "constant", "polyMesh")

    def setUp(self):
        self.dir = os.path.join(self.work, self._testMethodName)
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)
        self.case = os.path.join(self.dir, "out")

    # -- helpers --
    def write(self, name, data):
        path = os.path.join(self.dir, name)
        with open(path, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        return path

    def polymesh(self, fmt, edit):
        """A copy of the good polyMesh (`fmt`) in a case directory, edited by edit(dir)."""
        case = os.path.join(self.dir, "case")
        shutil.copytree(self.foam[fmt], os.path.join(case, "constant", "polyMesh"))
        edit(os.path.join(case, "constant", "polyMesh"))
        return case

    def assertRefused(self, path, where, message):
        """polyDual on `path` fails with "<where>: ...message..." (where: a regex for file:line or file)."""
        rc, out, err, mb = run_measured([os.path.join(t.BIN, "polyDual"), path, "-case", self.case])
        self.assertEqual(rc, 1, "exit code %d\n%s%s" % (rc, out, err))
        self.assertRegex(err, "error: " + where + ": ")
        self.assertRegex(err, message)
        self.assertFalse(os.path.exists(self.case), "an output directory was created")
        self.assertLess(mb, MEMORY_LIMIT_MB, "peak resident memory %.1f MB" % mb)
        return err

    def assertMsh(self, text, line, message, name="bad.msh"):
        path = self.write(name, text)
        return self.assertRefused(path, re.escape("%s:%d" % (path, line) if line else path), message)

    # -- the good files convert (the cases below differ from them in one thing) --
    def test_00_good_files_convert(self):
        for name, text in (("good22.msh", MSH22), ("good41.msh", MSH41), ("good.vol", VOL), ("good.neu", NEU),
                           ("good22bin.msh", msh22_binary())):
            path = self.write(name, text)
            p = t.polyDual("-noDual", path, "-case", self.case + name, check=False)
            self.assertEqual(p.returncode, 0, name + ": " + p.stderr)
        for fmt in ("ascii", "binary"):
            p = t.polyDual("-noDual", os.path.dirname(os.path.dirname(self.foam[fmt])), "-case", self.case + fmt, check=False)
            self.assertEqual(p.returncode, 0, p.stderr)

    # -- whole-file problems --
    def test_01_empty_file(self):
        self.assertMsh("", 1, r"expected \$MeshFormat, the file is empty or not a Gmsh mesh")

    def test_02_binary_garbage(self):
        rng = random.Random(10)
        data = bytes(rng.randrange(256) for _ in range(4096)).replace(b"$", b"#")
        self.assertMsh(data, 1, r"expected a section header such as \$Nodes, found")

    def test_03_truncated_at_every_section_boundary(self):
        # Cut before each line that opens or closes a section: each cut names what is missing.
        expected = {
            "$MeshFormat": (1, r"expected \$MeshFormat, the file is empty"),
            "$EndMeshFormat": (None, r"expected '\$EndMeshFormat', found end of file"),
            "$PhysicalNames": (None, r"expected a \$Nodes section, found end of file"),
            "$EndPhysicalNames": (None, r"expected '\$EndPhysicalNames', found end of file"),
            "$Nodes": (None, r"expected a \$Nodes section, found end of file"),
            "$EndNodes": (None, r"expected '\$EndNodes' after the node list, found end of file"),
            "$Elements": (None, r"expected an \$Elements section, found end of file"),
            "$EndElements": (None, r"expected '\$EndElements' after the element list, found end of file"),
        }
        lines = MSH22.split("\n")
        cuts = 0
        for i, line in enumerate(lines):
            if line in expected:
                with self.subTest(cut_before=line):
                    text = "\n".join(lines[:i]) + ("\n" if i else "")
                    want_line, message = expected[line]
                    self.assertMsh(text, want_line or i + 1, message, name="cut%d.msh" % i)
                    cuts += 1
        self.assertEqual(cuts, len(expected))

    def test_04_truncated_binary_nodes(self):
        data = msh22_binary()
        self.assertMsh(data[:data.index(b"$EndNodes") - 30], 6,
                       r"the file declares 4 nodes, but only 84 bytes follow \(at least 28 per item\): truncated or corrupt file")

    # -- sections and counts --
    def test_05_wrong_end_of_nodes(self):
        self.assertMsh(replace_line(MSH22, "$EndNodes", "$EndElements"), line_of(MSH22, "$EndNodes"),
                       r"expected '\$EndNodes' after the node list, found '\$EndElements'")

    def test_06_missing_end_of_elements(self):
        self.assertMsh(replace_line(MSH22, "$EndElements\n", "$Foo\n"), line_of(MSH22, "$EndElements"),
                       r"expected '\$EndElements' after the element list, found '\$Foo'")

    def test_07_more_nodes_declared_than_listed(self):
        self.assertMsh(replace_line(MSH22, "$Nodes\n5\n", "$Nodes\n6\n"), line_of(MSH22, "$EndNodes"),
                       r"expected node number, found '\$EndNodes'")

    def test_08_fewer_nodes_declared_than_listed(self):
        self.assertMsh(replace_line(MSH22, "$Nodes\n5\n", "$Nodes\n4\n"), line_of(MSH22, "5 1 1 1"),
                       r"expected '\$EndNodes' after the node list, found '5'")

    def test_09_huge_node_count(self):
        self.assertMsh(replace_line(MSH22, "$Nodes\n5\n", "$Nodes\n1000000000000\n"), line_of(MSH22, "$Nodes") + 1,
                       r"the file declares 1000000000000 nodes, but only \d+ bytes follow .*truncated or corrupt")

    def test_10_huge_binary_node_count(self):
        self.assertMsh(msh22_binary(nodes=10**9), 6, r"the file declares 1000000000 nodes, but only \d+ bytes follow")

    def test_11_huge_element_count_41(self):
        self.assertMsh(replace_line(MSH41, "1 1 1 1\n3 1 4 1", "1 4000000000000 1 1\n3 1 4 1"), line_of(MSH41, "3 1 4 1") - 1,
                       r"the file declares 4000000000000 elements")

    def test_12_duplicate_node(self):
        self.assertMsh(replace_line(MSH22, "3 0 1 0", "2 0 1 0"), line_of(MSH22, "3 0 1 0"), r"node 2 defined twice")

    def test_13_element_references_missing_node(self):
        self.assertMsh(replace_line(MSH22, "3 4 2 2 1 2 3 4 5", "3 4 2 2 1 2 3 4 7"), line_of(MSH22, "3 4 2 2 1"),
                       r"element 3 references node 7, which is not in \$Nodes")

    def test_14_nan_coordinate(self):
        self.assertMsh(replace_line(MSH22, "2 1 0 0", "2 nan 0 0"), line_of(MSH22, "2 1 0 0"),
                       r"expected node x coordinate \(a finite number\), found 'nan'")

    def test_15_infinite_coordinate(self):
        self.assertMsh(replace_line(MSH22, "5 1 1 1", "5 1 -inf 1"), line_of(MSH22, "5 1 1 1"),
                       r"expected node y coordinate \(a finite number\), found '-inf'")

    def test_16_unknown_element_type(self):
        self.assertMsh(replace_line(MSH22, "2 4 2 2 1 1 2 3 4", "2 99 2 2 1 1 2 3 4"), line_of(MSH22, "2 4 2 2 1"),
                       r"unsupported element type 99 \(element 2\)")

    def test_17_unsupported_versions(self):
        for version, message in (("3.0", r"expected msh version 2.2 or 4.1, found '3.0'"),
                                 ("4.0", r"msh format 4.0 is not supported: expected 2.2 or 4.1")):
            with self.subTest(version=version):
                self.assertMsh(replace_line(MSH22, "2.2 0 8", version + " 0 8"), 2, message, name="v%s.msh" % version)

    def test_18_wrong_endianness_marker(self):
        self.assertMsh(msh22_binary(marker=1 << 24), 3, r"binary file with foreign byte order: expected little-endian")

    def test_19_elements_before_nodes(self):
        text = MSH22[:MSH22.index("$Nodes")] + MSH22[MSH22.index("$Elements"):]
        self.assertMsh(text, line_of(text, "$Elements"), r"\$Elements before \$Nodes: expected \$Nodes first")

    def test_20_bad_number(self):
        self.assertMsh(replace_line(MSH22, "4 0 0 1", "4 0 0 1e"), line_of(MSH22, "4 0 0 1"),
                       r"expected node z coordinate, found '1e'")

    # -- NETGEN --
    def test_21_netgen_vol_truncated_points(self):
        text = VOL[:VOL.index("0 0 1\n")]
        path = self.write("cut.vol", text)
        self.assertRefused(path, re.escape("%s:%d" % (path, line_of(VOL, "points") + 1)),
                           r"the file declares 4 points, but only 19 bytes follow \(at least 6 per item\)")

    def test_22_netgen_vol_node_out_of_range(self):
        text = replace_line(VOL, "1 4 1 2 3 4", "1 4 1 2 3 9")
        path = self.write("range.vol", text)
        self.assertRefused(path, re.escape("%s:%d" % (path, line_of(VOL, "1 4 1 2 3 4"))),
                           r"element references node 9, but the file has 4 points")

    def test_23_netgen_neutral_bad_count(self):
        text = replace_line(NEU, "4\n", "four\n")
        path = self.write("count.neu", text)
        self.assertRefused(path, re.escape("%s:1" % path),
                           r"expected number of points \(the first line of a NETGEN neutral file\), found 'four'")

    # -- OpenFOAM polyMesh --
    def test_24_owner_and_faces_disagree(self):
        def edit(d):
            text = open(os.path.join(d, "owner")).read()
            n = int(re.search(r"\n(\d+)\n\(", text).group(1))
            values = re.search(r"\n\d+\n\((.*?)\)", text, re.S).group(1).split()
            text = re.sub(r"\n\d+\n\(.*?\)", "\n%d\n(%s)" % (n - 1, " ".join(values[:-1])), text, count=1, flags=re.S)
            open(os.path.join(d, "owner"), "w").write(text)
        case = self.polymesh("ascii", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "owner")), r"expected \d+ owners \(one per face\), found \d+")

    def test_25_face_label_out_of_range(self):
        def edit(d):
            text = open(os.path.join(d, "faces")).read()
            text = re.sub(r"3\((\d+) (\d+) (\d+)\)", r"3(\1 \2 99)", text, count=1)
            open(os.path.join(d, "faces"), "w").write(text)
        case = self.polymesh("ascii", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "faces")), r"face vertex 99 out of range \(nPoints 5\)")

    def test_26_binary_list_truncated(self):
        def edit(d):
            data = open(os.path.join(d, "points"), "rb").read()
            start = data.index(b"(", data.index(b"\n5\n")) + 1
            open(os.path.join(d, "points"), "wb").write(data[:start + 50])
        case = self.polymesh("binary", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "points")) + r":\d+", r"the file declares 5 points")

    def test_27_gzip_that_is_not_gzip(self):
        def edit(d):
            os.rename(os.path.join(d, "faces"), os.path.join(d, "faces.gz"))
        case = self.polymesh("ascii", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "faces.gz")),
                           r"not a gzip file: expected the gzip signature 1f 8b at byte 0")

    def test_28_truncated_gzip(self):
        def edit(d):
            data = gzip.compress(open(os.path.join(d, "faces"), "rb").read())
            open(os.path.join(d, "faces.gz"), "wb").write(data[:len(data) // 2])
            os.remove(os.path.join(d, "faces"))
        case = self.polymesh("ascii", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "faces.gz")), r"truncated or corrupt gzip data")

    def test_29_owner_label_out_of_range(self):
        def edit(d):
            text = open(os.path.join(d, "owner")).read()
            text, n = re.subn(r"(\n\d+\n\(\n?)(\d+)", r"\g<1>2000000000", text, count=1)
            self.assertEqual(n, 1)
            open(os.path.join(d, "owner"), "w").write(text)
        case = self.polymesh("ascii", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "owner")),
                           r"owner of face 0 is cell 2000000000: expected a cell label in 0\.\.\d+")

    def test_30_non_finite_binary_point(self):
        def edit(d):
            data = bytearray(open(os.path.join(d, "points"), "rb").read())
            start = data.index(b"(", data.index(b"\n5\n")) + 1
            data[start + 8:start + 16] = struct.pack("<d", float("nan"))
            open(os.path.join(d, "points"), "wb").write(bytes(data))
        case = self.polymesh("binary", edit)
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "points")) + r":\d+",
                           r"non-finite value in entry 0 of the binary list")

    def test_31_missing_boundary_file(self):
        case = self.polymesh("ascii", lambda d: os.remove(os.path.join(d, "boundary")))
        self.assertRefused(case, re.escape(os.path.join(case, "constant", "polyMesh", "boundary")),
                           r"missing polyMesh file \(expected boundary or boundary\.gz\)")

    # -- elements no dual can be made of --
    def test_32_duplicate_tetrahedra(self):
        text = replace_line(MSH22, "3\n1 2 2 1 1 1 3 2", "4\n1 2 2 1 1 1 3 2")
        text = replace_line(text, "3 4 2 2 1 2 3 4 5\n", "3 4 2 2 1 2 3 4 5\n4 4 2 2 1 2 3 4 5\n")
        path = self.write("dup.msh", text)
        self.assertRefused(path, re.escape(path), r"non-conforming mesh: a face of element 4 \(tetrahedron\) centred at "
                                                  r"\(0\.5 0\.5 0\.5\) is shared by 3 volume elements \(expected at most 2: "
                                                  r"duplicated or overlapping elements\)")

    def test_34_duplicate_isolated_tetrahedron(self):
        # The same tet twice and nothing else: each face is shared by two cells on the same side.
        text = replace_line(MSH22, "3\n1 2 2 1 1 1 3 2", "3\n1 2 2 1 1 1 3 2")
        text = replace_line(text, "3 4 2 2 1 2 3 4 5\n", "3 4 2 2 1 1 2 3 4\n")
        path = self.write("dup.msh", text)
        self.assertRefused(path, re.escape(path), r"overlapping elements: element 2 \(tetrahedron\) and element 3 "
                                                  r"\(tetrahedron\) centred at \(0\.25 0\.25 0\.25\) lie on the same "
                                                  r"side of a shared face \(a duplicated or folded element\)")

    def test_33_zero_volume_tetrahedron(self):
        path = self.write("flat.msh", replace_line(MSH22, "5 1 1 1", "5 0.5 0.5 0"))
        self.assertRefused(path, re.escape(path), r"element 3 \(tetrahedron\) has zero volume: centred at \(0\.375 0\.375 0\.25\)")


if __name__ == "__main__":
    t.main()
