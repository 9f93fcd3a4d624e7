"""Issue 17 in CI: valid duals of generated CAD parts never used to develop the repair, and an
honest exit status. The fixed slice of test/cad (sweep.slice_ids: 6 meshes per part class, size
levels 0-2, 54 meshes of Gmsh OpenCASCADE parts, made by test/cad/make_meshes.py and cached):
for each, polyDual with default options must exit 0 and give a dual on which OpenFOAM's
checkMesh prints `Mesh OK.`, with max non-orthogonality below 70 degrees and max skewness below
4 (checkMesh's own figures) and the primal's total volume to 1e-9 relative.

Exit status 3 (cells still failing after repair): a limit the repair cannot meet
(-maxNonOrthogonality 20 -noRelax on a coarse swept part whose raw dual reaches 25 degrees: the
topological repair alone cannot, where relaxation takes it to 18) must give 3, a warning
naming how many cells fail, and exactly those cells in
CASE/postProcessing/polyDual/failingCells.vtu, with the mesh written and valid.

The whole corpus with OpenFOAM's pipeline beside it is test/cad/sweep.py (test/cad/RESULTS.md).
CAD_ONLY=mesh_id,mesh_id narrows the run."""
import os
import re
import subprocess
import sys
import unittest
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CAD = os.path.join(os.path.dirname(HERE), "cad")
sys.path.insert(0, HERE)
sys.path.insert(0, CAD)
import pdtest as t  # noqa: E402,F401
import sweep  # noqa: E402

IDS = os.environ["CAD_ONLY"].split(",") if os.environ.get("CAD_ONLY") else sweep.slice_ids()
RECS = {}


def setUpModule():
    RECS.update(sweep.mesh_records(IDS, "validity-cases"))


class CadValidity(unittest.TestCase):
    def check(self, mesh_id):
        rec = RECS.get(mesh_id)
        if rec is None:
            self.fail("%s was not meshed: %s" % (mesh_id, RECS.get("_failed")))
        res = sweep.run_polydual(rec, locate=False)
        where = "%s (%d tets, case %s)" % (mesh_id, res["tets"], res["case"])
        self.assertEqual(res.get("exit"), 0, "%s: polyDual exit %s %s" % (where, res.get("exit"), res.get("stderr", "")[-300:]))
        self.assertEqual(res.get("verdict"), "Mesh OK", "%s: checkMesh %s (%s)" % (where, res.get("verdict"), "; ".join(res.get("failedChecks", []))))
        self.assertLess(res["maxNonOrth"], sweep.NONORTH_LIMIT, "%s: checkMesh's max non-orthogonality" % where)
        self.assertLess(res.get("maxSkewness") or 0, sweep.SKEW_LIMIT, "%s: checkMesh's max skewness" % where)
        self.assertIsNotNone(res.get("volumeError"), where)
        self.assertLess(res["volumeError"], sweep.VOLUME_TOL, "%s: volume error" % where)
        vtu = os.path.join(res["case"], "postProcessing", "polyDual", "failingCells.vtu")
        self.assertFalse(os.path.exists(vtu), "%s: failingCells.vtu written on success" % where)
        # The summary counts as repaired every point the region passes split into corner pieces
        # (it once said "repaired 0 cells (all cells within the quality limits)" beside them).
        for line in res.get("summaryLines", []):
            m = re.match(r"last resort: the cells of (\d+) points", line)
            if m:
                self.assertGreaterEqual(res.get("repaired", 0), int(m.group(1)), "%s: %s" % (where, res["summaryLines"]))


class ExitStatus(unittest.TestCase):
    MESH = "swept_6_s0"

    def test_a_limit_no_dual_meets_gives_exit_3_and_the_failing_cells(self):
        rec = sweep.mesh_records([self.MESH], "validity-cases")[self.MESH]
        case = sweep.fresh(os.path.join(sweep.CASES, self.MESH, "strict"))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", case, "-maxNonOrthogonality", "20",
                            "-noRelax"],
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 3, p.stdout[-500:] + p.stderr[-500:])
        m = re.search(r"warning: (\d+) cells still fail the quality limits after repair \(non-orthogonality 20 deg", p.stderr)
        self.assertIsNotNone(m, p.stderr)
        vtu = os.path.join(case, "postProcessing", "polyDual", "failingCells.vtu")
        with open(vtu) as f:
            cells = re.search(r'NumberOfCells="(\d+)"', f.read())
        self.assertIsNotNone(cells, vtu)
        self.assertEqual(int(cells.group(1)), int(m.group(1)))
        res = {}
        sweep.check_case(case, res, sweep.primal_volume(*sweep.read_msh22(rec["msh"]))[0])
        self.assertEqual(res.get("verdict"), "Mesh OK", res)
        self.assertGreater(res["maxNonOrth"], 20)


