"""Issue 6: DOLFYN output. The .dge values (cell centres, volumes, face area vectors, face
centres, lambda, wall distance) must equal those the formulas of ../shared/formats/dolfyn.md give, computed
here in numpy from the polyMesh polyDual wrote (read by pdtest's independent reader); the fixed
Fortran formats are read by column, as DOLFYN's reader does. Meshes: a Gmsh tet mesh (primal),
the dual of a structured Gmsh hex block (all hexahedra), and the polyhedral dual of the tet mesh
(the n-gon extension)."""
# ctest-labels: sanitize
import os
import re
import struct
import unittest

import numpy as np

import pdtest as t

CUBE = os.path.join(t.GEOMETRY, "cube.geo")
HEXBLOCK = os.path.join(t.GEOMETRY, "hexblock.geo")

# DOLFYN hex faces in .cel numbering (../shared/formats/dolfyn.md), 0-based.
DOLFYN_HEX_FACES = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (3, 2, 6, 7), (0, 4, 7, 3), (1, 5, 6, 2)]


# ------------------------------------------------------------------ independent readers

def fixed_fields(line, layout):
    """Reads one Fortran fixed-format record: layout is a list of ('i'|'e', width), each field
    followed by one blank (1x). Returns the values; real fields must hold '.' and an exponent."""
    values, pos = [], 0
    for kind, width in layout:
        field = line[pos:pos + width]
        assert len(field) == width, "record too short: %r" % line
        if kind == "i":
            values.append(int(field))
        else:
            assert "." in field and "E" in field.upper(), "real without point or exponent: %r" % field
            values.append(float(field))
        pos += width + 1
    return values


def read_dge_ascii(path):
    lines = open(path).read().split("\n")
    assert lines[0] == "dolfyn asc g", lines[0]
    assert int(lines[1][8:14]) == 527, lines[1]          # '(8x,i6)'
    assert float(lines[2][6:18]) == 1.0, lines[2]        # '(6x,e12.5)'
    d, i = {}, 3
    assert lines[i].startswith("ce:")
    ncel = int(lines[i + 1])
    ce = [fixed_fields(l, [("i", 8)] * 2 + [("e", 16)] * 4) for l in lines[i + 2:i + 2 + ncel]]
    d["ctid"] = np.array([r[1] for r in ce])
    d["centre"] = np.array([r[2:5] for r in ce])
    d["volume"] = np.array([r[5] for r in ce])
    assert [r[0] for r in ce] == list(range(1, ncel + 1))
    i += 2 + ncel
    d["ngon"] = lines[i].startswith("cfn:")
    assert lines[i].startswith("cfn:" if d["ngon"] else "cf:"), lines[i]
    d["maxfaces"] = int(lines[i + 1])
    d["cellFaces"] = []
    for l in lines[i + 2:i + 2 + ncel]:
        row = [int(v) for v in l.split()]
        if not d["ngon"]:  # '(12(i8,1x))'
            assert row == fixed_fields(l, [("i", 8)] * len(row)) and len(row) <= 12
        assert row[1] == len(row) - 2
        d["cellFaces"].append(row[2:])
    i += 2 + ncel
    assert lines[i].startswith("fcn:" if d["ngon"] else "fc:"), lines[i]
    nfac = int(lines[i + 1].split()[0])
    faces = []
    for l in lines[i + 2:i + 2 + nfac]:
        if d["ngon"]:
            parts = l.split()
            nv = int(parts[4])
            ints = [int(v) for v in parts[:5 + nv]]
            reals = fixed_fields(l[9 * (5 + nv):], [("e", 16)] * 7)
            faces.append((ints[:4], ints[5:], reals))
        else:
            r = fixed_fields(l, [("i", 8)] * 8 + [("e", 16)] * 7)
            faces.append((r[:4], r[4:8], r[8:]))
    d["faceInts"] = np.array([f[0] for f in faces])          # i bnd cell1 cell2
    d["faceVertices"] = [f[1] for f in faces]
    d["faceReals"] = np.array([f[2] for f in faces])         # nx ny nz xf yf zf lambda
    i += 2 + nfac
    assert lines[i].startswith("bn:")
    nbnd, maxrid = map(int, lines[i + 1].split())
    bn = [fixed_fields(l, [("i", 8)] * 7 + [("e", 12)]) for l in lines[i + 2:i + 2 + nbnd]]
    d["bn"] = np.array([r[:7] for r in bn])
    d["distance"] = np.array([r[7] for r in bn])
    d["maxrid"] = maxrid
    i += 2 + nbnd
    assert lines[i].startswith("vr:")
    nvrt = int(lines[i + 1])
    vr = [fixed_fields(l, [("i", 8)] + [("e", 16)] * 3) for l in lines[i + 2:i + 2 + nvrt]]
    d["points"] = np.array([r[1:] for r in vr])
    i += 2 + nvrt
    assert lines[i].startswith("rd:")
    nreg = int(lines[i + 1])
    d["regions"] = {int(l[:8]): l[9:41].strip() for l in lines[i + 2:i + 3 + nreg]}  # '(i8,1X,A32)'
    assert all(len(l) == 41 for l in lines[i + 2:i + 3 + nreg])
    assert lines[i + 3 + nreg] == "eof"
    return d


