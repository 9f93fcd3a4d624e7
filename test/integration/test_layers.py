#!/usr/bin/python3
# ctest-labels: sanitize
"""Issue 19: boundary layers kept. Prism and hex layers (Gmsh extrusions made here: a flat wall
into graded prisms, recombined quads into hexes with pyramids to the tets, prisms along the
normals of a sphere, two bodies with layers on the floor of one and the ceiling of the other)
pass through as they are and only the tet core becomes the dual. Judged by OpenFOAM's checkMesh
and by invariants computed with the independent reader: exact volume, every kept cell's volume
its primal cell's, the walls under the layers the primal's faces, the cell count, the layers
away from the core still pure prisms / hexes, and -keep none the full dual of every cell."""
import os
import re
import unittest

import numpy as np

import pdtest as t

LAYERS = 5  # flat walls: graded layers, first height 0.01, ratio 1.4 (the 5 layers)
GRADED = "{1,1,1,1,1}, {0.1,0.24,0.436,0.71,1}"

# The unit square floor (surface 1) both boxes stand on.
UNIT_FLOOR = """DefineConstant[ size = 0.1 ];
Mesh.RandomSeed = 19;
lc = size;
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc}; Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
"""

FLAT = """// A unit box: %(layers)d graded layers of %(what)s on the floor (0.1 thick), tets above.
""" + UNIT_FLOOR + """%(recombine)s
layer[] = Extrude {0, 0, 0.1} { Surface{1}; Layers{ %(graded)s }; Recombine; };
core[] = Extrude {0, 0, 0.9} { Surface{layer[0]}; };
Physical Surface("floor") = {1};
Physical Surface("top") = {core[0]};
Physical Surface("sides") = {layer[2], layer[3], layer[4], layer[5], core[2], core[3], core[4], core[5]};
Physical Volume("fluid") = {layer[1], core[1]};
"""

# A sphere (radius 0.25) in the unit box with 4 layers extruded along its normals (no vector:
# Gmsh's built-in boundary-layer extrusion), prisms, or hexes from recombined quads (pyramids to
# the tets), the box meshed with tets around them.
SPHERE = """DefineConstant[ size = 0.12 ];
Mesh.RandomSeed = 19;
lc = size; r = 0.25; ls = size * 0.6;
Point(1) = {0.5, 0.5, 0.5, ls};
Point(2) = {0.5 + r, 0.5, 0.5, ls}; Point(3) = {0.5, 0.5 + r, 0.5, ls}; Point(4) = {0.5 - r, 0.5, 0.5, ls};
Point(5) = {0.5, 0.5 - r, 0.5, ls}; Point(6) = {0.5, 0.5, 0.5 + r, ls}; Point(7) = {0.5, 0.5, 0.5 - r, ls};
Circle(1) = {2, 1, 3}; Circle(2) = {3, 1, 4}; Circle(3) = {4, 1, 5}; Circle(4) = {5, 1, 2};
Circle(5) = {6, 1, 2}; Circle(6) = {2, 1, 7}; Circle(7) = {7, 1, 4}; Circle(8) = {4, 1, 6};
Circle(9) = {3, 1, 6}; Circle(10) = {6, 1, 5}; Circle(11) = {5, 1, 7}; Circle(12) = {7, 1, 3};
Curve Loop(1) = {1, 9, 5}; Surface(1) = {1} In Sphere{1};
Curve Loop(2) = {2, 8, -9}; Surface(2) = {2} In Sphere{1};
Curve Loop(3) = {3, -10, -8}; Surface(3) = {3} In Sphere{1};
Curve Loop(4) = {4, -5, 10}; Surface(4) = {4} In Sphere{1};
Curve Loop(5) = {-1, 6, 12}; Surface(5) = {5} In Sphere{1};
Curve Loop(6) = {-2, -12, 7}; Surface(6) = {6} In Sphere{1};
Curve Loop(7) = {-3, -7, -11}; Surface(7) = {7} In Sphere{1};
Curve Loop(8) = {-4, 11, -6}; Surface(8) = {8} In Sphere{1};
s[] = {1:8};
%(recombine)s
layer[] = Extrude { Surface{s[]}; Layers{ {1,1,1,1}, {0.01,0.025,0.045,0.07} }; Recombine; };
top[] = {}; vol[] = {};
For i In {0:7}
  top[] += layer[5 * i]; vol[] += layer[5 * i + 1];
EndFor
Point(1001) = {0, 0, 0, lc}; Point(1002) = {1, 0, 0, lc}; Point(1003) = {1, 1, 0, lc}; Point(1004) = {0, 1, 0, lc};
Point(1005) = {0, 0, 1, lc}; Point(1006) = {1, 0, 1, lc}; Point(1007) = {1, 1, 1, lc}; Point(1008) = {0, 1, 1, lc};
Line(5101) = {1001, 1002}; Line(5102) = {1002, 1003}; Line(5103) = {1003, 1004}; Line(5104) = {1004, 1001};
Line(5105) = {1005, 1006}; Line(5106) = {1006, 1007}; Line(5107) = {1007, 1008}; Line(5108) = {1008, 1005};
Line(5109) = {1001, 1005}; Line(5110) = {1002, 1006}; Line(5111) = {1003, 1007}; Line(5112) = {1004, 1008};
Curve Loop(5101) = {5101, 5102, 5103, 5104}; Plane Surface(5101) = {5101};
Curve Loop(5102) = {5105, 5106, 5107, 5108}; Plane Surface(5102) = {5102};
Curve Loop(5103) = {5101, 5110, -5105, -5109}; Plane Surface(5103) = {5103};
Curve Loop(5104) = {5102, 5111, -5106, -5110}; Plane Surface(5104) = {5104};
Curve Loop(5105) = {5103, 5112, -5107, -5111}; Plane Surface(5105) = {5105};
Curve Loop(5106) = {5104, 5109, -5108, -5112}; Plane Surface(5106) = {5106};
Surface Loop(5101) = {5101:5106};
Surface Loop(5102) = {top[]};
Volume(5101) = {5101, 5102};
Physical Surface("sphere") = {s[]};
Physical Surface("box") = {5101:5106};
Physical Volume("fluid") = {vol[], 5101};
"""

