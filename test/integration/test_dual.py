"""Issue 3: the polyhedral dual on real Gmsh meshes (tets; prism or hex layers under tets), judged by OpenFOAM's checkMesh and by
invariants computed with an independent reader: counts as thesis table 5.1 predicts, closed
cells, exact volume with -boundary preserve, corners and feature-edge midpoints kept, dual
boundary faces on one patch each, and the dual of the dual."""
import os
import unittest

import numpy as np

import pdtest as t

G = t.GEOMETRY
# name: (geo file, coarse size, fine size)
MESHES = {
    "cube": ("cube.geo", "0.1", "0.05"),
    "channel_cylinder": ("channel_cylinder.geo", "3e-3", "2e-3"),
    "sphere_in_box": ("sphere_in_box.geo", "0.12", "0.07"),
    "hole_and_void": ("hole_and_void.geo", "0.15", "0.09"),
    "prism_layers": ("prism_layers.geo", "0.1", "0.06"),  # mixed: prisms under tets
    "hex_layers": ("hex_layers.geo", "0.1", "0.06"),  # mixed: hexes, pyramids, tets
}


def primal_mesh(name, level):
    geo, coarse, fine = MESHES[name]
    size = coarse if level == "coarse" else fine
    return t.cached_gmsh("%s_%s.msh" % (name, level), os.path.join(G, geo), "-setnumber", "size", size,
                         "-format", "msh22")


def key(x):
    return tuple(np.round(np.asarray(x, dtype=float), 12))


