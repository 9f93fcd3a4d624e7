# ctest-labels: sanitize
"""Issue 4: checkPolyMesh agrees with OpenFOAM's checkMesh -allGeometry -allTopology.

Tet meshes (Gmsh + gmshToFoam), duals from polyDual (binary, ASCII+gzip, dual of a dual) and
from OpenFOAM's polyDualMesh (with and without -concaveMultiCells), and meshes broken on
purpose by editing real ASCII polyMesh files: the same counts, non-orthogonality, skewness,
volume, verdict and number of failed checks as checkMesh, and the same offending ids as the
sets checkMesh writes."""
import json
import os
import shutil
import unittest

import numpy as np

import pdtest as t

CUBE = os.path.join(t.GEOMETRY, "cube.geo")

# Geometries of this test only, written into the work tree (cached_gmsh keys on the name).
L_SHAPE_GEO = """// L-shaped block: a re-entrant edge along z at (1, 1).
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.15 ];
Box(1) = {0, 0, 0, 2, 1, 1};
Box(2) = {0, 0, 0, 1, 2, 1};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Physical Surface("walls") = Surface{:};
Physical Volume("fluid") = Volume{:};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
"""
CYLINDER_GEO = """// Cylinder of radius 0.5, length 1: a curved wall.
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.1 ];
Cylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};
Physical Surface("wall") = {1};
Physical Surface("ends") = {2, 3};
Physical Volume("fluid") = {1};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
"""

# checkMesh's set name -> our check (its ids must be the same set).
SET_OF_CHECK = {
    "illegalCells": "illegalCells", "unusedPoints": "unusedPoints",
    "upperTriangularFace": "upperTriangular", "outOfRangeFaces": "faceVertices",
    "zipUpCells": "cellsZipUp", "edgeFaces": "faceFaces",
    "oneInternalFaceCells": "oneInternalFaceCells", "twoInternalFacesCells": "twoInternalFacesCells",
    "zeroAreaFaces": "faceAreas", "zeroVolumeCells": "cellVolumes", "nonOrthoFaces": "nonOrthogonality",
    "wrongOrientedFaces": "facePyramids", "skewFaces": "skewness", "lowQualityTetFaces": "faceTets",
    "shortEdges": "edgeLengths", "concaveFaces": "faceAngles", "warpedFaces": "faceFlatness",
    "underdeterminedCells": "cellDeterminant", "concaveCells": "concaveCells",
    "lowWeightFaces": "faceWeights", "lowVolRatioFaces": "volumeRatio",
}
# checkMesh writes open and high-aspect-ratio cells as two sets; we report them as one check.
CELL_OPENNESS_SETS = ("nonClosedCells", "highAspectRatioCells")


def geometry_file(name, text):
    d = os.path.join(t.WORK, "geometry-check")
    os.makedirs(d, exist_ok=True)
    path = os.path.join(d, name)
    if not os.path.exists(path) or t.run(["cat", path]).stdout != text:
        with open(path, "w") as f:
            f.write(text)
    return path


def read_set(case, name):
    """A set checkMesh wrote to constant/polyMesh/sets, as a sorted list, or None."""
    path = os.path.join(case, "constant", "polyMesh", "sets", name)
    if not os.path.exists(path):
        return None
    with open(path, "rb") as f:
        data = f.read()
    h, pos = t._header(data)
    ids, _ = t._read_list(data, pos, h["format"] == "binary", np.int32 if h["format"] == "binary" else np.int64, 1)
    return sorted(int(i) for i in ids)


# ------------------------------------------------------------ editing ASCII polyMesh files

def _write_list(path, cls, obj, rows, fmt_row):
    with open(path, "w") as f:
        f.write('FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       %s;\n'
                '    location    "constant/polyMesh";\n    object      %s;\n}\n\n%d\n(\n' % (cls, obj, len(rows)))
        for r in rows:
            f.write(fmt_row(r) + "\n")
        f.write(")\n")