def fortran_records(path):
    """gfortran sequential unformatted: int32 length, payload, int32 length."""
    data, pos, out = open(path, "rb").read(), 0, []
    while pos < len(data):
        n = struct.unpack_from("<i", data, pos)[0]
        out.append(data[pos + 4:pos + 4 + n])
        assert struct.unpack_from("<i", data, pos + 4 + n)[0] == n
        pos += 8 + n
    return out


def read_dge_binary(path):
    recs = iter(fortran_records(path))
    nxt = lambda: next(recs)
    assert nxt() == b"dolfyn bin g"
    assert struct.unpack("<i", nxt())[0] == 527
    assert struct.unpack("<f", nxt())[0] == 1.0
    d = {}
    assert nxt() == b"ce: "
    ncel = struct.unpack("<i", nxt())[0]
    ce = [struct.unpack("<2i4f", nxt()) for _ in range(ncel)]
    d["ctid"] = np.array([r[1] for r in ce])
    d["centre"] = np.array([r[2:5] for r in ce])
    d["volume"] = np.array([r[5] for r in ce])
    tag = nxt()
    d["ngon"] = tag == b"cfn:"
    assert tag in (b"cf: ", b"cfn:")
    d["maxfaces"] = struct.unpack("<i", nxt())[0]
    d["cellFaces"] = []
    for c in range(ncel):
        i, n = struct.unpack("<2i", nxt())
        assert i == c + 1
        d["cellFaces"].append([struct.unpack("<i", nxt())[0] for _ in range(n)])
    assert nxt() == (b"fcn:" if d["ngon"] else b"fc: ")
    counts = nxt()
    nfac = struct.unpack_from("<i", counts)[0]
    ints, verts, reals = [], [], []
    for _ in range(nfac):
        r = nxt()
        if d["ngon"]:
            nv = struct.unpack_from("<i", r, 16)[0]
            head = struct.unpack_from("<%di" % (5 + nv), r)
            ints.append(head[:4])
            verts.append(list(head[5:]))
            reals.append(struct.unpack_from("<7f", r, 4 * (5 + nv)))
        else:
            v = struct.unpack("<8i7f", r)
            ints.append(v[:4])
            verts.append(list(v[4:8]))
            reals.append(v[8:])
    d["faceInts"], d["faceVertices"], d["faceReals"] = np.array(ints), verts, np.array(reals)
    assert nxt() == b"bn: "
    nbnd, d["maxrid"] = struct.unpack("<2i", nxt())
    bn = [struct.unpack("<7if", nxt()) for _ in range(nbnd)]
    d["bn"] = np.array([r[:7] for r in bn])
    d["distance"] = np.array([r[7] for r in bn])
    assert nxt() == b"vr: "
    nvrt = struct.unpack("<i", nxt())[0]
    d["points"] = np.array([struct.unpack("<i3f", nxt())[1:] for _ in range(nvrt)])
    assert nxt() == b"rd: "
    nreg = struct.unpack("<i", nxt())[0]
    d["regions"] = {}
    for _ in range(nreg + 1):
        r = nxt()
        assert len(r) == 4 + 32
        d["regions"][struct.unpack_from("<i", r)[0]] = r[4:].decode().strip()
    assert nxt() == b"eof "
    return d


# ------------------------------------------------------------------ the formulas of dolfyn.md

