"""Issue 23: polyDual -decompose N writes the processor directories mpirun runs on.
Judged by OpenFOAM itself and by an independent reading of the files:
- mpirun -np N checkMesh -parallel says Mesh OK. for N = 2, 3, 4 on the Gmsh cube and on a
  part with two regions (cellZones, an interface faceZone), with METIS and with -method morton;
  the processors' cells partition the serial mesh's (cellProcAddressing), every processor face
  maps to its serial face (faceProcAddressing, pointProcAddressing, sign = reversed), the two
  sides of every processor patch coincide face by face (areas opposite, centres equal, to
  1e-12) and the zones add up to the serial ones;
- decomposePar, reading back the partition polyDual wrote (decomposeParDict: method manual),
  makes exactly the same processor directories;
- reconstructPar reassembles a cell field computed in parallel, and reconstructParMesh
  -constant rebuilds (from a -noSerial case, ASCII and gzip) a mesh with the serial counts,
  volume and patch sizes;
- simpleFoam on the cube tutorial's case, mpirun -np 2, reaches the serial run's iteration
  count to within one iteration;
- the processor directories are the same bytes for OMP_NUM_THREADS=1 and 2; a user's
  decomposeParDict gives N and is kept, a disagreeing one is refused; a smaller decomposition
  replaces every processor directory of a larger one;
- -regions split writes processor<p>/constant/<region>/polyMesh that checkMesh -parallel
  -region <region> passes for each region."""
import filecmp
import os
import re
import shutil
import unittest

import numpy as np

import pdtest as t

CUBE_GEO = os.path.join(t.ROOT, "tutorials", "cube", "cube.geo")
MPIRUN = "mpirun --allow-run-as-root --oversubscribe -np %d"


def cube_mesh(size=0.1):
    return t.cached_gmsh("decompose_cube_%g.msh" % size, CUBE_GEO, "-setnumber", "size", size)


def zones_mesh():
    return t.cached_gmsh("decompose_sphere_material_0.1.msh", os.path.join(t.GEOMETRY, "sphere_material.geo"),
                         "-setnumber", "size", 0.1)


def read_labels(path):
    data = t._open(path)
    h, pos = t._header(data)
    return t._read_list(data, pos, h["format"] == "binary", np.int32, 1)[0].astype(np.int64)


def processor_dirs(case):
    names = [d for d in os.listdir(case) if re.fullmatch(r"processor\d+", d)]
    return [os.path.join(case, "processor%d" % p) for p in range(len(names))]


def addressing(proc, name, region=""):
    return read_labels(os.path.join(proc, "constant", region, "polyMesh", name))


def boundary_entries(proc, region=""):
    """[(name, {key: value})] of a boundary file."""
    text = t._open(os.path.join(proc, "constant", region, "polyMesh", "boundary")).decode()
    text = text[t._header(text.encode())[1]:]
    return [(name, dict((k, v.strip()) for k, v in re.findall(r"(\w+)\s+([^;]+);", body)))
            for name, body in re.findall(r"(\w+)\s*\{([^}]*)\}", text)]


def mpirun(n, command, case):
    t.ensure_system(case)
    p = t.openfoam("%s %s -parallel -case %s" % (MPIRUN % n, command, case), check=False)
    return p.stdout + p.stderr


