#!/usr/bin/python3
# ctest-labels: sanitize
"""Issue 19: boundary layers kept. Prism and hex layers (Gmsh extrusions made here: a flat wall
into graded prisms, recombined quads into hexes with pyramids to the tets, prisms along the
normals of a sphere, two bodies with layers on the floor of one and the ceiling of the other)
pass through as they are and only the tet core becomes the dual. Judged by OpenFOAM's checkMesh
and by invariants computed with the independent reader: exact volume, every kept cell's volume
its primal cell's, the walls under the layers the primal's faces, the cell count, the layers
away from the core still pure prisms / hexes, and -keep none the full dual of every cell.
NETGEN's own layers too (python3-netgen's Mesh.BoundaryLayer, saved as .vol and .neu): prisms
around a sphere, the same invariants, the volume the .vol's computed here from its elements."""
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


# NETGEN's layers: a sphere (radius 0.25) in the unit box, meshed by NETGEN at NG_SIZES, three
# layers grown on it by NETGEN (Mesh.BoundaryLayer), each its own material (a region).
NG_SPHERE = """
box = OrthoBrick(Pnt(0, 0, 0), Pnt(1, 1, 1)).bc('walls')
sphere = Sphere(Pnt(0.5, 0.5, 0.5), 0.25).bc('sphere')
geo = CSGeometry()
geo.Add((box - sphere).mat('fluid'))
"""
NG_SIZES = {"coarse": "0.12", "fine": "0.09"}
# A cylinder through the unit box (radius %(radius)s): its wall meets the box's faces at edges,
# where NETGEN's layers stay at a point and put pyramids (and tets) beside their prisms.
NG_CYLINDER = """
box = OrthoBrick(Pnt(0, 0, 0), Pnt(1, 1, 1)).bc('walls')
cyl = Cylinder(Pnt(0.5, 0.5, 0), Pnt(0.5, 0.5, 1), %(radius)s).bc('cyl')
geo = CSGeometry()
geo.Add((box - cyl).mat('fluid'))
"""
# A cube-shaped hole (0.3 wide) in the middle of the box: layers round its edges and corners.
NG_CUBE_HOLE = """
box = OrthoBrick(Pnt(0, 0, 0), Pnt(1, 1, 1)).bc('walls')
hole = OrthoBrick(Pnt(0.35, 0.35, 0.35), Pnt(0.65, 0.65, 0.65)).bc('hole')
geo = CSGeometry()
geo.Add((box - hole).mat('fluid'))
"""
# A sphere (radius 0.35) centred on the box's floor: its wall meets the floor at a circle.
NG_SPHERE_CUT = """
box = OrthoBrick(Pnt(0, 0, 0), Pnt(1, 1, 1)).bc('walls')
sphere = Sphere(Pnt(0.5, 0.5, 0), 0.35).bc('sphere')
geo = CSGeometry()
geo.Add((box - sphere).mat('fluid'))
"""
NG_DEPTHS = (0.03, 0.015, 0.005)  # three layers, 0.005, 0.01 and 0.015 thick from the wall

# Loads the tet mesh `base`, grows layers on the faces named `wall`, saves `vol` and `neu`.
# NETGEN 6.2.1905's BoundaryLayer(bc, height, bulk domain, material) makes one layer: it clones
# the face's points, moves the old ones `height` into the bulk domain and fills the gap with
# prisms (pyramids and tets where a point on an edge stays: the sphere has no edges). It grows
# into the face's inner domain, against its triangles' normals: a hole's wall (the fluid its
# outer domain) is turned first. Given a list of heights it overlaps its layers (each pass
# re-attaches the cells outside the bulk to the new surface points), so one layer per call, the
# bulk the previous layer's domain: each call moves the surface's points `depth` in, so the
# depths decrease (layer1 by the core, layer3 on the wall). one_region: the layers' cells given
# back to the fluid's domain.
NETGEN_LAYERS = """import netgen.meshing as nm
mesh = nm.Mesh()
mesh.Load(%(base)r)
walls = {}
for f in range(1, mesh.GetNFaceDescriptors() + 1):
    fd = mesh.FaceDescriptor(f)
    if fd.bcname == %(wall)r:
        if fd.domin == 0:
            for i, vertices in [(i, list(e.vertices)) for i, e in enumerate(mesh.Elements2D()) if e.index == f]:
                mesh.DeleteSurfaceElement(nm.ElementId2D(i))
                mesh.Add(nm.Element2D(f, vertices[::-1]))
            fd.domin, fd.domout = fd.domout, fd.domin
        walls[fd.bc] = fd.domin
mesh.Compress()
for bc, bulk in sorted(walls.items()):
    fluid = bulk
    for k, depth in enumerate(%(depths)r):
        layer = max(e.index for e in mesh.Elements3D()) + 1
        mesh.BoundaryLayer(bc, depth, bulk, 'layer' + str(k + 1))
        bulk = layer
    if %(one_region)r:
        for e in mesh.Elements3D():
            e.index = fluid
mesh.Save(%(vol)r)
mesh.Export(%(neu)r, 'Neutral Format')
"""