# Two bodies stacked (two regions, an interface at z = 1): the lower with 4 prism layers on its
# floor, the upper with 4 on its ceiling, tets between.
TWO_BODIES = UNIT_FLOOR + """floor[] = Extrude {0, 0, 0.1} { Surface{1}; Layers{4}; Recombine; };
lower[] = Extrude {0, 0, 0.9} { Surface{floor[0]}; };
upper[] = Extrude {0, 0, 0.9} { Surface{lower[0]}; };
ceiling[] = Extrude {0, 0, 0.1} { Surface{upper[0]}; Layers{4}; Recombine; };
Physical Surface("floor") = {1};
Physical Surface("ceiling") = {ceiling[0]};
Physical Surface("sides") = {floor[{2:5}], lower[{2:5}], upper[{2:5}], ceiling[{2:5}]};
Physical Volume("lower") = {floor[1], lower[1]};
Physical Volume("upper") = {upper[1], ceiling[1]};
"""

# name: (geo text, coarse size, fine size, wall patches under the layers, layers, kept shape)
MESHES = {
    "prisms_flat": (FLAT % {"layers": LAYERS, "what": "prisms", "recombine": "", "graded": GRADED},
                    "0.1", "0.07", ["floor"], LAYERS, "prisms"),
    "hexes_flat": (FLAT % {"layers": LAYERS, "what": "hexes (recombined quads) with pyramids to the tets",
                           "recombine": "Recombine Surface{1};", "graded": GRADED},
                   "0.1", "0.07", ["floor"], LAYERS, "hexahedra"),
    "prisms_sphere": (SPHERE % {"recombine": ""}, "0.12", "0.09", ["sphere"], 4, "prisms"),
    "hexes_sphere": (SPHERE % {"recombine": "Recombine Surface{s[]};"}, "0.12", "0.1", ["sphere"], 4,
                     "hexahedra"),
    "two_bodies": (TWO_BODIES, "0.12", "0.09", ["floor", "ceiling"], 4, "prisms"),
}


