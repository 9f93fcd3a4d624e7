"""Issue 10: odd but valid input converts (inverted elements re-oriented and counted, second
order elements, several disconnected bodies, CRLF line endings, node numbers with gaps), and a
polyDual killed (SIGKILL) while writing leaves the previous constant/polyMesh intact."""
import filecmp
import hashlib
import os
import re
import shutil
import signal
import subprocess
import time
import unittest

import pdtest as t


def mesh_files(case):
    """{file name: sha256} of a case's constant/polyMesh."""
    d = os.path.join(case, "constant", "polyMesh")
    digests = {}
    for f in sorted(os.listdir(d)):
        with open(os.path.join(d, f), "rb") as stream:
            digests[f] = hashlib.sha256(stream.read()).hexdigest()
    return digests


def renumber_nodes(text, tag_of):
    """A msh 2.2 ASCII text with every node number n replaced by tag_of(n), in $Nodes and in the
    elements' node lists alike."""
    head, rest = text.split("$Nodes\n", 1)
    nodes, after = rest.split("$EndNodes", 1)
    nl = nodes.split("\n")
    nl[1:] = [(" ".join([str(tag_of(int(l.split()[0])))] + l.split()[1:]) if l.strip() else l) for l in nl[1:]]
    ehead, elines = after.split("$Elements\n", 1)
    ebody, etail = elines.split("$EndElements", 1)
    el = ebody.split("\n")
    for i, line in enumerate(el[1:], 1):
        v = line.split()
        if len(v) > 3:
            ntags = int(v[2])
            el[i] = " ".join(v[:3 + ntags] + [str(tag_of(int(x))) for x in v[3 + ntags:]])
    return head + "$Nodes\n" + "\n".join(nl) + "$EndNodes" + ehead + "$Elements\n" + "\n".join(el) + "$EndElements" + etail


class OddInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("odd_input")
        cls.msh = t.cached_gmsh("cube_0.2_22.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.2",
                                "-format", "msh22")
        cls.text = open(cls.msh).read()
        cls.reference = os.path.join(cls.work, "reference")
        t.polyDual(cls.msh, "-case", cls.reference, "-format", "ascii")

    def convert(self, name, text, *args):
        path = os.path.join(self.work, name + ".msh")
        with open(path, "w", newline="") as f:
            f.write(text)
        case = os.path.join(self.work, name)
        p = t.polyDual(path, "-case", case, "-format", "ascii", *args)
        return case, p.stdout

    def assertSameMesh(self, case):
        a, b = (os.path.join(c, "constant", "polyMesh") for c in (self.reference, case))
        for f in ("points", "faces", "owner", "neighbour", "boundary"):
            self.assertTrue(filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False), f)

    def test_inverted_tets_are_reoriented_and_counted(self):
        head, lines, tail = self.elements_of(self.text)
        flipped = 0
        for i, line in enumerate(lines[1:], 1):
            v = line.split()
            if len(v) > 3 and v[1] == "4" and i % 2 == 0:  # every other tet: swap two vertices
                v[-3], v[-2] = v[-2], v[-3]
                lines[i] = " ".join(v)
                flipped += 1
        self.assertGreater(flipped, 100)
        case, out = self.convert("inverted", head + "$Elements\n" + "\n".join(lines) + "$EndElements" + tail)
        self.assertIn("note: %d inverted elements re-oriented" % flipped, out)
        self.assertSameMesh(case)  # the flip restores each element exactly
        self.assertTrue(t.checkMesh(case)["ok"])

    def test_crlf_line_endings(self):
        case, _ = self.convert("crlf", self.text.replace("\n", "\r\n"))
        self.assertSameMesh(case)

    def test_node_numbers_with_gaps(self):
        # msh 2.2 allows any positive node numbers: renumber n -> 7n + 1000 (sparse, out of order
        # of magnitude of the count), in nodes and elements alike.
        text = renumber_nodes(self.text, lambda n: 7 * n + 1000)
        case, _ = self.convert("gaps", text)
        self.assertSameMesh(case)

    def test_huge_sparse_node_numbers(self):
        # Node 1 renumbered 1999999999: the tag table must not grow to 2e9 entries.
        big = "1999999999"
        text = renumber_nodes(self.text, lambda n: int(big) if n == 1 else n)
        self.assertGreater(text.count(big), 3)  # the node and the elements that use it
        case, out = self.convert("sparse", text)
        self.assertSameMesh(case)
        peak = float(re.search(r"peak memory ([\d.]+) MB", out).group(1))
        self.assertLess(peak, 100)

    def test_reported_peak_is_polyDuals_own(self):
        # Started from a process holding 300 MB (a script, say), polyDual reports its own peak:
        # Linux carries getrusage's maxrss across exec, /proc's VmHWM is the program's.
        ballast = bytearray(b"\x01") * (300 << 20)
        _, out = self.convert("peak", self.text)
        del ballast
        peak = float(re.search(r"peak memory ([\d.]+) MB", out).group(1))
        self.assertLess(peak, 100)
        for stage in re.findall(r"^  (?:read|dual|write) .* peak\s+([\d.]+) MB", out, re.M):
            self.assertLess(float(stage), 100)

    @staticmethod
    def elements_of(text):
        head, rest = text.split("$Elements\n", 1)
        body, tail = rest.split("$EndElements", 1)
        return head, body.split("\n"), tail

    def test_second_order_elements(self):
        msh2 = t.cached_gmsh("cube_0.2_22_order2.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.2",
                             "-order", "2", "-format", "msh22")
        case = os.path.join(self.work, "order2")
        out = t.polyDual(msh2, "-case", case, "-format", "ascii").stdout
        self.assertRegex(out, r"note: \d+ higher-order elements read by their corner nodes only")
        # The corner nodes are the first-order mesh's: the same dual.
        ref = t.PolyMeshData(self.reference)
        got = t.PolyMeshData(case)
        self.assertEqual((got.nCells, got.nFaces), (ref.nCells, ref.nFaces))
        self.assertAlmostEqual(got.total_volume(), ref.total_volume(), delta=1e-12)
        self.assertTrue(t.checkMesh(case)["ok"])

    def test_disconnected_bodies(self):
        msh = t.cached_gmsh("two_bodies.msh", os.path.join(t.GEOMETRY, "two_bodies.geo"), "-format", "msh22")
        case = os.path.join(self.work, "two_bodies")
        t.polyDual(msh, "-case", case)
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-2000:])
        self.assertIn("Number of regions: 2", r["text"])
        self.assertAlmostEqual(t.PolyMeshData(case).total_volume(), 1.25, delta=1e-12)

    def test_sigkill_while_writing_keeps_the_previous_mesh(self):
        # After a kill at any moment, constant/polyMesh is the complete old mesh or the complete
        # new one, never a mixture or a partial file.
        msh = t.cached_gmsh("cube_0.03_22.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.03",
                            "-format", "msh22")
        command = [os.path.join(t.BIN, "polyDual"), msh, "-format", "ascii", "-compress", "-quiet"]  # the slowest write
        complete = os.path.join(self.work, "complete")
        subprocess.run(command + ["-case", complete], check=True, stdout=subprocess.DEVNULL)
        new = mesh_files(complete)
        old_case = os.path.join(self.work, "old")
        t.polyDual(self.msh, "-case", old_case, "-format", "ascii")
        old = mesh_files(old_case)
        case = os.path.join(self.work, "killed")
        constant = os.path.join(case, "constant")
        killed_while_writing = 0
        for attempt in range(8):
            shutil.rmtree(case, ignore_errors=True)
            shutil.copytree(old_case, case)
            p = subprocess.Popen(command + ["-case", case], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            writing = False
            while p.poll() is None and not writing:  # wait for the writer's temporary directory
                writing = any(n.startswith(".polyMesh.writing.") for n in os.listdir(constant))
                time.sleep(0.001)
            time.sleep(0.03 * attempt)  # then kill at a different point of the write each time
            writing = p.poll() is None and any(n.startswith(".polyMesh.writing.") for n in os.listdir(constant))
            p.send_signal(signal.SIGKILL)
            p.wait()
            if p.returncode == -signal.SIGKILL and writing:
                killed_while_writing += 1
            self.assertIn(mesh_files(case), (old, new), "a mixed or partial mesh (attempt %d)" % attempt)
        self.assertGreater(killed_while_writing, 0)
        # The next run removes the dead writers' leftovers and replaces the mesh.
        t.polyDual(self.msh, "-case", case, "-format", "binary")
        self.assertEqual([n for n in os.listdir(constant) if n.startswith(".polyMesh")], [])
        self.assertTrue(t.checkMesh(case)["ok"])


if __name__ == "__main__":
    t.main()