class RelaxationAlone(unittest.TestCase):
    """Where the topological repair leaves cells failing, the dual as it comes with its failing
    cells' points relaxed (within the boundary and the interfaces) is kept when it fails less:
    on sliced_9_s3 (four bodies cut by slicing surfaces, a coarse concave bore) the repair's
    corner pieces fail at up to 78 deg, relaxation alone mends every cell; on swept_6_s0 it meets
    -maxNonOrthogonality 20, which the repair alone cannot (ExitStatus). checkMesh judges, the
    volume stays the primal's, and the cells are those of the dual as it comes (-noRepair)."""

    def run_case(self, mesh_id, *options):
        rec = sweep.mesh_records([mesh_id], "validity-cases")[mesh_id]
        case = sweep.fresh(os.path.join(sweep.CASES, mesh_id, "relaxed"))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", case] + list(options),
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout[-800:] + p.stderr[-500:])
        self.assertRegex(p.stdout, r"repaired \d+ cells that failed the quality limits by relaxation alone")
        self.assertRegex(p.stdout, r"relaxed: [1-9]\d* dual points")
        self.last_stdout = p.stdout
        res = {}
        sweep.check_case(case, res, sweep.primal_volume(*sweep.read_msh22(rec["msh"]))[0])
        self.assertEqual(res.get("verdict"), "Mesh OK", res)
        self.assertLess(res["volumeError"], 1e-12)
        # The cells of the dual as it comes (one per point, per region at interface points).
        raw = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", case + "_raw", "-noRepair"],
                             capture_output=True, text=True, timeout=600)
        cells = re.compile(r"\n  cells (\d+)")
        self.assertEqual(int(cells.search(p.stdout).group(1)), int(cells.search(raw.stdout).group(1)))
        return res

    def test_sliced_part_whose_repair_fails(self):
        res = self.run_case("sliced_9_s3")
        # Its region 1's rounds go 13, 13, 65, ...: the repair stops at the third, where relaxation
        # alone, tried before the rounds go on, mends every cell.
        self.assertIn("the topological repair stopped at a round that left more cells failing",
                      self.last_stdout)
        self.assertLess(res["maxNonOrth"], sweep.NONORTH_LIMIT)
        self.assertLess(res["maxSkewness"], sweep.SKEW_LIMIT)

    def test_a_stricter_limit_than_the_repair_meets(self):
        res = self.run_case(ExitStatus.MESH, "-maxNonOrthogonality", "20")
        self.assertLess(res["maxNonOrth"], 20)

    def test_sliced_part_split_into_regions(self):
        """With -regions split each region's mesh takes the relaxation's moves of the joined
        mesh, interface points within the interface too (followFinishedMesh): every region
        passes checkMesh, and each region's points are the joined dual's (the same run with
        -regions zones). On their own, with their interface points held, piece1's cells stayed
        at 131 deg (Failed 2 mesh checks) while the summary said 0 cells still fail. Without
        the quality stage (-qualityTarget 0), whose pass on the surfaces' points the split
        takes back where the regions' figures come out worse, so that there the two runs
        differ."""
        mesh_id = "sliced_9_s3"
        rec = sweep.mesh_records([mesh_id], "validity-cases")[mesh_id]
        case = sweep.fresh(os.path.join(sweep.CASES, mesh_id, "relaxed_split"))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", case,
                            "-regions", "split", "-qualityTarget", "0"], capture_output=True,
                           text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout[-800:] + p.stderr[-500:])
        self.assertRegex(p.stdout, r"relaxed: [1-9]\d* dual points")
        joined_case = sweep.fresh(os.path.join(sweep.CASES, mesh_id, "relaxed_zones"))
        subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", joined_case,
                        "-qualityTarget", "0"], capture_output=True, text=True, timeout=600,
                       check=True)
        joined = {tuple(x) for x in np.round(t.PolyMeshData(joined_case).points, 12)}
        regions = sorted(r for r in os.listdir(os.path.join(case, "constant"))
                         if os.path.isdir(os.path.join(case, "constant", r, "polyMesh")))
        self.assertEqual(len(regions), 4, regions)
        for r in regions:
            c = t.checkMesh(case, "-region", r)
            self.assertTrue(c["ok"], "region %s: %s" % (r, c["text"][-1500:]))
            self.assertLess(c["maxNonOrth"], sweep.NONORTH_LIMIT, r)
            points = np.round(t.PolyMeshData(case, r).points, 12)
            self.assertTrue(all(tuple(x) in joined for x in points), r)