def netgen_layer_mesh(level, one_region=False, cylinder_radius=None, sphere_cut=False,
                      cube_hole=False):
    """NETGEN's sphere at `level` (a NG_SIZES key, else a maxh), the cylinder through the box,
    the sphere cut by the box's face, or the cube-shaped hole, with its layers: (vol, neu), made
    once per build tree."""
    if cube_hole:
        maxh, name, geometry, wall = level, "cube_hole", NG_CUBE_HOLE, "hole"
    elif cylinder_radius is not None:
        maxh, name, wall = level, "cylinder_%s" % cylinder_radius, "cyl"
        geometry = NG_CYLINDER % {"radius": cylinder_radius}
    elif sphere_cut:
        maxh, name, geometry, wall = level, "sphere_cut", NG_SPHERE_CUT, "sphere"
    else:
        maxh, name, geometry, wall = NG_SIZES[level], "sphere", NG_SPHERE, "sphere"
    base, _ = t.cached_netgen("ng_%s_%s" % (name, maxh), geometry + "maxh = %s\n" % maxh)
    d = os.path.join(t.WORK, "meshes")
    out = os.path.join(d, "ng_layers_%s_%s%s" % (name, maxh, "_one_region" if one_region else ""))
    vol, neu = out + ".vol", out + ".neu"
    if not (os.path.exists(vol) and os.path.exists(neu)):
        tmp = "%s.tmp%d" % (out, os.getpid())
        program = NETGEN_LAYERS % {"base": base, "wall": wall, "depths": NG_DEPTHS, "one_region": one_region,
                                   "vol": tmp + ".vol", "neu": tmp + ".neu"}
        t.run([t.NETGEN_PYTHON, "-c", program], cwd=d)
        os.replace(tmp + ".neu", neu)
        os.replace(tmp + ".vol", vol)
    return vol, neu


# A face of each NETGEN volume element (by node count), one orientation per shape.
NETGEN_FACES = {
    4: [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)],
    5: [(0, 3, 2, 1), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)],
    6: [(0, 2, 1), (3, 4, 5), (0, 1, 4, 3), (1, 2, 5, 4), (2, 0, 3, 5)],
    8: [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)],
}


def netgen_volume(sections):
    """The volume of a first-order .vol from its points and elements (netgen_vol_sections), by the
    divergence theorem over every element's faces, fanned about their vertex average (a warped
    quad counts alike from its two cells); {node count: sign of the elements' volumes} beside it,
    0 if the signs of one shape differ (a NETGEN element inside out)."""
    P = sections["points"]
    total, signs = 0.0, {}
    for n, faces in NETGEN_FACES.items():
        E = np.array([v for v in sections["volume_nodes"] if len(v) == n], dtype=np.int64).reshape(-1, n)
        if not len(E):
            continue
        V = np.zeros(len(E))
        for face in faces:
            X = P[E[:, face]]
            c = X.mean(axis=1)
            for k in range(len(face)):
                V += np.einsum("ij,ij->i", c, np.cross(X[:, k], X[:, (k + 1) % len(face)])) / 6
        total += float(np.abs(V).sum())
        signs[n] = 1 if (V > 0).all() else -1 if (V < 0).all() else 0
    return total, signs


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


def region_points(primal_case, primal, pcorners, exclude=()):
    """{(region, point)} over the primal cells not in `exclude`: the dual cells those make, one per
    point of each region (the regions: the cellZones of the -noDual case)."""
    region = np.zeros(primal.nCells, dtype=int)
    zones = t.read_zones(os.path.join(primal_case, "constant", "polyMesh"), "cellZones")
    for r, (labels, _) in enumerate(zones.values()):
        region[labels] = r
    return {(region[c], p) for c in range(primal.nCells) if c not in exclude for p in pcorners[c]}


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