class Dual(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("dual")

    def convert(self, name, level, *options):
        tag = "%s_%s%s" % (name, level, "".join(o.strip("-") for o in options))
        primal = os.path.join(self.work, tag + "_primal")
        dual = os.path.join(self.work, tag + "_dual")
        t.polyDual("-noDual", primal_mesh(name, level), "-case", primal, "-format", "ascii")
        # The full dual of every cell (-keep none: the layered meshes' prisms and hexes too; the
        # layers kept are test_layers.py's), with the quality stage's first pass only: below 60
        # deg a missed target lets the boundary's points move within their surfaces, off their
        # own triangles and edges' midpoints (test_cad_validity.py's QualityStage).
        out = t.polyDual(primal_mesh(name, level), "-case", dual, "-format", "ascii", "-keep", "none",
                         "-qualityTarget", "60", *options).stdout
        return t.PolyMeshData(primal), t.PolyMeshData(dual), dual, out

    def test_checkMesh_and_invariants(self):
        for name in MESHES:
            for level in ("coarse", "fine"):
                with self.subTest(mesh=name, level=level):
                    self.check_one(name, level)

    def test_layered_meshes_are_mixed(self):
        # The invariants above hold for them; here, that they are the mixed meshes they are
        # meant to be (Gmsh element types: 4 tet, 5 hex, 6 prism, 7 pyramid).
        for name, wanted in (("prism_layers", ("6", "4")), ("hex_layers", ("5", "7", "4"))):
            for level in ("coarse", "fine"):
                types = {}
                with open(primal_mesh(name, level)) as f:
                    lines = f.read().split("\n")
                j = lines.index("$Elements")
                for l in lines[j + 2:j + 2 + int(lines[j + 1])]:
                    types[l.split()[1]] = types.get(l.split()[1], 0) + 1
                for kind in wanted:
                    self.assertGreater(types.get(kind, 0), 0, (name, level, types))

    def check_one(self, name, level):
        P, D, case, out = self.convert(name, level)
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-3000:])
        # Counts: one dual cell per primal point, one internal dual face per primal edge.
        edges = primal_edges(P)
        self.assertEqual(D.nCells, len(P.points))
        self.assertEqual(len(D.neighbour), len(edges))
        # Closed cells and exact volume (the dual boundary lies on the primal one).
        self.assertLess(D.cell_openness().max(), 1e-12)
        vp, vd = P.total_volume(), D.total_volume()
        self.assertLess(abs(vd - vp) / vp, 1e-12, (vp, vd))
        # Corners (3+ patches) and midpoints of patch-rim edges are dual points.
        dualPoints = {key(p) for p in D.points}
        pointPatches, edgePatches = boundary_patch_sets(P)
        corners = [p for p, s in pointPatches.items() if len(s) >= 3]
        if name in ("cube", "sphere_in_box", "prism_layers", "hex_layers"):  # the box's own corners (on one or two patches)
            box = [i for i, x in enumerate(P.points) if np.all((np.abs(x) < 1e-12) | (np.abs(x - 1) < 1e-12))]
            self.assertEqual(len(box), 8)
            corners += box
        for p in corners:
            self.assertIn(key(P.points[p]), dualPoints)
        rims = [e for e, s in edgePatches.items() if len(s) >= 2]
        self.assertEqual(len(rims) > 0, name != "sphere_in_box")
        for a, b in rims:
            self.assertIn(key(0.5 * (P.points[a] + P.points[b])), dualPoints)
        # Every dual boundary face lies on one primal patch: each of its vertices is a face
        # centre, edge midpoint or point of that patch.
        # Dual points nCells..nCells+nBoundaryFaces-1 are the central points of the primal
        # boundary faces, in face order (DualMesh.hpp): each must lie inside its triangle.
        onPatch = {}
        nI = len(P.neighbour)
        for name_, _, start, size in P.patches:
            for f in range(start, start + size):
                face = P.face(f)
                x = D.points[P.nCells + f - nI]
                if len(face) == 3:
                    a, b, c = P.points[face]
                    n = np.cross(b - a, c - a)
                    self.assertLess(abs(np.dot(x - a, n)) / np.linalg.norm(n), 1e-12)
                    for u, v in ((a, b), (b, c), (c, a)):
                        self.assertGreater(np.dot(np.cross(v - u, x - u), n), -1e-12 * np.dot(n, n))
                onPatch.setdefault(key(x), set()).add(name_)
        for (a, b), s in edgePatches.items():
            onPatch.setdefault(key(0.5 * (P.points[a] + P.points[b])), set()).update(s)
        for p, s in pointPatches.items():
            onPatch.setdefault(key(P.points[p]), set()).update(s)
        for pname, _, start, size in D.patches:
            for f in range(start, start + size):
                for v in D.face(f):
                    self.assertIn(pname, onPatch.get(key(D.points[v]), set()), "dual face %d of %s" % (f, pname))
        self.assertEqual(sorted(p[0] for p in D.patches), sorted(p[0] for p in P.patches))
        self.assertNotIn("defaultFaces", [p[0] for p in D.patches])
        # The summary reports the thesis' table 5.1 counts.
        self.assertRegex(out, r"primal\s+%d\s+%d\s+%d\s+%d" % (len(P.points), len(edges), P.nFaces, P.nCells))
        # The dual's edges are not counted but follow from Euler's formula: they must match the
        # edges of the written mesh.
        self.assertRegex(out, r"dual\s+%d\s+%d\s+%d\s+%d" % (len(D.points), len(primal_edges(D)), D.nFaces, D.nCells))

    def test_smooth_boundary_changes_volume_as_the_thesis_describes(self):
        changes = []
        for level in ("coarse", "fine"):
            P, D, case, out = self.convert("sphere_in_box", level, "-boundary", "smooth")
            self.assertTrue(t.checkMesh(case)["ok"])
            vp, vd = P.total_volume(), D.total_volume()
            change = (vd - vp) / vp
            # The summary reports the change it made.
            reported = float(out.split("relative change ")[1].split(")")[0])
            self.assertAlmostEqual(reported, change, delta=1e-6 * abs(change))
            changes.append(change)
        # The void is convex: joining face centres shrinks it, so the domain grows, and less on
        # the finer mesh (thesis Figs. 3.9-3.10: ~2% coarse, ~0.5% fine for their part).
        self.assertGreater(changes[0], 0)
        self.assertGreater(changes[1], 0)
        self.assertLess(changes[1], changes[0])
        self.assertLess(changes[0], 0.02)

    def test_dual_of_dual(self):
        P, D, case, _ = self.convert("cube", "coarse")
        second = os.path.join(self.work, "cube_second_generation")
        t.polyDual(case, "-case", second, "-format", "ascii", "-keep", "none")
        r = t.checkMesh(second)
        self.assertTrue(r["ok"], r["text"][-3000:])
        D2 = t.PolyMeshData(second)
        self.assertEqual(D2.nCells, len(D.points))
        self.assertLess(abs(D2.total_volume() - 1.0), 1e-12)
        # Thesis Fig. 3.15: the second generation is tetrahedron-dominant inside.
        sizes = np.bincount(np.concatenate([D2.owner, D2.neighbour]), minlength=D2.nCells)
        self.assertGreater(np.mean(sizes == 4), 0.5)

    def test_polyMesh_input_with_an_unused_point(self):
        # An OpenFOAM mesh whose point 0 no face uses: without care it becomes a dual cell
        # without faces (checkMesh crashes on such meshes).
        primal = os.path.join(self.work, "unused_point_primal")
        t.polyDual("-noDual", primal_mesh("cube", "coarse"), "-case", primal, "-format", "ascii")
        poly = os.path.join(primal, "constant", "polyMesh")
        with open(os.path.join(poly, "points")) as f:
            text = f.read()
        head, _, rest = text.partition("\n(\n")
        n = int(head.split()[-1])
        with open(os.path.join(poly, "points"), "w") as f:
            f.write(head[: head.rfind(str(n))] + "%d\n(\n(5 5 5)\n" % (n + 1) + rest)
        with open(os.path.join(poly, "faces")) as f:
            text = f.read()
        head, _, rest = text.partition("\n(\n")
        body, _, tail = rest.rpartition(")\n")
        shifted = []
        for line in body.splitlines():
            k, inner = line.split("(", 1)
            shifted.append("%s(%s)" % (k, " ".join(str(int(v) + 1) for v in inner.rstrip(")").split())))
        with open(os.path.join(poly, "faces"), "w") as f:
            f.write(head + "\n(\n" + "\n".join(shifted) + "\n)\n" + tail)
        dual = os.path.join(self.work, "unused_point_dual")
        out = t.polyDual(primal, "-case", dual, "-format", "ascii").stdout
        self.assertIn("note: 1 points used by no face dropped", out)
        r = t.checkMesh(dual)
        self.assertTrue(r["ok"], r["text"][-3000:])
        self.assertEqual(r["cells"], n)

    def test_numbering_input_keeps_the_files_node_order(self):
        """-numbering input: dual cell i is the file's i-th node (its cell holds the node); the
        default (spatial) gives the same cells in a compact order: neighbouring cells' numbers
        are closer (smaller mean |neighbour - owner|, the solver's matrix bandwidth)."""
        msh = primal_mesh("sphere_in_box", "coarse")
        nodes, used = msh22_nodes_and_used(msh)
        meshes = {}
        for numbering in ("input", "spatial"):
            case = os.path.join(self.work, "numbering_" + numbering)
            t.polyDual(msh, "-case", case, "-numbering", numbering)
            r = t.checkMesh(case)
            self.assertTrue(r["ok"], r["text"][-3000:])
            meshes[numbering] = t.PolyMeshData(case)
        I, S = meshes["input"], meshes["spatial"]
        kept = nodes[used]
        self.assertEqual(I.nCells, len(kept))
        self.assertEqual(S.nCells, len(kept))
        self.assertEqual(len(I.neighbour), len(S.neighbour))
        inside = {k: holds_node(D, kept) for k, D in meshes.items()}
        self.assertTrue(inside["input"].all(), np.flatnonzero(~inside["input"])[:10])
        self.assertLess(inside["spatial"].mean(), 0.5)  # a different order: the check can fail
        vi, vs = np.sort(I.cell_volumes()), np.sort(S.cell_volumes())
        self.assertLess(np.abs(vi - vs).max(), 1e-9 * vi.max())
        bandwidth = {k: np.abs(D.neighbour - D.owner[:len(D.neighbour)]).mean() for k, D in meshes.items()}
        self.assertLess(bandwidth["spatial"], 0.5 * bandwidth["input"], bandwidth)

    def test_centre_rules_all_valid_on_cube(self):
        for rule in ("centroid", "hybrid"):
            with self.subTest(rule=rule):
                _, D, case, _ = self.convert("cube", "coarse", "-centre", rule)
                self.assertTrue(t.checkMesh(case)["ok"])
                self.assertLess(D.cell_openness().max(), 1e-12)