def check_seed19_mesh(case, mesh_id):
    """Meshes `mesh_id` of the fresh draw of base seed 19 and checks, in the unittest `case`,
    polyDual's dual of it by the corpus's four criteria and exit 0; returns sweep's results."""
    rec = sweep.mesh_records([mesh_id], "validity-cases-seed19", seed=19).get(mesh_id)
    case.assertIsNotNone(rec, "seed 19's %s was not meshed" % mesh_id)
    res = sweep.run_polydual(rec, locate=False)
    case.assertEqual(res.get("exit"), 0, res.get("stderr", "")[-300:])
    case.assertEqual(res.get("verdict"), "Mesh OK", res.get("failedChecks"))
    case.assertLess(res["maxNonOrth"], sweep.NONORTH_LIMIT)
    case.assertLess(res.get("maxSkewness") or 0, sweep.SKEW_LIMIT)
    case.assertLess(res["volumeError"], sweep.VOLUME_TOL)
    return res


class SearchFallback(unittest.TestCase):
    """The repair's relaxation takes, at each step of a point's search, the first direction that
    lowers the score; where that leaves cells failing, the search that takes the best direction
    runs from the same points. On swept_8_s0 of a fresh draw of the generator (base seed 19, never
    used to develop the repair) the first alone leaves 2 cells inverted (157 deg); with the
    fallback checkMesh finds the mesh OK."""

    def test_fresh_draw_swept_part(self):
        check_seed19_mesh(self, "swept_8_s0")


class RepairToTheEnd(unittest.TestCase):
    """The repair's rounds end by themselves (from the third on every failing cell that is not a
    corner piece becomes corner pieces, which stay); the round bound is for safety only. On
    swept_8_s3 of the fresh draw of base seed 19 the front of corner splits grows for 12 rounds
    and then stops at cells that relaxation mends; cut off at 10 rounds (the bound before) it
    left 2 cells failing at 94 deg, exit 3."""

    def test_fresh_draw_swept_part_needs_more_than_ten_rounds(self):
        res = check_seed19_mesh(self, "swept_8_s3")
        self.assertGreater(res.get("repairRounds", 0), 10, res.get("summaryLines"))