class Expected:
    """What ../shared/formats/dolfyn.md says the .dge holds, computed from a polyMesh."""

    def __init__(self, case):
        m = t.PolyMeshData(case)
        self.mesh = m
        nI, nF, nC = len(m.neighbour), m.nFaces, m.nCells
        S, _ = m.face_geometry()
        self.S = S
        self.faceCentre = np.array([m.points[m.face(f)].mean(axis=0) for f in range(nF)])
        cellPoints = [set() for _ in range(nC)]
        self.cellFaceSets = [[] for _ in range(nC)]
        for f in range(nF):
            cells = [m.owner[f]] + ([m.neighbour[f]] if f < nI else [])
            for c in cells:
                cellPoints[c].update(m.face(f).tolist())
                self.cellFaceSets[c].append(frozenset(m.face(f).tolist()))
        self.cellPoints = cellPoints
        self.centre = np.array([m.points[sorted(p)].mean(axis=0) for p in cellPoints])
        # Exact volume: divergence theorem over the cell's faces (closed cells).
        SX = np.einsum("ij,ij->i", S, m.face_geometry()[1]) / 3.0
        self.volume = np.zeros(nC)
        np.add.at(self.volume, m.owner, SX)
        np.add.at(self.volume, m.neighbour, -SX[:nI])
        unit = S / np.linalg.norm(S, axis=1)[:, None]
        xP = self.centre[m.owner]
        self.lambda_ = -np.ones(nF)
        d1 = np.einsum("ij,ij->i", unit[:nI], self.faceCentre[:nI] - xP[:nI])
        d2 = np.einsum("ij,ij->i", unit[:nI], self.centre[m.neighbour] - self.faceCentre[:nI])
        self.lambda_[:nI] = d1 / (d1 + d2)
        self.distance = np.einsum("ij,ij->i", unit[nI:], self.faceCentre[nI:] - xP[nI:])
        self.patchOf = np.zeros(nF - nI, dtype=int)
        for k, (_, _, start, size) in enumerate(m.patches):
            self.patchOf[start - nI:start - nI + size] = k