class LayerChecks:
    """The invariants of a mesh whose layers are kept, for the Gmsh and the NETGEN meshes."""

    def convert(self, source, tag, *options):
        """`source` as it is (-noDual) and dualled with `options`, into self.work: the two cases
        and polyDual's stdout."""
        primal = os.path.join(self.work, tag + "_primal")
        dual = os.path.join(self.work, tag + "_dual")
        t.polyDual("-noDual", source, "-case", primal, "-format", "ascii")
        out = t.polyDual(source, "-case", dual, "-format", "ascii", *options).stdout
        return primal, dual, out

    def check_layers(self, primal_case, case, out, walls, layers, shape):
        """The dual `case` (polyDual's stdout `out`) against its primal (-noDual) `primal_case`:
        `walls` the patches under the layers, `layers` their number, `shape` checkMesh's name of
        the kept cells."""
        primal, dual = t.PolyMeshData(primal_case), t.PolyMeshData(case)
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
        core_points = region_points(primal_case, primal, pcorners, exclude=matched)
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
        print("%s: Mesh OK., primal cells %d, kept %d (away from the core %d), output cells %d, %s %d (pure layers %d), "
              "max non-orthogonality %.1f, max skewness %.2f, worst kept volume change %.1e"
              % (os.path.basename(case), primal.nCells, len(kept_primal), len(away), dual.nCells, shape, counted, pure,
                 report["maxNonOrth"], report["maxSkewness"], worst), flush=True)
        return primal, dual, matched