class QualityStage(unittest.TestCase):
    """The quality stage (-qualityTarget 60: the default's first pass) moves the dual points inside
    the volume of the cells with a face above the target: on fragments_5_s0 (bodies sharing
    faces), whose valid dual peaks at 69.9 deg without it, checkMesh then finds no face above 60, still Mesh OK with
    the volume exact; the topology is that of the run without the stage (-qualityTarget 0: the
    same faces, point for point, and patches), which peaks above 65, so the figure is the
    stage's doing."""

    def run_case(self, mesh_id, name, *options, seed=None):
        rec = (sweep.mesh_records([mesh_id], "validity-cases")[mesh_id] if seed is None else
               sweep.mesh_records([mesh_id], "validity-cases-seed%d" % seed, seed=seed)[mesh_id])
        case = sweep.fresh(os.path.join(sweep.CASES, mesh_id, name))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", case] + list(options),
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout[-800:] + p.stderr[-500:])
        res = {}
        sweep.check_case(case, res, sweep.primal_volume(*sweep.read_msh22(rec["msh"]))[0])
        self.assertEqual(res.get("verdict"), "Mesh OK", res)
        self.assertLess(res["volumeError"], 1e-12)
        return p.stdout, res, t.PolyMeshData(case)

    def test_fragments_below_the_target(self):
        out, res, mesh = self.run_case("fragments_5_s0", "quality", "-qualityTarget", "60")
        off, off_res, off_mesh = self.run_case("fragments_5_s0", "quality_off", "-qualityTarget", "0")
        self.assertGreater(off_res["maxNonOrth"], 65)
        self.assertLessEqual(res["maxNonOrth"], 60.01)
        self.assertLess(res["maxSkewness"], sweep.SKEW_LIMIT)
        m = re.search(r"quality: (\d+) dual points moved toward non-orthogonality 60 deg: max "
                      r"non-orthogonality ([\d.]+) -> ([\d.]+) deg", out)
        self.assertIsNotNone(m, out)
        self.assertAlmostEqual(float(m.group(2)), off_res["maxNonOrth"], delta=0.05)
        self.assertNotIn("quality:", off)
        self.assert_same_topology(mesh, off_mesh)

    def test_lower_target_never_worse_than_60(self):
        """Below 60 the stage moves the points toward 60 first, then toward the target, so the
        worst face ends no higher than at a target of 60. On fillet_chamfer_2_s0 of a fresh draw
        (base seed 23), whose dual peaks at 67.45 deg before the stage, a target of 60 leaves
        58.98 deg; aimed at 40 from the start the search left 64.05 (it traded the faces above 40
        among themselves and the worst stayed)."""
        mesh_id = "fillet_chamfer_2_s0"
        out, res, _ = self.run_case(mesh_id, "target60", "-qualityTarget", "60", seed=23)
        for target in ("40", "35"):
            low_out, low, _ = self.run_case(mesh_id, "target" + target, "-qualityTarget", target,
                                            seed=23)
            self.assertLessEqual(low["maxNonOrth"], res["maxNonOrth"] + 1e-6, target)
            m = re.search(r"quality: \d+ dual points moved toward non-orthogonality %s deg: max "
                          r"non-orthogonality ([\d.]+) -> ([\d.]+) deg" % target, low_out)
            self.assertIsNotNone(m, low_out)
            self.assertGreater(float(m.group(1)), 65)
            self.assertAlmostEqual(float(m.group(2)), low["maxNonOrth"], delta=0.006)

    def test_surface_points_where_the_inside_is_not_enough(self):
        """Where the points inside the volume leave a face above the target, the boundary's move
        too, within the plane of their faces or along their feature line. On fillet_chamfer_2_s1
        of a fresh draw (base seed 23) at -qualityTarget 40 the points inside alone leave 44.89
        deg (by 50 deg on the way; aimed at 40 straight from 60 they left 54.24); with 13
        boundary points moved checkMesh finds 41.35 (38.98 so). The mesh is still OK with the
        volume exact, and the boundary still the primal's: every point of a dual boundary face
        lies in a primal boundary triangle, and the two boundaries have the same area. Unbounded
        (-qualityShrink 1): at the default 5 % the moves that would mend the faces shorten the
        boundary cells, and the stage stops at 52.7 deg (the points inside: 58.4)."""
        mesh_id = "fillet_chamfer_2_s1"
        out, res, mesh = self.run_case(mesh_id, "surface40", "-qualityTarget", "40",
                                       "-qualityShrink", "1", seed=23)
        m = re.search(r"\n    (\d+) of them on the boundary or an interface, within it: the "
                      r"points inside alone left ([\d.]+) deg", out)
        self.assertIsNotNone(m, out)
        self.assertGreater(int(m.group(1)), 0)
        inside_only = float(m.group(2))
        self.assertGreater(inside_only, 40)
        self.assertLess(res["maxNonOrth"], inside_only - 3)
        rec = sweep.mesh_records([mesh_id], "validity-cases-seed23", seed=23)[mesh_id]
        tags, xyz, tets = sweep.read_msh22(rec["msh"])
        index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
        index[tags] = np.arange(len(tags))
        faces = np.sort(index[tets][:, [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]].reshape(-1, 3), axis=1)
        unique, counts = np.unique(faces, axis=0, return_counts=True)
        tri = xyz[unique[counts == 1]]  # (nBoundaryTriangles, 3 corners, 3)
        nI = len(mesh.neighbour)
        points = mesh.points[np.unique(mesh.values[mesh.offsets[nI]:])]
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
        n = np.cross(b - a, c - a)
        scale = np.abs(xyz).max()
        nn = np.einsum("ij,ij->i", n, n)
        for chunk in np.array_split(points, max(1, len(points) // 256)):
            # each point's distance to every triangle's plane and its barycentric coordinates
            x = chunk[:, None, :]
            d = np.einsum("pij,ij->pi", x - a, n) / np.sqrt(nn)
            u = np.einsum("pij,ij->pi", np.cross(c - b, x - b), n)
            v = np.einsum("pij,ij->pi", np.cross(a - c, x - c), n)
            w = np.einsum("pij,ij->pi", np.cross(b - a, x - a), n)
            inside = (np.abs(d) < 1e-9 * scale) & (np.minimum(np.minimum(u, v), w) > -1e-9 * nn)
            self.assertTrue(inside.any(axis=1).all(), "dual boundary points in no primal triangle: %s"
                            % chunk[~inside.any(axis=1)][:3])
        S, _ = mesh.face_geometry()
        self.assertAlmostEqual(np.linalg.norm(S[nI:], axis=1).sum() / (0.5 * np.linalg.norm(n, axis=1).sum()), 1, delta=1e-12)

    def test_summary_where_60_is_out_of_reach(self):
        """sliced_9_s3, which the stage cannot take to 60: below 60 its pass to 60 moves the
        surfaces' points too, and the summary's figure for the points inside alone is the worst
        face they left before that pass (68.60 deg), not 0 (the pass once set it only for the
        target's own surface pass, which does not run there)."""
        out, res, _ = self.run_case("sliced_9_s3", "quality_out_of_reach")
        m = re.search(r"\n    (\d+) of them on the boundary or an interface, within it: the "
                      r"points inside alone left ([\d.]+) deg", out)
        self.assertIsNotNone(m, out)
        self.assertGreater(int(m.group(1)), 0)
        self.assertGreater(float(m.group(2)), 60)
        self.assertGreaterEqual(float(m.group(2)), res["maxNonOrth"] - 0.006)

    def test_missed_target_names_the_crease(self):
        """Where the stage stops short of the target, the summary names the worst face and, on
        a crease of an interface, the least its angle can be. fragments_4_s3 (a block with a
        sphere through its corner, three bodies) at -qualityTarget 35: the block's corner lies
        inside the sphere, where three interface planes meet at right angles, and the two pieces
        of the corner point's dual cell (inside the block and outside it) share a face on each
        plane. The line between their centres cannot be within acos(1/sqrt 3) = 54.74 deg of
        all three normals; checkMesh's worst face is that one, as the summary says. With
        -regions split the interfaces are patches, and no crease is named."""
        out, res, mesh = self.run_case("fragments_4_s3", "quality_missed", "-qualityTarget", "35")
        m = re.search(r"quality target 35 deg not reached: worst face (\d+) \(([\d.]+) deg\) at "
                      r"\(([-\d.e]+) ([-\d.e]+) ([-\d.e]+)\)\n    one of (\d+) faces between cells "
                      r"(\d+) and (\d+), on a crease .* at least ([\d.]+) deg", out)
        self.assertIsNotNone(m, out)
        face, degrees = int(m.group(1)), float(m.group(2))
        self.assertAlmostEqual(degrees, res["maxNonOrth"], delta=0.006)
        bound = np.degrees(np.arccos(1 / np.sqrt(3)))
        self.assertAlmostEqual(float(m.group(9)), bound, delta=0.006)
        # The written mesh: three faces between the face's cells, at right angles to each other,
        # and the corner of the block, where the face lies.
        a, b = int(m.group(7)), int(m.group(8))
        self.assertEqual((mesh.owner[face], mesh.neighbour[face]), (a, b))
        shared = np.flatnonzero((mesh.owner[:len(mesh.neighbour)] == a) & (mesh.neighbour == b))
        self.assertEqual(len(shared), int(m.group(6)))
        self.assertEqual(len(shared), 3)
        S, C = mesh.face_geometry()
        n = S[shared] / np.linalg.norm(S[shared], axis=1)[:, None]
        self.assertLess(np.abs(n @ n.T - np.eye(3)).max(), 0.02)
        self.assertLess(np.linalg.norm(C[face] - [float(m.group(i)) for i in (3, 4, 5)]), 1e-5)
        rec = sweep.mesh_records(["fragments_4_s3"], "validity-cases")["fragments_4_s3"]
        split = sweep.fresh(os.path.join(sweep.CASES, "fragments_4_s3", "quality_missed_split"))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", split,
                            "-qualityTarget", "35", "-regions", "split"],
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr[-500:])
        self.assertRegex(p.stdout, r"quality target 35 deg not reached: worst face \d+ of region ")
        self.assertNotIn("on a crease", p.stdout)

    def assert_same_topology(self, mesh, other):
        """The same cells, faces (point for point), points and patches: only points moved."""
        self.assertEqual((mesh.nCells, mesh.nFaces, len(mesh.points)),
                         (other.nCells, other.nFaces, len(other.points)))
        self.assertEqual(mesh.patches, other.patches)
        self.assertTrue(np.array_equal(mesh.values, other.values))

    @staticmethod
    def flatness(mesh):
        """(nFaces) |area| over the sum of the areas of the face's triangles round its centre
        (OpenFOAM's centre and area): 1 flat, near 0 folded into a bow-tie."""
        S, C = mesh.face_geometry()
        sizes = np.diff(mesh.offsets)
        fid = np.repeat(np.arange(mesh.nFaces), sizes)
        local = np.arange(len(mesh.values)) - np.repeat(mesh.offsets[:-1], sizes)
        nxt = np.where(local + 1 < np.repeat(sizes, sizes), np.arange(len(mesh.values)) + 1,
                       np.repeat(mesh.offsets[:-1], sizes))
        a, b = mesh.points[mesh.values], mesh.points[mesh.values[nxt]]
        sum_of_areas = np.zeros(mesh.nFaces)
        np.add.at(sum_of_areas, fid, 0.5 * np.linalg.norm(np.cross(a - C[fid], b - C[fid]), axis=1))
        return np.linalg.norm(S, axis=1) / sum_of_areas

    def test_no_face_folded(self):
        """The stage's moves keep every face at least as flat as it was or as 0.8, checkMesh
        -allGeometry's bound for warped faces: without that rule fragments_4_s0's flattest face
        went from 0.68 to 0.0006, a bow-tie, and fragments_5_s0's from 0.28 to 0.0005."""
        for mesh_id in ("fragments_4_s0", "fragments_5_s0"):
            out, res, mesh = self.run_case(mesh_id, "quality")
            off, off_res, off_mesh = self.run_case(mesh_id, "quality_off", "-qualityTarget", "0")
            self.assertRegex(out, r"quality: [1-9]\d* dual points moved")
            self.assertTrue(np.array_equal(mesh.values, off_mesh.values))
            after, before = self.flatness(mesh), self.flatness(off_mesh)
            worse = np.flatnonzero(after < np.minimum(before, 0.8) - 1e-6)
            self.assertEqual(len(worse), 0, "%s: faces %s flatness %s, before %s" % (
                mesh_id, worse[:5], after[worse[:5]], before[worse[:5]]))

    def test_orthogonalisation_lowers_the_average(self):
        """-orthogonalSweeps 1 moves every dual point that may move toward orthogonal faces: on
        fragments_5_s0 (bodies sharing faces, so interfaces too) checkMesh's average
        non-orthogonality falls by more than 15 % (11.6 -> 8.8 deg), its maximum is within a
        degree of the one without it (the target's passes then start from other points: 58.94
        against 58.90 deg since the rung at 65), the mesh is still OK with the volume exact and
        the same topology, the summary states the average before and after as checkMesh finds
        them, and the output is the same on one thread as on two. At a target of 60, where no
        bound on the cells' lengths holds the target pass (at the default's 40 the bounded pass
        ended 0.8 deg higher after the orthogonalisation than without it, 54.7 against 53.9)."""
        mesh_id = "fragments_5_s0"
        out, res, mesh = self.run_case(mesh_id, "orthogonal", "-orthogonalSweeps", "1",
                                       "-qualityTarget", "60")
        default, default_res, default_mesh = self.run_case(mesh_id, "quality60", "-qualityTarget",
                                                           "60")
        self.assertLess(res["avgNonOrth"], 0.85 * default_res["avgNonOrth"])
        self.assertLessEqual(res["maxNonOrth"], default_res["maxNonOrth"] + 1)
        self.assertLess(res["maxSkewness"], sweep.SKEW_LIMIT)
        m = re.search(r"orthogonalised: ([1-9]\d*) dual points moved in 1 sweep: average "
                      r"non-orthogonality ([\d.]+) -> ([\d.]+) deg", out)
        self.assertIsNotNone(m, out)
        self.assertAlmostEqual(float(m.group(3)), res["avgNonOrth"], delta=0.01)
        self.assertNotIn("orthogonalised:", default)
        self.assert_same_topology(mesh, default_mesh)
        rec = sweep.mesh_records([mesh_id], "validity-cases")[mesh_id]
        one = sweep.fresh(os.path.join(sweep.CASES, mesh_id, "orthogonal_1thread"))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", one,
                            "-orthogonalSweeps", "1", "-qualityTarget", "60"], capture_output=True,
                           text=True, timeout=600, env=dict(os.environ, OMP_NUM_THREADS="1"))
        self.assertEqual(p.returncode, 0, p.stderr[-500:])
        two = os.path.join(sweep.CASES, mesh_id, "orthogonal")
        for name in ("points", "faces", "owner", "neighbour", "boundary"):
            with open(os.path.join(one, "constant", "polyMesh", name), "rb") as a, \
                    open(os.path.join(two, "constant", "polyMesh", name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)


class QualityStageSplitRegions(unittest.TestCase):
    """With -regions split the regions' own meshes are written, so the quality stage moves
    their points and the summary gives their figures. On fragments_2_s0 (three bodies sharing
    faces) at -qualityTarget 35, checkMesh finds every region's maximum at or below 35 deg (the
    stage once moved only the merged mesh, which is not written: the regions stayed at up to
    37.8 deg while the summary said 34.3), and the summary's maximum non-orthogonality and
    skewness are the worst checkMesh finds over the regions; with -orthogonalSweeps 1 every
    region's average falls and the summary's average is checkMesh's over all the regions'
    internal faces (the arc cosine of their mean cosine)."""

    MESH = "fragments_2_s0"

    def run_split(self, name, *options):
        rec = sweep.mesh_records([self.MESH], "validity-cases")[self.MESH]
        case = sweep.fresh(os.path.join(sweep.CASES, self.MESH, name))
        p = subprocess.run([os.path.join(t.BIN, "polyDual"), rec["msh"], "-case", case,
                            "-regions", "split"] + list(options),
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout[-800:] + p.stderr[-500:])
        regions = sorted(r for r in os.listdir(os.path.join(case, "constant"))
                         if os.path.isdir(os.path.join(case, "constant", r, "polyMesh")))
        self.assertEqual(len(regions), 3, regions)
        checks = {r: t.checkMesh(case, "-region", r) for r in regions}
        for r, c in checks.items():
            self.assertTrue(c["ok"], "%s region %s: %s" % (name, r, c["text"][-800:]))
        return p.stdout, checks

    @staticmethod
    def summary_figure(pattern, out):
        m = re.search(pattern, out)
        return float(m.group(1)) if m else None

    def test_target_moves_the_written_regions(self):
        off_out, off = self.run_split("split_off", "-qualityTarget", "0")
        out, on = self.run_split("split_target", "-qualityTarget", "35")
        self.assertGreater(max(c["maxNonOrth"] for c in off.values()), 35.5)
        for r, c in on.items():
            self.assertLessEqual(c["maxNonOrth"], 35.01, r)
        for checks, text in ((off, off_out), (on, out)):
            self.assertAlmostEqual(
                self.summary_figure(r"\n  max non-orthogonality ([\d.]+) deg", text),
                max(c["maxNonOrth"] for c in checks.values()), delta=0.006)
            self.assertAlmostEqual(
                self.summary_figure(r"max skewness ([\d.]+)\n", text),
                max(c["maxSkewness"] for c in checks.values()), delta=0.0006)

    def test_orthogonalisation_of_the_written_regions(self):
        _, default = self.run_split("split_default")
        out, on = self.run_split("split_orthogonal", "-orthogonalSweeps", "1")
        for r in on:
            self.assertLess(on[r]["avgNonOrth"], default[r]["avgNonOrth"], r)
        faces = np.array([on[r]["internalFaces"] for r in sorted(on)], dtype=float)
        averages = np.radians([on[r]["avgNonOrth"] for r in sorted(on)])
        combined = np.degrees(np.arccos((faces * np.cos(averages)).sum() / faces.sum()))
        after = self.summary_figure(r"orthogonalised: \d+ dual points moved in 1 sweep: average "
                                    r"non-orthogonality [\d.]+ -> ([\d.]+) deg", out)
        self.assertIsNotNone(after, out)
        self.assertAlmostEqual(after, combined, delta=0.006)


sweep.add_mesh_tests(CadValidity, IDS)


if __name__ == "__main__":
    warnings.simplefilter("ignore", ResourceWarning)  # pdtest's reader leaves files to the GC
    unittest.main(verbosity=2)