def write_ascii_polymesh(case, points, faces, owner, neighbour, patches):
    """Writes constant/polyMesh of `case` (ASCII, plain), removing any other files there."""
    d = os.path.join(case, "constant", "polyMesh")
    if os.path.exists(d):
        shutil.rmtree(d)
    os.makedirs(d)
    _write_list(os.path.join(d, "points"), "vectorField", "points", list(points),
                lambda p: "(%.17g %.17g %.17g)" % tuple(p))
    _write_list(os.path.join(d, "faces"), "faceList", "faces", faces,
                lambda f: "%d(%s)" % (len(f), " ".join(str(int(v)) for v in f)))
    _write_list(os.path.join(d, "owner"), "labelList", "owner", list(owner), lambda c: str(int(c)))
    _write_list(os.path.join(d, "neighbour"), "labelList", "neighbour", list(neighbour), lambda c: str(int(c)))
    with open(os.path.join(d, "boundary"), "w") as f:
        f.write('FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       polyBoundaryMesh;\n'
                '    location    "constant/polyMesh";\n    object      boundary;\n}\n\n%d\n(\n' % len(patches))
        for name, typ, start, size in patches:
            f.write("    %s\n    {\n        type %s;\n        nFaces %d;\n        startFace %d;\n    }\n"
                    % (name, typ, size, start))
        f.write(")\n")
    t.ensure_system(case)


def load(case):
    m = t.PolyMeshData(case)
    faces = [list(m.face(f)) for f in range(m.nFaces)]
    return m, faces


