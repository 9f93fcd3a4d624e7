"""Issue 9: multi-region meshes. Gmsh physical volumes become regions; a primal point on an
interface gets one dual cell per region around it, the interface is preserved like a boundary
and its dual faces form a faceZone. Shown on two boxes sharing a face (fluid, solid) and a
sphere of a second material inside a box, each at two sizes (and the sphere at a size where
Gmsh leaves a flat "cap" tet on it): checkMesh passes; the cellZones
partition the cells, each zone's volume equals the primal zone's and the interface faceZone's
area equals the primal interface's to 1e-12 relative; no dual cell straddles an interface;
-regions split writes per-region meshes with mappedWall patch pairs that each pass checkMesh;
NETGEN materials and OpenFOAM cellZones are regions too.
Internal surfaces with fluid on both sides (a plate dividing a box; a square plate and a tilted
disc with free edges inside the box, a fin standing on a wall): a faceZone with the primal
surface's area, or with -baffles two wall patches of that area."""
import os
import re
import unittest

import numpy as np

import pdtest as t

CASES = {
    # name: (geometry, sizes, region names)
    "two_regions": ("two_regions.geo", (0.15, 0.09), ("fluid", "solid")),
    "sphere_material": ("sphere_material.geo", (0.1, 0.06), ("fluid", "core")),
}


NETGEN_TWO_MATERIALS = """
geo = CSGeometry()
box = OrthoBrick(Pnt(0, 0, 0), Pnt(1, 1, 1)).bc("walls")
ball = Sphere(Pnt(0.5, 0.5, 0.5), 0.3).bc("interface")
geo.Add((box - ball).mat("fluid"))
geo.Add((ball * box).mat("core"))
maxh = 0.15
"""


def edge_count(mesh):
    pairs = set()
    for f in range(mesh.nFaces):
        face = mesh.face(f)
        for i in range(len(face)):
            a, b = int(face[i]), int(face[(i + 1) % len(face)])
            pairs.add((min(a, b), max(a, b)))
    return len(pairs)


def summary_dual_row(mesh):
    """The summary's dual row (points, edges, faces, cells): its edges come from Euler's formula."""
    return r"dual\s+%d\s+%d\s+%d\s+%d" % (len(mesh.points), edge_count(mesh), mesh.nFaces, mesh.nCells)


def interface_area(mesh, cell_region):
    """Sum of |S| over the internal faces whose cells are in different regions."""
    S, _ = mesh.face_geometry()
    nI = len(mesh.neighbour)
    between = cell_region[mesh.owner[:nI]] != cell_region[mesh.neighbour]
    return float(np.linalg.norm(S[:nI][between], axis=1).sum()), np.nonzero(between)[0]