class Layers(LayerChecks, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("layers")

    def convert_mesh(self, name, level, *options):
        tag = "%s_%s%s" % (name, level, "".join(o.strip("-").replace(",", "") for o in options))
        primal, dual, out = self.convert(primal_mesh(name, level), tag, *options)
        return t.PolyMeshData(primal), t.PolyMeshData(dual), dual, out

    def test_layers_kept(self):
        for name in MESHES:
            for level in ("coarse", "fine"):
                with self.subTest(mesh=name, level=level):
                    self.check_kept(name, level)

    def check_kept(self, name, level):
        walls, layers, shape = MESHES[name][3:]
        _, _, case, out = self.convert_mesh(name, level)
        self.check_layers(case[:-len("_dual")] + "_primal", case, out, walls, layers, shape)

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
                primal, dual, case, out = self.convert_mesh(name, "coarse", "-keep", "none")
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
        primal, dual, case, out = self.convert_mesh("two_bodies", "coarse")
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



@unittest.skipUnless(t.netgen_available(), "NETGEN's Python module (python3-netgen) not installed")
class NetgenLayers(LayerChecks, unittest.TestCase):
    """Layers NETGEN made (Mesh.BoundaryLayer) on a sphere, read from the .vol and the .neu."""

    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("netgen_layers")

    def test_layers_kept(self):
        for level in NG_SIZES:
            with self.subTest(level=level):
                vol, _ = netgen_layer_mesh(level)
                sections = t.netgen_vol_sections(vol)
                # NETGEN made the layers: a prism on every sphere triangle in each of the three
                # layer domains, the rest tets.
                layers = len(NG_DEPTHS)
                self.assertEqual(sorted(sections["materials"].values()),
                                 ["fluid"] + ["layer%d" % (k + 1) for k in range(layers)])
                faces = sum(1 for bc in sections["surface_bc"] if sections["bcnames"][bc] == "sphere")
                prisms = sections["volume_np"].count(6)
                self.assertEqual(prisms, layers * faces)
                self.assertEqual(sections["volume_np"].count(4), len(sections["volume_np"]) - prisms)
                volume, signs = netgen_volume(sections)
                self.assertNotIn(0, signs.values(), "a NETGEN element inside out")

                primal_case, case, out = self.convert(vol, "sphere_" + level)
                r = t.checkMesh(primal_case)
                self.assertTrue(r["ok"], r["text"][-3000:])
                self.assertEqual(r["cells"], len(sections["volume_np"]))
                primal, dual, _ = self.check_layers(primal_case, case, out, ["sphere"], layers, "prisms")
                # The kept cells are NETGEN's prisms, all of them; the volume is the .vol's.
                self.assertIn("kept cells %d (prisms %d, hexes 0, pyramids 0)" % (prisms, prisms), out)
                self.assertLess(abs(primal.total_volume() / volume - 1), 1e-12)
                self.assertLess(abs(dual.total_volume() / volume - 1), 1e-12)
                # Every material a cellZone.
                zones = t.read_zones(os.path.join(case, "constant", "polyMesh"), "cellZones")
                self.assertEqual(sorted(zones), sorted(sections["materials"].values()))
                self.assertEqual(sum(len(z[0]) for z in zones.values()), dual.nCells)

    def check_valid(self, case, sections):
        """The dual `case` of the .vol read into `sections`: Mesh OK, within the repair's limits,
        the .vol's volume."""
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-3000:])
        self.assertLess(r["maxNonOrth"], 70)
        self.assertLess(r["maxSkewness"], 4)
        volume = netgen_volume(sections)[0]
        self.assertLess(abs(t.PolyMeshData(case).total_volume() / volume - 1), 1e-12)

    def test_layer_pyramids_at_the_walls_edges_kept(self):
        # Where the cylinder's wall meets the box's faces NETGEN's layers put pyramids on their
        # prisms' quads, within the layer's height. Kept with the prisms (by default, though
        # -keep does not list pyramids), every cell passes; dualled, with the layer's thin tets,
        # these two left 129 cells failing at up to 78 deg and 5 at 89 deg (skewness 11).
        for maxh, radius in (("0.08", "0.3"), ("0.1", "0.15")):
            with self.subTest(maxh=maxh, radius=radius):
                vol, _ = netgen_layer_mesh(maxh, cylinder_radius=radius)
                sections = t.netgen_vol_sections(vol)
                prisms, pyramids = sections["volume_np"].count(6), sections["volume_np"].count(5)
                self.assertGreater(pyramids, 0)
                _, case, out = self.convert(vol, "cylinder_%s_%s" % (maxh, radius))
                self.assertIn("kept cells %d (prisms %d, hexes 0, pyramids %d)"
                              % (prisms + pyramids, prisms, pyramids), out)
                self.check_valid(case, sections)

    def test_layer_pyramids_dualled_where_kept_they_fail(self):
        # Round a sphere cut by the box's floor, keeping the layers' pyramids leaves 20 cells
        # failing at up to 83 deg; the dual with them dualled with the core has none, and
        # polyDual takes it and says so.
        vol, _ = netgen_layer_mesh("0.12", sphere_cut=True)
        sections = t.netgen_vol_sections(vol)
        prisms, pyramids = sections["volume_np"].count(6), sections["volume_np"].count(5)
        self.assertGreater(pyramids, 0)
        _, case, out = self.convert(vol, "sphere_cut_0.12")
        self.assertIn("kept cells %d (prisms %d, hexes 0, pyramids 0)" % (prisms, prisms), out)
        self.assertRegex(out, r"the %d pyramids on the kept prisms' quads dualled with the core: "
                              r"[1-9]\d* cells failing before, 0 so" % pyramids)
        self.check_valid(case, sections)

    def test_primal_cells_kept_where_the_dual_fails(self):
        # Over a cube-shaped hole NETGEN's layers are mostly pyramids and thin tets; dualled, 3
        # cells stay failing at 70.8 deg with the pyramids kept, 28 with them dualled. The last
        # resort keeps the primal cells round the failing cells' points as they are (NETGEN's
        # own, valid), growing them once more where the first set does not do: none fails.
        vol, _ = netgen_layer_mesh("0.12", cube_hole=True)
        sections = t.netgen_vol_sections(vol)
        _, case, out = self.convert(vol, "cube_hole_0.12")
        m = re.search(r"last resort: the primal cells round (\d+) points kept as they are \((\d+)\)", out)
        self.assertIsNotNone(m, out[-2000:])
        self.assertRegex(out, r"kept cells \d+ \(prisms \d+, hexes 0, pyramids \d+, others %s\)" % m.group(2))
        self.assertRegex(out, r"points of failing cells kept as they are: [1-9]\d* cells failing before, 0 so")
        self.assertIn("0 cells still fail", out)
        self.check_valid(case, sections)

    def test_keep_none_is_the_full_dual(self):
        # -keep none: every cell dualled, one cell per primal point (the layers in the fluid's
        # region: NETGEN's one region per layer, each one prism thin, is not dualled well yet).
        vol, _ = netgen_layer_mesh("coarse", one_region=True)
        primal_case, case, out = self.convert(vol, "sphere_none", "-keep", "none")
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-3000:])
        self.assertNotIn("kept cells", out)
        self.assertIn("regions 1: fluid", out)
        primal, dual = t.PolyMeshData(primal_case), t.PolyMeshData(case)
        self.assertEqual(dual.nCells, len(primal.points) + extra_cells(out))
        volume = netgen_volume(t.netgen_vol_sections(vol))[0]
        self.assertLess(abs(dual.total_volume() / volume - 1), 1e-12)

    def test_neutral_format_keeps_the_prisms(self):
        # The neutral export has the prisms too (and the materials by number only).
        vol, neu = netgen_layer_mesh("coarse")
        sections = t.netgen_vol_sections(vol)
        prisms = sections["volume_np"].count(6)
        _, case, out = self.convert(neu, "sphere_neu")
        self.assertIn("input: NETGEN neutral", out)
        self.assertIn("kept cells %d (prisms %d, hexes 0, pyramids 0)" % (prisms, prisms), out)
        r = t.checkMesh(case)
        self.assertTrue(r["ok"], r["text"][-3000:])
        # 6 decimals in the neutral file: the volume agrees to about 1e-6.
        self.assertAlmostEqual(t.PolyMeshData(case).total_volume(), netgen_volume(sections)[0], delta=1e-5)


if __name__ == "__main__":
    t.main()