class DolfynCase(unittest.TestCase):
    def check_dge(self, d, e, rtol):
        m = e.mesh
        nI, nF, nC = len(m.neighbour), m.nFaces, m.nCells
        scale = np.abs(m.points).max()
        self.assertEqual(len(d["centre"]), nC)
        np.testing.assert_allclose(d["centre"], e.centre, rtol=0, atol=rtol * scale)
        np.testing.assert_allclose(d["volume"], e.volume, rtol=rtol, atol=0)
        np.testing.assert_allclose(d["points"], m.points, rtol=0, atol=rtol * scale)
        # Faces: numbering, cells, vertices, area vector, centre, lambda.
        ints = d["faceInts"]
        self.assertEqual(len(ints), nF)
        np.testing.assert_array_equal(ints[:, 0], np.arange(1, nF + 1))
        np.testing.assert_array_equal(ints[:, 1], np.r_[np.zeros(nI, int), np.arange(1, nF - nI + 1)])
        np.testing.assert_array_equal(ints[:, 2], m.owner + 1)
        np.testing.assert_array_equal(ints[:, 3], np.r_[m.neighbour + 1, np.zeros(nF - nI, int)])
        for f in range(nF):
            loop = (m.face(f) + 1).tolist()
            want = loop if d["ngon"] else (loop + [-1] if len(loop) == 3 else loop)
            self.assertEqual(list(d["faceVertices"][f]), want)
        areaScale = np.linalg.norm(e.S, axis=1).max()
        np.testing.assert_allclose(d["faceReals"][:, 0:3], e.S, rtol=0, atol=rtol * areaScale)
        np.testing.assert_allclose(d["faceReals"][:, 3:6], e.faceCentre, rtol=0, atol=rtol * scale)
        np.testing.assert_allclose(d["faceReals"][:, 6], e.lambda_, rtol=0, atol=10 * rtol)
        # Each cell's faces; the normals point from cell1 to cell2 (out of the domain on walls).
        for c in range(nC):
            self.assertEqual(sorted(d["cellFaces"][c]), sorted(f + 1 for f in range(nF) if m.owner[f] == c or
                                                              (f < nI and m.neighbour[f] == c)))
        self.assertEqual(d["maxfaces"], max(len(r) for r in d["cellFaces"]))
        self.assertTrue((np.einsum("ij,ij->i", e.S, e.faceCentre - e.centre[m.owner]) > 0).all())
        # Boundaries: face, 4 vertex fields (a triangle repeats v3), region, wall distance.
        bn = d["bn"]
        self.assertEqual(len(bn), nF - nI)
        np.testing.assert_array_equal(bn[:, 0], np.arange(1, nF - nI + 1))
        np.testing.assert_array_equal(bn[:, 1], np.arange(nI + 1, nF + 1))
        np.testing.assert_array_equal(bn[:, 6], e.patchOf + 1)
        for b in range(nF - nI):
            loop = (m.face(nI + b) + 1).tolist()
            self.assertEqual(bn[b, 2:6].tolist(), (loop + [loop[2]])[:4])
        np.testing.assert_allclose(d["distance"], e.distance, rtol=max(rtol, 1e-5))
        self.assertTrue((d["distance"] > 0).all())
        self.assertEqual(d["maxrid"], len(m.patches))
        self.assertEqual(d["regions"], {0: "Default", **{k + 1: p[0] for k, p in enumerate(m.patches)}})

    def check_preprocessor_files(self, name, e, shape):
        m = e.mesh
        # .vrt: '(i9,6x,3g16.9)' by column.
        vrt = open(name + ".vrt").read().split("\n")[:-1]
        self.assertEqual(len(vrt), len(m.points))
        for k, line in enumerate(vrt):
            self.assertEqual(len(line), 63, line)
            self.assertEqual(int(line[:9]), k + 1)
            self.assertEqual(line[9:15], " " * 6)
            xyz = [line[15 + 16 * j:31 + 16 * j] for j in range(3)]
            self.assertTrue(all("." in v and "E" in v for v in xyz), line)
            np.testing.assert_allclose([float(v) for v in xyz], m.points[k], rtol=0, atol=1e-9)
        # .cel: number, 8 vertices laid out by shape, ctid.
        cel = [list(map(int, l.split())) for l in open(name + ".cel").read().split("\n")[:-1]]
        self.assertEqual(len(cel), m.nCells)
        P = m.points
        for c, row in enumerate(cel):
            self.assertEqual(row[0], c + 1)
            v = [x - 1 for x in row[1:9]]
            self.assertEqual(len(row), 10)
            if shape == "tet":
                self.assertEqual((v[2], v[4], v[5], v[6]), (v[3], v[7], v[7], v[7]), row)
                corners = [v[0], v[1], v[2], v[4]]
                self.assertEqual(set(corners), e.cellPoints[c])
                vol = np.linalg.det(np.array([P[corners[1]] - P[corners[0]], P[corners[2]] - P[corners[0]],
                                              P[corners[3]] - P[corners[0]]])) / 6
                self.assertAlmostEqual(vol, e.volume[c], delta=1e-12 * max(1, abs(vol)))  # exact, right-handed
            else:
                self.assertEqual(len(set(v)), 8, row)
                self.assertEqual(set(v), e.cellPoints[c])
                # The DOLFYN hex faces of this numbering are exactly the cell's faces.
                self.assertEqual(sorted(map(sorted, (frozenset(v[i] for i in f) for f in DOLFYN_HEX_FACES))),
                                 sorted(map(sorted, e.cellFaceSets[c])))
                a = np.array([P[v[1]] - P[v[0]], P[v[3]] - P[v[0]], P[v[4]] - P[v[0]]])
                self.assertGreater(np.linalg.det(a), 0)  # 1234 counter-clockwise seen from 5678
        # .bnd: every boundary face once, numbered 1..N, its region the patch.
        bnd = [list(map(int, l.split())) for l in open(name + ".bnd").read().split("\n")[:-1]]
        nI = len(m.neighbour)
        self.assertEqual(len(bnd), m.nFaces - nI)
        for b, row in enumerate(bnd):
            self.assertEqual(row[0], b + 1)
            self.assertEqual(set(x - 1 for x in row[1:5]), set(m.face(nI + b).tolist()))
            self.assertEqual(row[5], e.patchOf[b] + 1)
        inp = open(name + ".inp").read().split("\n")[:-1]
        self.assertEqual(inp, ["rname,%d,%s" % (k + 1, p[0]) for k, p in enumerate(m.patches)])

    def test_gmsh_tet_mesh(self):
        work = t.workdir("dolfyn_tet")
        msh = t.cached_gmsh("cube025.msh", CUBE, "-setnumber", "size", "0.25")
        case = os.path.join(work, "case")
        name = os.path.join(work, "cube")
        out = t.polyDual("-noDual", msh, "-case", case, "-format", "ascii", "-dolfyn", name).stdout
        self.assertIn("stock 0.527 layout", out)
        self.assertNotIn("warning", out)
        e = Expected(case)
        d = read_dge_ascii(name + ".dge")
        self.assertFalse(d["ngon"])
        self.check_dge(d, e, 5e-9)
        self.assertEqual(set(d["ctid"]), {1})  # one cellZone (fluid)
        self.check_preprocessor_files(name, e, "tet")
        # Binary: the same values in float32.
        t.polyDual("-noDual", msh, "-case", os.path.join(work, "case_bin"), "-dolfyn", name + "_bin", "-dolfynBinary")
        self.check_dge(read_dge_binary(name + "_bin.dge"), e, 1e-6)

    def test_dual_of_structured_hex_block(self):
        work = t.workdir("dolfyn_hex")
        msh = t.cached_gmsh("hexblock.msh", HEXBLOCK)
        case = os.path.join(work, "case")
        name = os.path.join(work, "block")
        out = t.polyDual(msh, "-case", case, "-format", "ascii", "-dolfyn", name, "-keep", "none").stdout
        self.assertIn("stock 0.527 layout", out)
        self.assertNotIn("warning", out)
        self.assertTrue(t.checkMesh(case)["ok"])
        e = Expected(case)
        self.assertTrue(all(len(f) == 6 for f in e.cellFaceSets))  # the dual is all hexahedra
        d = read_dge_ascii(name + ".dge")
        self.check_dge(d, e, 5e-9)
        self.assertGreater(np.ptp(d["faceReals"][:len(e.mesh.neighbour), 6]), 0.05)  # graded: lambda not all 1/2
        self.check_preprocessor_files(name, e, "hex")
        t.polyDual(msh, "-case", os.path.join(work, "case_bin"), "-dolfyn", name + "_bin", "-dolfynBinary",
                   "-keep", "none")
        self.check_dge(read_dge_binary(name + "_bin.dge"), e, 1e-6)

    def test_polyhedral_dual_uses_ngon_extension_and_says_why(self):
        work = t.workdir("dolfyn_ngon")
        msh = t.cached_gmsh("cube025.msh", CUBE, "-setnumber", "size", "0.25")
        case = os.path.join(work, "case")
        for binary in (False, True):
            with self.subTest(binary=binary):
                name = os.path.join(work, "dual_bin" if binary else "dual")
                out = t.polyDual(msh, "-case", case, "-format", "ascii", "-dolfyn", name,
                                 *(["-dolfynBinary"] if binary else [])).stdout
                e = Expected(case)
                m = e.mesh
                sizes = np.diff(m.offsets)
                limit = 12 if binary else 10
                ngonCells = sum(1 for c in range(m.nCells) if any(len(f) > 4 for f in e.cellFaceSets[c]))
                manyFaces = sum(1 for c in range(m.nCells) if len(e.cellFaceSets[c]) > limit)
                self.assertGreater(ngonCells, 0)
                self.assertIn("warning: DOLFYN: %d cells have faces with more than 4 vertices (up to %d)"
                              % (ngonCells, sizes.max()), out)
                if manyFaces:
                    self.assertIn("warning: DOLFYN: %d cells have more than %d faces" % (manyFaces, limit), out)
                self.assertIn("n-gon extension layout", out)
                self.assertRegex(out, r"note: DOLFYN: %d cells are polyhedra" % m.nCells)
                for ext in (".vrt", ".cel", ".bnd", ".inp"):
                    self.assertFalse(os.path.exists(name + ext), ext)
                d = read_dge_binary(name + ".dge") if binary else read_dge_ascii(name + ".dge")
                self.assertTrue(d["ngon"])
                self.check_dge(d, e, 1e-6 if binary else 5e-9)

    def test_output_is_atomic_and_leaves_no_temporaries(self):
        work = t.workdir("dolfyn_atomic")
        msh = t.cached_gmsh("cube025.msh", CUBE, "-setnumber", "size", "0.25")
        name = os.path.join(work, "cube")
        t.polyDual("-noDual", msh, "-case", os.path.join(work, "case"), "-dolfyn", name)
        self.assertEqual(sorted(f for f in os.listdir(work) if f.startswith("cube")),
                         ["cube.bnd", "cube.cel", "cube.dge", "cube.inp", "cube.vrt"])
        # A directory that cannot be written: exit 1, no partial set of files.
        p = t.polyDual("-noDual", msh, "-case", os.path.join(work, "case2"), "-dolfyn",
                       os.path.join(work, "missing", "cube"), check=False)
        self.assertEqual(p.returncode, 1)
        self.assertFalse(os.path.exists(os.path.join(work, "missing")))


if __name__ == "__main__":
    t.main()