def primal_mesh(name, level):
    geo_text, coarse, fine = MESHES[name][:3]
    d = os.path.join(t.WORK, "meshes")
    os.makedirs(d, exist_ok=True)
    geo = os.path.join(d, "layers_%s.geo" % name)
    with open(geo, "w") as f:
        f.write(geo_text)
    return t.cached_gmsh("layers_%s_%s.msh" % (name, level), geo, "-setnumber", "size",
                         coarse if level == "coarse" else fine, "-format", "msh22")


def cell_points(mesh):
    """Per cell, the set of its points."""
    out = [set() for _ in range(mesh.nCells)]
    for f in range(mesh.nFaces):
        pts = mesh.face(f)
        out[mesh.owner[f]].update(int(p) for p in pts)
        if f < len(mesh.neighbour):
            out[mesh.neighbour[f]].update(int(p) for p in pts)
    return out


def cell_face_counts(mesh):
    n = np.zeros(mesh.nCells, dtype=int)
    np.add.at(n, mesh.owner, 1)
    np.add.at(n, mesh.neighbour, 1)
    return n


def patch_faces(mesh, name):
    """The patch's faces as sorted tuples of rounded coordinates, and their areas."""
    S, _ = mesh.face_geometry()
    for pname, _, start, size in mesh.patches:
        if pname == name:
            faces = sorted(tuple(sorted(tuple(np.round(mesh.points[p], 12)) for p in mesh.face(f)))
                           for f in range(start, start + size))
            return faces, np.linalg.norm(S[start:start + size], axis=1)
    raise AssertionError("no patch " + name)


def extra_cells(summary):
    """Cells the repair adds beyond one per point: split pieces beyond one per split point."""
    extra = 0
    m = re.search(r"(\d+) split at re-entrant edges into (\d+) cells", summary)
    if m:
        extra += int(m.group(2)) - int(m.group(1))
    m = re.search(r"the cells of (\d+) points split into (\d+) corner pieces", summary)
    if m:
        extra += int(m.group(2)) - int(m.group(1))
    return extra