class Regions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("regions")

    def mesh(self, name, size):
        geo, _, _ = CASES[name]
        return t.cached_gmsh("%s_%g.msh" % (name, size), os.path.join(t.GEOMETRY, geo), "-setnumber", "size", str(size),
                             "-format", "msh22")

    def regions_of(self, case, names):
        mesh = t.PolyMeshData(case)
        zones = t.read_zones(os.path.join(case, "constant", "polyMesh"), "cellZones")
        self.assertEqual(sorted(zones), sorted(names))
        region = np.full(mesh.nCells, -1)
        for i, n in enumerate(names):
            labels = zones[n][0]
            self.assertTrue((region[labels] == -1).all(), "a cell in two zones")
            region[labels] = i
        self.assertTrue((region >= 0).all(), "cells in no zone")
        return mesh, region, zones

    def test_dual_preserves_regions_and_interfaces(self):
        for name, (_, sizes, names) in CASES.items():
            for size in sizes:
                with self.subTest(case=name, size=size):
                    self.check_regions(self.mesh(name, size), "%s_%g" % (name, size), names)

    def test_netgen_materials_are_regions(self):
        vol, _ = t.cached_netgen("ng_two_materials", NETGEN_TWO_MATERIALS)
        self.check_regions(vol, "ng_two_materials", ("fluid", "core"))

    def check_regions(self, msh, name, names):
        """The dual of `msh` (two regions `names`) against its primal, as the module doc says."""
        primal_case = os.path.join(self.work, name + "_primal")
        t.polyDual("-noDual", msh, "-case", primal_case, "-format", "ascii")
        case = os.path.join(self.work, name)
        out = t.polyDual(msh, "-case", case, "-format", "ascii").stdout
        self.assertIn("regions 2:", out)
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-3000:])

        primal, primal_region, _ = self.regions_of(primal_case, names)
        dual, dual_region, _ = self.regions_of(case, names)
        # Every dual cell is closed, and the zones' volumes are the primal zones'.
        self.assertLess(dual.cell_openness().max(), 1e-12)
        pv, dv = primal.cell_volumes(), dual.cell_volumes()
        for i, n in enumerate(names):
            vp, vd = pv[primal_region == i].sum(), dv[dual_region == i].sum()
            self.assertLess(abs(vd - vp) / vp, 1e-12, "%s volume %r vs primal %r" % (n, vd, vp))
        # The interface: same area as the primal's, and it is exactly the faceZone.
        ap, _ = interface_area(primal, primal_region)
        ad, between = interface_area(dual, dual_region)
        self.assertLess(abs(ad - ap) / ap, 1e-12, "interface area %r vs primal %r" % (ad, ap))
        face_zones = t.read_zones(os.path.join(case, "constant", "polyMesh"), "faceZones")
        zone = face_zones["%s_to_%s" % names]
        self.assertEqual(sorted(zone[0].tolist()), between.tolist())
        # flipMap is false exactly where the normal runs from the first region to the second.
        self.assertTrue(((dual_region[dual.owner[zone[0]]] == 1) == (zone[1] == 1)).all())
        self.assertRegex(out, summary_dual_row(dual))
        # More dual cells than primal points: one per region at interface points.
        self.assertGreater(dual.nCells, len(primal.points))
        # The primal as an OpenFOAM polyMesh with cellZones gives the same dual.
        again = case + "_from_polyMesh"
        t.polyDual(primal_case, "-case", again, "-format", "ascii")
        redone, redone_region, _ = self.regions_of(again, names)
        self.assertEqual(redone.nCells, dual.nCells)
        rv = redone.cell_volumes()
        for i in range(len(names)):
            self.assertLess(abs(rv[redone_region == i].sum() - dv[dual_region == i].sum()), 1e-12)
        return out

    def test_cap_tet_on_the_sphere(self):
        # At this size Gmsh leaves a flat tet on the sphere's fluid side, all four points on the
        # interface: its central point is lifted off the wall (dual/computeCentralPoints.cpp);
        # left on it, the ridge edge's dual face lay in the interface (an inverted face pyramid,
        # non-orthogonality 70 deg) and checkMesh failed whatever the repair.
        out = self.check_regions(self.mesh("sphere_material", 0.07), "sphere_material_cap", ("fluid", "core"))
        self.assertRegex(out, r"cap tets \(flat, on a curved wall\): 1 central points lifted off the wall")
        self.assertIn("repaired 0 cells", out)

    def test_no_dual_cell_straddles_the_interface(self):
        # Two boxes: every point of a fluid cell has x <= 1, of a solid cell x >= 1.
        case = os.path.join(self.work, "straddle")
        t.polyDual(self.mesh("two_regions", 0.15), "-case", case, "-format", "ascii")
        mesh, region, _ = self.regions_of(case, ("fluid", "solid"))
        x = mesh.points[:, 0]
        for c in range(mesh.nCells):
            faces = np.concatenate([np.nonzero(mesh.owner == c)[0], np.nonzero(mesh.neighbour == c)[0]])
            xs = np.concatenate([x[mesh.face(f)] for f in faces])
            if region[c] == 0:
                self.assertLessEqual(xs.max(), 1 + 1e-12)
            else:
                self.assertGreaterEqual(xs.min(), 1 - 1e-12)

    def test_regions_split(self):
        for name, (_, sizes, names) in CASES.items():
            with self.subTest(case=name):
                case = os.path.join(self.work, name + "_split")
                out = t.polyDual(self.mesh(name, sizes[0]), "-case", case, "-regions", "split", "-format", "ascii").stdout
                for n in names:
                    self.assertIn("region %s:" % n, out)
                    p = t.openfoam("checkMesh -case %s -region %s" % (case, n), check=False)
                    self.assertIn("\nMesh OK.", p.stdout, p.stdout[-3000:])
                    boundary = open(os.path.join(case, "constant", n, "polyMesh", "boundary")).read()
                    other = names[1] if n == names[0] else names[0]
                    block = re.search(r"%s_to_%s\s*\{(.*?)\}" % (n, other), boundary, re.S).group(1)
                    self.assertIn("mappedWall", block)
                    self.assertRegex(block, r"sampleRegion\s+%s;" % other)
                    self.assertRegex(block, r"samplePatch\s+%s_to_%s;" % (other, n))
                self.assertFalse(os.path.exists(os.path.join(case, "constant", "polyMesh")))

    def plate(self, size):
        return t.cached_gmsh("plate_divider_%g.msh" % size, os.path.join(t.GEOMETRY, "plate_divider.geo"), "-setnumber", "size",
                             str(size), "-format", "msh22")

    def test_internal_surface_is_a_face_zone(self):
        for size in (0.15, 0.1):
            with self.subTest(size=size):
                case = os.path.join(self.work, "plate_%g" % size)
                out = t.polyDual(self.plate(size), "-case", case, "-format", "ascii").stdout
                self.assertRegex(out, r"note: \d+ surface elements on internal faces kept as faceZones")
                r = t.checkMesh(case)
                self.assertTrue(r["ok"], r["text"][-3000:])
                mesh = t.PolyMeshData(case)
                labels, flip = t.read_zones(os.path.join(case, "constant", "polyMesh"), "faceZones")["plate"]
                S, C = mesh.face_geometry()
                self.assertTrue((labels < len(mesh.neighbour)).all())
                self.assertTrue(np.allclose(C[labels, 0], 0.5, atol=1e-12), "a plate face off the plate")
                self.assertLess(abs(np.linalg.norm(S[labels], axis=1).sum() - 1.0), 1e-12)  # the plate is 1 x 1
                # Oriented consistently: with flipMap applied, every normal points the same way.
                nx = S[labels, 0] * np.where(flip == 1, -1, 1)
                self.assertTrue((nx > 0).all() or (nx < 0).all())
                self.assertEqual(t.read_zones(os.path.join(case, "constant", "polyMesh"), "cellZones")["fluid"][0].size, mesh.nCells)

    def test_baffles_make_two_wall_patches(self):
        case = os.path.join(self.work, "plate_baffles")
        t.polyDual(self.plate(0.1), "-case", case, "-format", "ascii", "-baffles")
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-3000:])
        mesh = t.PolyMeshData(case)
        S, C = mesh.face_geometry()
        patches = {name: (kind, start, size) for name, kind, start, size in mesh.patches}
        areas = {}
        for side in ("plate_master", "plate_slave"):
            kind, start, size = patches[side]
            self.assertEqual(kind, "wall")
            self.assertTrue(np.allclose(C[start:start + size, 0], 0.5, atol=1e-12))
            areas[side] = np.linalg.norm(S[start:start + size], axis=1).sum()
            self.assertLess(abs(areas[side] - 1.0), 1e-12)
        self.assertEqual(patches["plate_master"][2], patches["plate_slave"][2])
        # The two sides face away from each other.
        m, sl = patches["plate_master"], patches["plate_slave"]
        self.assertTrue((np.sign(S[m[1]:m[1] + m[2], 0]) == -np.sign(S[sl[1]:sl[1] + sl[2], 0][0])).all())

    def free_surface(self, geo, size):
        return t.cached_gmsh("%s_%g.msh" % (geo, size), os.path.join(t.GEOMETRY, geo + ".geo"), "-setnumber", "size", str(size),
                             "-format", "msh22")

    def test_surfaces_with_free_edges(self):
        # A square plate and a tilted disc inside a box, their edges free in the fluid, and a
        # fin standing on the floor (two free edges end on the wall): the cells of their points
        # split into the two sides (the cut closed beyond the edge, at the wall down to it).
        for geo, name in (("plate_embedded", "plate"), ("disc_tilted", "disc"), ("fin_on_wall", "fin")):
            for size in (0.1, 0.06):
                with self.subTest(geometry=geo, size=size):
                    msh = self.free_surface(geo, size)
                    primal_case = os.path.join(self.work, "%s_%g_primal" % (geo, size))
                    t.polyDual("-noDual", msh, "-case", primal_case, "-format", "ascii")
                    primal = t.PolyMeshData(primal_case)
                    pz, _ = t.read_zones(os.path.join(primal_case, "constant", "polyMesh"), "faceZones")[name]
                    Sp, _ = primal.face_geometry()
                    primal_area = np.linalg.norm(Sp[pz], axis=1).sum()
                    on_surface = np.unique(np.concatenate([primal.face(f) for f in pz])).size

                    case = os.path.join(self.work, "%s_%g" % (geo, size))
                    out = t.polyDual(msh, "-case", case, "-format", "ascii").stdout
                    self.assertNotIn("warning", out)
                    r = t.checkMesh(case)
                    self.assertTrue(r["ok"], r["text"][-3000:])
                    dual = t.PolyMeshData(case)
                    self.assertEqual(dual.nCells, len(primal.points) + on_surface)  # two sides per surface point
                    self.assertRegex(out, summary_dual_row(dual))
                    self.assertLess(dual.cell_openness().max(), 1e-12)
                    labels, flip = t.read_zones(os.path.join(case, "constant", "polyMesh"), "faceZones")[name]
                    S, C = dual.face_geometry()
                    self.assertLess(abs(np.linalg.norm(S[labels], axis=1).sum() - primal_area) / primal_area, 1e-12)
                    # One sense: with flipMap applied all normals agree with the primal zone's.
                    signed = S[labels] * np.where(flip == 1, -1.0, 1.0)[:, None]
                    mean = signed.sum(axis=0)
                    self.assertTrue((signed @ mean > 0).all())

                    baffled = case + "_baffles"
                    t.polyDual(msh, "-case", baffled, "-format", "ascii", "-baffles")
                    r = t.checkMesh(baffled)
                    self.assertTrue(r["ok"], r["text"][-3000:])
                    mesh = t.PolyMeshData(baffled)
                    S, C = mesh.face_geometry()
                    patches = {n: (kind, start, size) for n, kind, start, size in mesh.patches}
                    sums = []
                    for side in (name + "_master", name + "_slave"):
                        kind, start, count = patches[side]
                        self.assertEqual(kind, "wall")
                        area = np.linalg.norm(S[start:start + count], axis=1).sum()
                        self.assertLess(abs(area - primal_area) / primal_area, 1e-12)
                        sums.append(S[start:start + count].sum(axis=0))
                    self.assertEqual(patches[name + "_master"][2], patches[name + "_slave"][2])
                    # Flat surfaces: the two sides' area vectors cancel exactly.
                    self.assertLess(np.linalg.norm(sums[0] + sums[1]), 1e-12)
                    self.assertAlmostEqual(mesh.total_volume(), 1.0, delta=1e-12)

if __name__ == "__main__":
    t.main()