class Decompose(unittest.TestCase):
    def decompose(self, msh, name, n, *flags):
        case = t.workdir("decompose/%s" % name)
        out = t.polyDual(msh, "-case", case, "-decompose", n, *flags).stdout
        return case, out

    def check_against_serial(self, case, n, region=""):
        """The processors against the serial mesh, by their addressing; returns the serial mesh."""
        serial = t.PolyMeshData(case, region)
        procs = processor_dirs(case)
        self.assertEqual(len(procs), n)
        S, C = serial.face_geometry()
        cells, faces_seen = [], np.zeros(serial.nFaces, dtype=np.int64)
        by_patch = {}
        for p, proc in enumerate(procs):
            mesh = t.PolyMeshData(proc, region)
            cell_addr = addressing(proc, "cellProcAddressing", region)
            face_addr = addressing(proc, "faceProcAddressing", region)
            point_addr = addressing(proc, "pointProcAddressing", region)
            patch_addr = addressing(proc, "boundaryProcAddressing", region)
            self.assertEqual(mesh.nCells, len(cell_addr))
            self.assertEqual(mesh.nFaces, len(face_addr))
            self.assertEqual(len(mesh.points), len(point_addr))
            cells.append(cell_addr)
            np.testing.assert_array_equal(mesh.points, serial.points[point_addr])
            # Every face is its serial face, reversed (same first point) where the sign says so.
            for f in range(mesh.nFaces):
                g = abs(face_addr[f]) - 1
                mine, theirs = point_addr[mesh.face(f)], serial.face(g)
                if face_addr[f] < 0:
                    theirs = np.concatenate([theirs[:1], theirs[:0:-1]])
                np.testing.assert_array_equal(mine, theirs)
                faces_seen[g] += 1
            np.testing.assert_array_equal(cell_addr[mesh.owner], np.where(
                face_addr > 0, serial.owner[np.abs(face_addr) - 1],
                serial.neighbour[np.minimum(np.abs(face_addr) - 1, len(serial.neighbour) - 1)]))
            entries = boundary_entries(proc, region)
            for (name, kv), (_, ptype, start, size), whole in zip(entries, mesh.patches, patch_addr):
                if ptype == "processor":
                    self.assertEqual(whole, -1)
                    me, nb = int(kv["myProcNo"]), int(kv["neighbProcNo"])
                    self.assertEqual((me, name), (p, "procBoundary%dto%d" % (p, nb)))
                    self.assertIn("processor", kv["inGroups"])
                    Sp, Cp = mesh.face_geometry()
                    by_patch[(me, nb)] = (Sp[start:start + size], Cp[start:start + size],
                                          face_addr[start:start + size])
                else:
                    self.assertEqual(name, serial.patches[whole][0])
        cells = np.concatenate(cells)
        self.assertEqual(len(cells), serial.nCells)  # the cell counts add up
        np.testing.assert_array_equal(np.sort(cells), np.arange(serial.nCells))
        nI = len(serial.neighbour)
        np.testing.assert_array_equal(faces_seen[nI:], 1)  # boundary faces on one processor
        self.assertTrue(np.all((faces_seen[:nI] == 1) | (faces_seen[:nI] == 2)))
        # The two sides of each processor patch: the same faces in the same order, one side
        # reversed, areas opposite and centres equal.
        self.assertGreater(len(by_patch), 0)
        for (a, b), (Sa, Ca, fa) in by_patch.items():
            Sb, Cb, fb = by_patch[(b, a)]
            np.testing.assert_array_equal(np.abs(fa), np.abs(fb))
            np.testing.assert_array_equal(np.sign(fa), -np.sign(fb))
            np.testing.assert_allclose(Sa, -Sb, rtol=0, atol=1e-12)
            np.testing.assert_allclose(Ca, Cb, rtol=0, atol=1e-12)
            np.testing.assert_allclose(Sa, S[np.abs(fa) - 1] * np.sign(fa)[:, None], rtol=0, atol=1e-12)
            np.testing.assert_allclose(Ca, C[np.abs(fa) - 1], rtol=0, atol=1e-12)
        self.assertEqual(sum(len(v[2]) for v in by_patch.values()), 2 * int(np.sum(faces_seen[:nI] == 2)))
        return serial

    def check_zones(self, case, n):
        whole = {k: t.read_zones(os.path.join(case, "constant", "polyMesh"), k) for k in ("cellZones", "faceZones")}
        self.assertGreater(len(whole["cellZones"]), 1)
        self.assertGreater(len(whole["faceZones"]), 0)
        for kind, zones in whole.items():
            for name, (labels, flips) in zones.items():
                got = {}
                for proc in processor_dirs(case):
                    local, local_flips = t.read_zones(os.path.join(proc, "constant", "polyMesh"), kind)[name]
                    addr = addressing(proc, "cellProcAddressing" if kind == "cellZones" else "faceProcAddressing")
                    for i, l in enumerate(local):
                        g = int(addr[l])
                        if kind == "cellZones":
                            got[g] = got.get(g, 0) + 1
                        else:
                            # A reversed face carries the opposite flip.
                            got.setdefault(abs(g) - 1, set()).add(bool(local_flips[i]) != (g < 0))
                if kind == "cellZones":
                    self.assertEqual(sorted(got), sorted(labels.tolist()), name)
                    self.assertTrue(all(v == 1 for v in got.values()))
                else:
                    self.assertEqual(sorted(got), sorted(labels.tolist()), name)
                    expected = dict(zip(labels.tolist(), flips.astype(bool).tolist()))
                    self.assertTrue(all(v == {expected[f]} for f, v in got.items()), name)

    def test_checkMesh_parallel(self):
        for mesh_name, msh in (("cube", cube_mesh()), ("zones", zones_mesh())):
            for n, method in ((2, "metis"), (3, "metis"), (4, "metis"), (3, "morton")):
                with self.subTest(mesh=mesh_name, n=n, method=method):
                    case, out = self.decompose(msh, "%s_%d_%s" % (mesh_name, n, method), n, "-method", method)
                    self.assertIn("into %d processors (%s)" % (n, method), out)
                    serial = self.check_against_serial(case, n)
                    if mesh_name == "zones":
                        self.check_zones(case, n)
                    report = mpirun(n, "checkMesh", case)
                    self.assertIn("\nMesh OK.", report, report[-3000:])
                    self.assertEqual(t.parse_checkMesh(report)["cells"], serial.nCells)

    def test_same_as_decomposePar(self):
        case, _ = self.decompose(zones_mesh(), "vs_decomposePar", 3)
        ref = t.workdir("decompose/vs_decomposePar_ref")
        for d in ("constant", "system"):
            shutil.copytree(os.path.join(case, d), os.path.join(ref, d))
        shutil.rmtree(os.path.join(ref, "constant", "polyMesh"))  # rebuilt from the binary mesh
        shutil.copytree(os.path.join(case, "constant", "polyMesh"), os.path.join(ref, "constant", "polyMesh"))
        # decomposePar writes ASCII with 17 digits: the doubles it read, exactly.
        for entry, value in (("writeFormat", "ascii"), ("writePrecision", "17")):
            t.openfoam("foamDictionary -entry %s -set %s %s/system/controlDict" % (entry, value, ref))
        log = t.openfoam("decomposePar -case %s" % ref).stdout
        self.assertIn("Number of processor faces", log)
        for proc, other in zip(processor_dirs(case), processor_dirs(ref)):
            a, b = t.PolyMeshData(proc), t.PolyMeshData(other)
            np.testing.assert_array_equal(a.points, b.points)
            np.testing.assert_array_equal(a.offsets, b.offsets)
            np.testing.assert_array_equal(a.values, b.values)
            np.testing.assert_array_equal(a.owner, b.owner)
            np.testing.assert_array_equal(a.neighbour, b.neighbour)
            self.assertEqual(a.patches, b.patches)
            ours, theirs = boundary_entries(proc), boundary_entries(other)
            for (name, kv), (_, kv2) in zip(ours, theirs):
                kv.pop("inGroups", None), kv2.pop("inGroups", None)
                self.assertEqual(kv, kv2, name)
            for name in ("pointProcAddressing", "faceProcAddressing", "cellProcAddressing", "boundaryProcAddressing"):
                np.testing.assert_array_equal(addressing(proc, name), addressing(other, name), name)
            for kind in ("cellZones", "faceZones"):
                za = t.read_zones(os.path.join(proc, "constant", "polyMesh"), kind)
                zb = t.read_zones(os.path.join(other, "constant", "polyMesh"), kind)
                self.assertEqual(sorted(za), sorted(zb))
                for name in za:
                    order_a, order_b = np.argsort(za[name][0]), np.argsort(zb[name][0])
                    np.testing.assert_array_equal(za[name][0][order_a], zb[name][0][order_b])
                    if kind == "faceZones":
                        np.testing.assert_array_equal(za[name][1][order_a], zb[name][1][order_b])

    def test_reconstruct(self):
        case, _ = self.decompose(cube_mesh(), "reconstruct", 3)
        for proc in processor_dirs(case):
            os.makedirs(os.path.join(proc, "0"))
        for entry, value in (("writeFormat", "ascii"), ("writePrecision", "17")):
            t.openfoam("foamDictionary -entry %s -set %s %s/system/controlDict" % (entry, value, case))
        report = mpirun(3, "postProcess -func writeCellCentres -time 0", case)
        self.assertIn("End", report, report[-3000:])
        t.openfoam("reconstructPar -case %s -withZero -fields '(C)'" % case)
        serial_case = t.workdir("decompose/reconstruct_serial")
        shutil.copytree(os.path.join(case, "constant"), os.path.join(serial_case, "constant"))
        t.ensure_system(serial_case)
        t.openfoam("foamDictionary -entry writePrecision -set 17 %s/system/controlDict" % serial_case)
        os.makedirs(os.path.join(serial_case, "0"))
        t.openfoam("postProcess -func writeCellCentres -time 0 -case %s" % serial_case)
        got, want = (open(os.path.join(c, "0", "C")).read() for c in (case, serial_case))
        numbers = lambda s: np.array(re.findall(r"-?\d+\.?\d*(?:e[-+]?\d+)?", s[s.index("internalField"):]), float)
        self.assertGreater(len(numbers(want)), 3 * t.PolyMeshData(case).nCells)
        np.testing.assert_allclose(numbers(got), numbers(want), rtol=0, atol=1e-12)

        # reconstructParMesh from processor directories alone (ASCII, gzip).
        serial = t.PolyMeshData(case)
        only = t.workdir("decompose/reconstruct_mesh")
        t.polyDual(cube_mesh(), "-case", only, "-decompose", 3, "-noSerial", "-format", "ascii", "-compress")
        self.assertFalse(os.path.exists(os.path.join(only, "constant", "polyMesh")))
        self.assertTrue(os.path.exists(os.path.join(only, "processor0", "constant", "polyMesh", "faces.gz")))
        t.openfoam("reconstructParMesh -constant -case %s" % only)
        rebuilt = t.PolyMeshData(only)
        self.assertEqual((rebuilt.nCells, rebuilt.nFaces, len(rebuilt.neighbour), len(rebuilt.points)),
                         (serial.nCells, serial.nFaces, len(serial.neighbour), len(serial.points)))
        self.assertAlmostEqual(rebuilt.total_volume(), serial.total_volume(), delta=1e-12)
        self.assertEqual({p[0]: p[3] for p in rebuilt.patches}, {p[0]: p[3] for p in serial.patches})
        check = t.checkMesh(only)
        self.assertTrue(check["ok"], check["text"][-2000:])

    def test_simpleFoam_parallel(self):
        """The cube tutorial's case (its schemes, solvers, SIMPLE settings) on a coarse cube:
        the serial and the mpirun -np 2 runs reach each level of the tutorial's convergence
        measure, max over cells of |Ux - 1|, at the same SIMPLE iteration to within one.
        The measure is taken over the cells (volFieldValue min and max), not with the
        tutorial's fieldMinMax, which also scans the boundary values and in parallel those of
        the processor patches, which lag: its parallel history stalls for a few iterations at a
        time (also on decomposePar's own decompositions) while the cells converge as in serial."""
        levels = (1e-3, 1e-6, 1e-9)
        iterations = {}
        for mode in ("serial", "parallel"):
            case = t.workdir("decompose/simpleFoam_%s" % mode)
            for d in ("0", "constant", "system"):
                shutil.copytree(os.path.join(t.ROOT, "tutorials", "cube", d), os.path.join(case, d))
            os.remove(os.path.join(case, "system", "blockMeshDict"))
            t.openfoam("foamDictionary -entry endTime -set 70 %s/system/controlDict" % case)
            control = open(os.path.join(case, "system", "controlDict")).read()
            at = control.index("{", control.index("\nfunctions")) + 1
            objects = "".join("    cell%sU { type volFieldValue; libs (fieldFunctionObjects); fields (U);"
                              " operation %s; regionType all; writeFields false; log false;"
                              " writeControl timeStep; writeInterval 1; }\n" % (op.title(), op)
                              for op in ("min", "max"))
            with open(os.path.join(case, "system", "controlDict"), "w") as f:
                f.write(control[:at] + "\n" + objects + control[at:])
            flags = ("-decompose", 2) if mode == "parallel" else ()
            t.polyDual(cube_mesh(0.15), "-case", case, *flags)
            if mode == "parallel":
                t.openfoam("decomposePar -fields -case %s" % case)  # fields onto our processor meshes
                log = mpirun(2, "simpleFoam", case)
            else:
                log = t.openfoam("simpleFoam -case %s" % case).stdout
            self.assertIn("\nEnd", log, log[-3000:])
            ux = {}
            for op in ("Min", "Max"):
                path = os.path.join(case, "postProcessing", "cell%sU" % op, "0", "volFieldValue.dat")
                ux[op] = {int(r[0]): float(r[1]) for r in
                          (line.replace("(", " ").replace(")", " ").split() for line in open(path)
                           if not line.startswith("#"))}
            errors = sorted((i, max(abs(ux["Min"][i] - 1), abs(ux["Max"][i] - 1))) for i in ux["Max"])
            iterations[mode] = [next((i for i, e in errors if e <= level), None) for level in levels]
        self.assertNotIn(None, iterations["serial"], iterations)
        self.assertGreater(iterations["serial"][0], 5)
        for serial, parallel in zip(iterations["serial"], iterations["parallel"]):
            self.assertIsNotNone(parallel, iterations)
            self.assertLessEqual(abs(serial - parallel), 1, iterations)

    def test_deterministic_for_any_thread_count(self):
        cases = []
        for threads in ("1", "2"):
            case = t.workdir("decompose/threads_%s" % threads)
            t.run([os.path.join(t.BIN, "polyDual"), zones_mesh(), "-case", case, "-decompose", "4"],
                  env=dict(os.environ, OMP_NUM_THREADS=threads))
            cases.append(case)
        for p in range(4):
            d = os.path.join("processor%d" % p, "constant", "polyMesh")
            names = sorted(os.listdir(os.path.join(cases[0], d)))
            self.assertEqual(names, sorted(os.listdir(os.path.join(cases[1], d))))
            match, mismatch, errors = filecmp.cmpfiles(os.path.join(cases[0], d), os.path.join(cases[1], d),
                                                       names, shallow=False)
            self.assertEqual((mismatch, errors), ([], []), d)

    def test_decomposeParDict_and_stale_processors(self):
        case = t.workdir("decompose/dict")
        os.makedirs(os.path.join(case, "system"))
        with open(os.path.join(case, "system", "decomposeParDict"), "w") as f:
            f.write("FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
                    "numberOfSubdomains 3;\nmethod scotch;\nhierarchicalCoeffs { n (3 1 1); }\n")
        before = open(os.path.join(case, "system", "decomposeParDict")).read()
        out = t.polyDual(cube_mesh(), "-case", case, "-decompose").stdout
        self.assertIn("into 3 processors (metis)", out)
        self.assertEqual(len(processor_dirs(case)), 3)
        self.assertEqual(open(os.path.join(case, "system", "decomposeParDict")).read(), before)
        refused = t.polyDual(cube_mesh(), "-case", case, "-decompose", 2, check=False)
        self.assertEqual(refused.returncode, 2)
        self.assertIn("numberOfSubdomains 3", refused.stderr)
        # Ours is replaced freely: 4 then 2 leaves processor0 and processor1 only.
        os.remove(os.path.join(case, "system", "decomposeParDict"))
        t.polyDual(cube_mesh(), "-case", case, "-decompose", 4)
        t.polyDual(cube_mesh(), "-case", case, "-decompose", 2, "-method", "morton")
        self.assertEqual(sorted(d for d in os.listdir(case) if d.startswith("processor")),
                         ["processor0", "processor1"])
        self.assertEqual([d for d in os.listdir(case) if d.startswith(".")], [])
        text = open(os.path.join(case, "system", "decomposeParDict")).read()
        self.assertRegex(text, r"numberOfSubdomains\s+2;")
        self.assertIn("method morton", text)
        report = mpirun(2, "checkMesh", case)
        self.assertIn("\nMesh OK.", report, report[-3000:])

    def test_regions_split(self):
        case, out = self.decompose(zones_mesh(), "regions_split", 2, "-regions", "split")
        for region in ("fluid", "core"):
            self.assertIn("decomposed region %s into 2 processors" % region, out)
            self.check_against_serial(case, 2, region)
            report = mpirun(2, "checkMesh -region %s" % region, case)
            self.assertIn("\nMesh OK.", report, report[-3000:])


if __name__ == "__main__":
    t.main()