class Layers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("layers")

    def convert(self, name, level, *options):
        tag = "%s_%s%s" % (name, level, "".join(o.strip("-").replace(",", "") for o in options))
        primal = os.path.join(self.work, tag + "_primal")
        dual = os.path.join(self.work, tag + "_dual")
        t.polyDual("-noDual", primal_mesh(name, level), "-case", primal, "-format", "ascii")
        out = t.polyDual(primal_mesh(name, level), "-case", dual, "-format", "ascii", *options).stdout
        return t.PolyMeshData(primal), t.PolyMeshData(dual), dual, out

    def test_layers_kept(self):
        for name in MESHES:
            for level in ("coarse", "fine"):
                with self.subTest(mesh=name, level=level):
                    self.check_kept(name, level)

    def check_kept(self, name, level):
        walls, layers, shape = MESHES[name][3:]
        primal, dual, case, out = self.convert(name, level)
        report = t.checkMesh(case)
        self.assertTrue(report["ok"], report["text"][-3000:])
        # Volume exact.
        pv = primal.total_volume()
        self.assertLess(abs(dual.total_volume() - pv) / pv, 1e-12)

        # The kept cells: the primal prisms / hexes (5 or 6 faces), found in the dual as the cells
        # whose primal points are exactly their corners (a dual cell of the core holds at most
        # one primal point, its own).
        pfaces = cell_face_counts(primal)
        pcorners = cell_points(primal)
        kept_primal = [c for c in range(primal.nCells)
                       if (pfaces[c], len(pcorners[c])) in ((5, 6), (6, 8))]
        self.assertGreater(len(kept_primal), 0)
        index = {tuple(x): i for i, x in enumerate(primal.points)}
        primal_of_dual_point = np.array([index.get(tuple(x), -1) for x in dual.points])
        by_corners = {frozenset(pcorners[c]): c for c in kept_primal}
        pvol, dvol = primal.cell_volumes(), dual.cell_volumes()
        matched = {}
        for d, pts in enumerate(cell_points(dual)):
            corners = frozenset(int(primal_of_dual_point[p]) for p in pts if primal_of_dual_point[p] >= 0)
            if corners in by_corners:
                matched[by_corners[corners]] = d
        self.assertEqual(len(matched), len(kept_primal), "every prism / hex is a cell of the output")
        worst = max(abs(dvol[d] - pvol[c]) / pvol[c] for c, d in matched.items())
        self.assertLess(worst, 1e-12, "kept cell volume vs its primal cell's")
        m = re.search(r"kept cells (\d+) \(prisms (\d+), hexes (\d+), pyramids (\d+)\)", out)
        self.assertIsNotNone(m, out)
        self.assertEqual(int(m.group(1)), len(kept_primal))

        # Cells: the kept ones plus one per point of the dualled cells of each region (a point
        # on a region interface has a dual cell on either side), + repair splits.
        region = np.zeros(primal.nCells, dtype=int)
        zones = t.read_zones(os.path.join(os.path.dirname(case), os.path.basename(case)[:-5] + "_primal",
                                          "constant", "polyMesh"), "cellZones")
        for r, (labels, _) in enumerate(zones.values()):
            region[labels] = r
        core_points = set()
        for c in range(primal.nCells):
            if c not in matched:
                core_points |= {(region[c], p) for p in pcorners[c]}
        self.assertEqual(dual.nCells, len(kept_primal) + len(core_points) + extra_cells(out))

        # The walls under the layers: exactly the primal's faces, with the same areas.
        for wall in walls:
            pf, pa = patch_faces(primal, wall)
            df, da = patch_faces(dual, wall)
            self.assertEqual(len(df), len(pf), wall)
            self.assertEqual(df, pf, wall)
            self.assertLess(abs(da.sum() - pa.sum()) / pa.sum(), 1e-12, wall)

        # All layers but the one touching the core stay pure prisms / hexes in checkMesh's count
        # (a lower bound: some dual cells are hex-shaped too, e.g. the repair's corner pieces),
        # and, cell by cell, every kept cell with no point on the core is its primal cell's
        # faces exactly.
        of_shape = {"hexahedra": (6, 8), "prisms": (5, 6)}[shape]
        pure = sum(1 for c in kept_primal if (pfaces[c], len(pcorners[c])) == of_shape) * (layers - 1) // layers
        counted = int(re.search(r"\n\s+%s:\s+(\d+)" % shape, report["text"]).group(1))
        self.assertGreaterEqual(counted, pure, report["text"][:3000])
        dfaces = cell_face_counts(dual)
        core_point_ids = {p for _, p in core_points}
        away = [c for c in kept_primal if not (pcorners[c] & core_point_ids)]
        self.assertGreaterEqual(len(away), pure)
        for c in away:
            self.assertEqual(dfaces[matched[c]], pfaces[c], "kept cell %d away from the core" % c)
        print("%s %s: Mesh OK., primal cells %d, kept %d (away from the core %d), output cells %d, %s %d (pure layers %d), "
              "max non-orthogonality %.1f, max skewness %.2f, worst kept volume change %.1e"
              % (name, level, primal.nCells, len(kept_primal), len(away), dual.nCells, shape, counted, pure,
                 report["maxNonOrth"], report["maxSkewness"], worst), flush=True)

    def test_openfoam_polymesh_with_prisms(self):
        # An OpenFOAM polyMesh as input (the primal written by -noDual): its prisms are kept too.
        for name in ("prisms_flat", "prisms_sphere"):
            with self.subTest(mesh=name):
                msh = primal_mesh(name, "coarse")
                primal = os.path.join(self.work, name + "_foam_primal")
                dual = os.path.join(self.work, name + "_foam_dual")
                t.polyDual("-noDual", msh, "-case", primal)
                out = t.polyDual(primal, "-case", dual).stdout
                self.assertTrue(t.checkMesh(dual)["ok"])
                P = t.PolyMeshData(primal)
                n_prisms = int(np.sum((cell_face_counts(P) == 5)))
                self.assertIn("kept cells %d (prisms %d, hexes 0, pyramids 0)" % (n_prisms, n_prisms), out)
                self.assertLess(abs(t.PolyMeshData(dual).total_volume() / P.total_volume() - 1), 1e-12)

    def test_keep_none_is_the_full_dual(self):
        # -keep none: every cell dualled, one cell per primal point, as before the option.
        for name in ("prisms_flat", "hexes_flat"):
            with self.subTest(mesh=name):
                primal, dual, case, out = self.convert(name, "coarse", "-keep", "none")
                self.assertTrue(t.checkMesh(case)["ok"])
                self.assertNotIn("kept cells", out)
                self.assertEqual(dual.nCells, len(primal.points) + extra_cells(out))

    def test_keep_none_from_the_dictionary(self):
        # system/polyDualDict's `keep none;` is -keep none, byte for byte.
        msh = primal_mesh("prisms_flat", "coarse")
        a = os.path.join(self.work, "dict_cmdline")
        b = os.path.join(self.work, "dict_file")
        t.polyDual(msh, "-case", a, "-keep", "none")
        os.makedirs(os.path.join(b, "system"), exist_ok=True)
        with open(os.path.join(b, "system", "polyDualDict"), "w") as f:
            f.write("keep none;\n")
        t.polyDual(msh, "-case", b)
        for n in ("points", "faces", "owner", "neighbour", "boundary"):
            with open(os.path.join(a, "constant", "polyMesh", n), "rb") as fa, \
                    open(os.path.join(b, "constant", "polyMesh", n), "rb") as fb:
                self.assertEqual(fa.read(), fb.read(), n)

    def test_tet_mesh_unchanged_by_keep(self):
        # A mesh with no prism or hex: the default run is the -keep none run, byte for byte.
        msh = t.cached_gmsh("cube_coarse.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber",
                            "size", "0.1", "-format", "msh22")
        a = os.path.join(self.work, "tets_default")
        b = os.path.join(self.work, "tets_none")
        out_a = t.polyDual(msh, "-case", a).stdout
        out_b = t.polyDual(msh, "-case", b, "-keep", "none").stdout
        self.assertEqual(re.sub(r"time .*|.* s +peak .*|.*-> .*", "", out_a),
                         re.sub(r"time .*|.* s +peak .*|.*-> .*", "", out_b))
        for n in ("points", "faces", "owner", "neighbour", "boundary"):
            with open(os.path.join(a, "constant", "polyMesh", n), "rb") as fa, \
                    open(os.path.join(b, "constant", "polyMesh", n), "rb") as fb:
                self.assertEqual(fa.read(), fb.read(), n)

    def test_regions_keep_their_kept_cells(self):
        # Two bodies: every kept cell stays in its region's cellZone; the interface is a faceZone.
        primal, dual, case, out = self.convert("two_bodies", "coarse")
        zones = t.read_zones(os.path.join(case, "constant", "polyMesh"), "cellZones")
        self.assertEqual(sorted(zones), ["lower", "upper"])
        self.assertEqual(sum(len(z[0]) for z in zones.values()), dual.nCells)
        vol = dual.cell_volumes()
        lower = float(vol[zones["lower"][0]].sum())
        upper = float(vol[zones["upper"][0]].sum())
        self.assertAlmostEqual(lower, 1.0, delta=1e-12)
        self.assertAlmostEqual(upper, 1.0, delta=1e-12)
        self.assertIn("lower_to_upper", t.read_zones(os.path.join(case, "constant", "polyMesh"), "faceZones"))

    def test_regions_split_ignores_keep(self):
        # -regions split: every cell dualled, as with -keep none, byte for byte.
        msh = primal_mesh("two_bodies", "coarse")
        a = os.path.join(self.work, "split_default")
        b = os.path.join(self.work, "split_none")
        t.polyDual(msh, "-case", a, "-regions", "split")
        t.polyDual(msh, "-case", b, "-regions", "split", "-keep", "none")
        for region in ("lower", "upper"):
            for n in ("points", "faces", "owner", "neighbour", "boundary"):
                with open(os.path.join(a, "constant", region, "polyMesh", n), "rb") as fa, \
                        open(os.path.join(b, "constant", region, "polyMesh", n), "rb") as fb:
                    self.assertEqual(fa.read(), fb.read(), region + "/" + n)

    def test_bad_keep_word(self):
        p = t.polyDual(primal_mesh("prisms_flat", "coarse"), "-case", os.path.join(self.work, "bad"),
                       "-keep", "prism,tet", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("-keep", p.stderr)
        self.assertIn("tet", p.stderr)


if __name__ == "__main__":
    t.main()