def msh22_nodes_and_used(path):
    """The nodes of an ASCII .msh 2.2 file in file order, and which of them volume elements use."""
    lines = open(path).read().split("\n")
    i = lines.index("$Nodes")
    n = int(lines[i + 1])
    nodes = np.array([l.split()[1:4] for l in lines[i + 2:i + 2 + n]], dtype=float)
    tags = [int(l.split()[0]) for l in lines[i + 2:i + 2 + n]]
    index = {tag: k for k, tag in enumerate(tags)}
    used = np.zeros(n, dtype=bool)
    j = lines.index("$Elements")
    for l in lines[j + 2:j + 2 + int(lines[j + 1])]:
        a = l.split()
        if a[1] in ("4", "5", "6", "7"):  # tet, hex, prism, pyramid
            for tag in a[3 + int(a[2]):]:
                used[index[int(tag)]] = True
    return nodes, used


def holds_node(D, nodes):
    """Per dual cell c: node c lies in the bounding box of the cell's points."""
    sizes = np.diff(D.offsets)
    owner_of_value = np.repeat(D.owner, sizes)
    nI = len(D.neighbour)
    internal_values = D.values[:D.offsets[nI]]
    lo = np.full((D.nCells, 3), np.inf)
    hi = np.full((D.nCells, 3), -np.inf)
    for cells, values in ((owner_of_value, D.values), (np.repeat(D.neighbour, sizes[:nI]), internal_values)):
        np.minimum.at(lo, cells, D.points[values])
        np.maximum.at(hi, cells, D.points[values])
    tol = 1e-12
    return np.all((nodes >= lo - tol) & (nodes <= hi + tol), axis=1)


def primal_edges(P):
    pairs = []
    for f in range(P.nFaces):
        face = P.face(f)
        k = len(face)
        for i in range(k):
            a, b = int(face[i]), int(face[(i + 1) % k])
            pairs.append((min(a, b), max(a, b)))
    return set(pairs)


def boundary_patch_sets(P):
    """Patches touching each boundary point and each boundary edge."""
    points, edges = {}, {}
    for name, _, start, size in P.patches:
        for f in range(start, start + size):
            face = [int(v) for v in P.face(f)]
            for i, a in enumerate(face):
                b = face[(i + 1) % len(face)]
                points.setdefault(a, set()).add(name)
                edges.setdefault((min(a, b), max(a, b)), set()).add(name)
    return points, edges


if __name__ == "__main__":
    t.main()