class CheckPolyMeshAgreesWithCheckMesh(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("checkPolyMesh")
        cls.cases = {}
        cube = t.cached_gmsh("check_cube01.msh", CUBE, "-setnumber", "size", "0.1", "-format", "msh22")
        lshape = t.cached_gmsh("check_lshape.msh", geometry_file("lshape.geo", L_SHAPE_GEO), "-format", "msh22")
        cylinder = t.cached_gmsh("check_cylinder.msh", geometry_file("cylinder.geo", CYLINDER_GEO), "-format", "msh22")
        for name, msh in (("cube", cube), ("lshape", lshape), ("cylinder", cylinder)):
            tet = cls.case(name + "_tet")
            t.openfoam("gmshToFoam -case %s %s" % (tet, msh))
            for variant, flags in (("ofdual", ""), ("ofdualMulti", " -concaveMultiCells")):
                if variant == "ofdualMulti" and name != "lshape":
                    continue
                case = cls.case("%s_%s" % (name, variant))
                shutil.rmtree(case)
                shutil.copytree(tet, case)
                # In the case: polyDualMesh writes featureEdges.obj etc. into its working directory.
                t.openfoam("polyDualMesh -case %s 30 -overwrite%s" % (case, flags), cwd=case)
            t.polyDual(msh, "-case", cls.case(name + "_pd"))
        t.polyDual(cube, "-case", cls.case("cube_pd_ascii_gz"), "-format", "ascii", "-compress")
        t.polyDual(cls.cases["cube_pd"], "-case", cls.case("cube_pd_dual_of_dual"))
        t.polyDual(lshape, "-case", cls.case("lshape_pd_ascii"), "-format", "ascii")
        cls.broken = cls.make_broken_meshes()
        cls.reference, cls.ours = {}, {}
        for name, case in cls.cases.items():
            sets = os.path.join(case, "constant", "polyMesh", "sets")
            if os.path.exists(sets):
                shutil.rmtree(sets)
            cls.reference[name] = t.checkMesh(case, "-allGeometry", "-allTopology")
            jsonFile = os.path.join(cls.work, name + ".json")
            p = t.checkPolyMesh("-case", case, "-allGeometry", "-allTopology", "-json", jsonFile)
            with open(jsonFile) as f:
                cls.ours[name] = (p, json.load(f))

    @classmethod
    def case(cls, name):
        d = os.path.join(cls.work, name)
        os.makedirs(d, exist_ok=True)
        t.ensure_system(d)
        cls.cases[name] = d
        return d

    @classmethod
    def make_broken_meshes(cls):
        """Edits the ASCII cube tet mesh (gmshToFoam's output); returns what each edit broke."""
        m, faces = load(cls.cases["cube_tet"])
        nI = len(m.neighbour)
        broken = {}

        # A flipped internal face.
        f = nI // 2
        flipped = [list(x) for x in faces]
        flipped[f] = flipped[f][::-1]
        write_ascii_polymesh(cls.case("broken_flipped"), m.points, flipped, m.owner, m.neighbour, m.patches)
        broken["broken_flipped"] = f

        # A missing boundary face: the first face of the first patch; its cell opens.
        name, typ, start, size = m.patches[0]
        keep = [i for i in range(m.nFaces) if i != start]
        patches = [(name, typ, start, size - 1)] + [(n, ty, s - 1, z) for n, ty, s, z in m.patches[1:]]
        write_ascii_polymesh(cls.case("broken_missing_face"), m.points, [faces[i] for i in keep],
                             m.owner[keep], m.neighbour, patches)
        broken["broken_missing_face"] = int(m.owner[start])

        # A point no face uses (inside the domain, so the bounding box stays).
        points = np.vstack([m.points, [[0.5, 0.5, 0.5]]])
        write_ascii_polymesh(cls.case("broken_unused_point"), points, faces, m.owner, m.neighbour, m.patches)
        broken["broken_unused_point"] = len(m.points)

        # Internal faces out of order: the first two faces of the second owner cell swapped.
        # (cell 0 may own a single internal face; take the first cell owning two).
        owner = list(m.owner[:nI])
        i = next(k for k in range(nI - 1) if owner[k] == owner[k + 1] and m.neighbour[k] < m.neighbour[k + 1])
        order = list(range(m.nFaces))
        order[i], order[i + 1] = i + 1, i
        write_ascii_polymesh(cls.case("broken_unordered"), m.points, [faces[k] for k in order],
                             m.owner[order], m.neighbour[order[:nI]], m.patches)
        broken["broken_unordered"] = (i, i + 1)
        return broken

    # ---------------------------------------------------------------------------- agreement

    def test_at_least_ten_meshes_of_each_kind(self):
        names = list(self.cases)
        self.assertGreaterEqual(len(names), 10)
        for kind in ("_tet", "_pd", "_ofdual", "broken_"):
            self.assertTrue(any(kind in n for n in names), kind)

    def test_counts_figures_and_verdict_match_checkMesh(self):
        for name in self.cases:
            with self.subTest(mesh=name):
                ref = self.reference[name]
                p, ours = self.ours[name]
                self.assertFalse(ref["crashed"], ref["text"][-2000:])
                self.assertIn(p.returncode, (0, 1), p.stderr)
                mine = t.parse_checkMesh(p.stdout)
                for key in ("points", "faces", "internalFaces", "cells"):
                    self.assertEqual(mine[key], ref[key], key)
                    self.assertEqual(int(ours["mesh"][key]), ref[key], key)
                checks = ours["checks"]
                self.assertAlmostEqual(checks["nonOrthogonality"]["maxDegrees"], ref["maxNonOrth"], delta=1e-3)
                self.assertAlmostEqual(checks["nonOrthogonality"]["averageDegrees"], ref["avgNonOrth"], delta=1e-3)
                skew = checks["skewness"]["maxSkewness"]
                self.assertLessEqual(abs(skew - ref["maxSkewness"]), 1e-4 * ref["maxSkewness"])
                if ref["totalVolume"] is not None:  # checkMesh omits it when a volume fails
                    volume = checks["cellVolumes"]["totalVolume"]
                    self.assertLessEqual(abs(volume - ref["totalVolume"]), 1e-10 * abs(ref["totalVolume"]))
                self.assertEqual(mine["severeNonOrth"], ref["severeNonOrth"])
                self.assertEqual(mine["ok"], ref["ok"], ref["text"][-2500:] + "\n---\n" + p.stdout[-2500:])
                self.assertEqual(mine["failed"], ref["failed"])
                self.assertEqual(ours["failedChecks"], ref["failed"])
                self.assertEqual(p.returncode, 0 if ref["ok"] else 1)

    def test_offending_ids_match_checkMesh_sets(self):
        nCompared = 0
        for name, case in self.cases.items():
            checks = self.ours[name][1]["checks"]
            with self.subTest(mesh=name):
                for setName, check in SET_OF_CHECK.items():
                    theirs = read_set(case, setName)
                    if theirs is not None:
                        self.assertEqual(checks[check]["ids"], theirs, "%s vs %s" % (check, setName))
                        nCompared += 1
                    elif checks[check]["failed"] and checks[check]["counted"]:
                        self.fail("%s failed but checkMesh wrote no %s" % (check, setName))
                theirs = set()
                for setName in CELL_OPENNESS_SETS:
                    theirs |= set(read_set(case, setName) or [])
                self.assertEqual(checks["cellOpenness"]["ids"], sorted(theirs))
        self.assertGreater(nCompared, 20)

    # ------------------------------------------------------------------------ broken meshes

    def ids(self, name, check):
        return self.ours[name][1]["checks"][check]["ids"]

    def test_flipped_face(self):
        f = self.broken["broken_flipped"]
        self.assertEqual(self.ids("broken_flipped", "facePyramids"), [f])
        self.assertIn(f, self.ids("broken_flipped", "nonOrthogonality"))
        self.assertIn(" ***Error in face pyramids: 2 faces are incorrectly oriented.", self.ours["broken_flipped"][0].stdout)

    def test_missing_face(self):
        cell = self.broken["broken_missing_face"]
        self.assertEqual(self.ids("broken_missing_face", "cellOpenness"), [cell])
        self.assertEqual(self.ids("broken_missing_face", "cellsZipUp"), [cell])
        self.assertTrue(self.ours["broken_missing_face"][1]["checks"]["boundaryOpenness"]["failed"])

    def test_unused_point(self):
        self.assertEqual(self.ids("broken_unused_point", "unusedPoints"), [self.broken["broken_unused_point"]])
        self.assertEqual(self.ours["broken_unused_point"][1]["failedChecks"], self.reference["cube_tet"]["failed"] + 1)

    def test_faces_out_of_order(self):
        i, j = self.broken["broken_unordered"]
        ids = self.ids("broken_unordered", "upperTriangular")
        self.assertTrue(ids)
        self.assertTrue(set(ids) <= {i, j}, ids)
        self.assertIn("Faces not in upper triangular order", self.ours["broken_unordered"][0].stdout)

    def test_concave_cell_at_reentrant_corner(self):
        # The dual cell of the primal corner point (1, 1, 0) keeps that point (the boundary is
        # preserved) and wraps around the re-entrant edge: concave.
        case = self.cases["lshape_pd_ascii"]
        m, faces = load(case)
        corner = int(np.argmin(np.linalg.norm(m.points - [1.0, 1.0, 0.0], axis=1)))
        self.assertLess(np.linalg.norm(m.points[corner] - [1, 1, 0]), 1e-12)
        cells = {int(m.owner[f]) for f in range(m.nFaces) if corner in faces[f]}
        self.assertEqual(len(cells), 1)
        cell = cells.pop()
        self.assertIn(cell, self.ids("lshape_pd_ascii", "concaveCells"))
        self.assertIn(cell, read_set(case, "concaveCells"))
        # A convex cell far from the corner is not flagged: the test can fail.
        self.assertLess(len(self.ids("lshape_pd_ascii", "concaveCells")), m.nCells)

    # ---------------------------------------------------------------------- command line

    def test_exit_status_follows_the_default_checks(self):
        # Without -allGeometry the tet cube passes (its failure is the cell determinant).
        p = t.checkPolyMesh("-case", self.cases["cube_tet"])
        self.assertEqual(p.returncode, 0, p.stdout[-2000:])
        self.assertIn("\nMesh OK.\n", p.stdout)
        self.assertTrue(t.checkMesh(self.cases["cube_tet"])["ok"])
        p = t.checkPolyMesh("-case", self.cases["broken_flipped"])
        self.assertEqual(p.returncode, 1)
        self.assertIn("\nFailed ", p.stdout)
        self.assertEqual(t.checkPolyMesh("-nonsense").returncode, 2)
        self.assertEqual(t.checkPolyMesh("-case", os.path.join(self.work, "nowhere")).returncode, 1)

    def test_polyhedral_checks_and_histogram(self):
        ours = self.ours["cube_pd"][1]
        self.assertEqual(sum(ours["cellsByFaces"].values()), int(ours["mesh"]["cells"]))
        ref = self.reference["cube_pd"]["text"]
        block = ref[ref.index("faces   number of cells"):].split("\n\n")[0].splitlines()[1:]
        theirs = {int(a): int(b) for a, b in (line.split() for line in block)}
        self.assertEqual({int(k): v for k, v in ours["polyhedraByFaces"].items()}, theirs)
        # Duals of tets from Gmsh are star-shaped about their centres, with planar-enough faces.
        self.assertFalse(ours["checks"]["starShaped"]["failed"])
        self.assertGreater(ours["checks"]["orthogonalQuality"]["minQuality"], 0.1)
        # The flipped face makes both its cells fail the star test.
        m, _ = load(self.cases["broken_flipped"])
        f = self.broken["broken_flipped"]
        self.assertEqual(self.ids("broken_flipped", "starShaped"), sorted([int(m.owner[f]), int(m.neighbour[f])]))

    def test_write_sets_vtu_opens_in_vtk(self):
        import vtk
        from vtk.util import numpy_support
        case = self.cases["broken_flipped"]
        p = t.checkPolyMesh("-case", case, "-writeSets")
        self.assertEqual(p.returncode, 1)
        path = os.path.join(case, "postProcessing", "checkPolyMesh", "offendingCells.vtu")
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(path)
        reader.Update()
        grid = reader.GetOutput()
        ids = numpy_support.vtk_to_numpy(grid.GetCellData().GetArray("cellId"))
        m, _ = load(case)
        f = self.broken["broken_flipped"]
        self.assertEqual(sorted(ids), sorted([int(m.owner[f]), int(m.neighbour[f])]))
        self.assertEqual(grid.GetCellType(0), 42)  # VTK_POLYHEDRON
        self.assertIsNotNone(grid.GetCellData().GetArray("facePyramids"))


if __name__ == "__main__":
    t.main()
