"""Shared helpers of the integration tests: run the real tools (Gmsh, polyDual, OpenFOAM),
parse checkMesh's report, and read polyMesh directories independently of polyDual's reader
(numpy; ASCII, binary and gzip), so the tests judge our output with code that is not ours."""
import gzip
import os
import re
import shutil
import subprocess
import sys
import unittest

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("POLYDUAL_BIN", os.path.join(ROOT, "build"))
WORK = os.environ.get("POLYDUAL_TEST_WORK", os.path.join(ROOT, "build", "test-work"))
GEOMETRY = os.path.join(ROOT, "test", "integration", "geometry")
OPENFOAM_ENV = os.path.join(ROOT, "etc", "openfoam-env")


def workdir(name, clean=True):
    """A fresh directory for one test under build/test-work."""
    d = os.path.join(WORK, name)
    if clean and os.path.exists(d):
        shutil.rmtree(d)
    os.makedirs(d, exist_ok=True)
    return d


def tree_snapshot(root):
    """{relative path: (kind, mode bits, sha256 or link target)} of every entry under root: equal
    snapshots are the same tree, byte for byte."""
    import hashlib
    out = {}
    for d, dirs, files in os.walk(root):
        for name in dirs + files:
            p = os.path.join(d, name)
            rel = os.path.relpath(p, root)
            st = os.lstat(p)
            if os.path.islink(p):
                out[rel] = ("link", 0, os.readlink(p))
            elif os.path.isdir(p):
                out[rel] = ("dir", st.st_mode & 0o777, "")
            else:
                with open(p, "rb") as f:
                    out[rel] = ("file", st.st_mode & 0o777, hashlib.sha256(f.read()).hexdigest())
    return out


def run(cmd, cwd=None, check=True, env=None, timeout=1800):
    """Runs cmd (a list, or a string for bash); returns CompletedProcess with text output."""
    shell = isinstance(cmd, str)
    p = subprocess.run(["bash", "-c", cmd] if shell else cmd, cwd=cwd, env=env, capture_output=True,
                       text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise AssertionError("command failed (%d): %s\nstdout:\n%s\nstderr:\n%s"
                             % (p.returncode, cmd, p.stdout[-4000:], p.stderr[-4000:]))
    return p


def polyDual(*args, check=True):
    return run([os.path.join(BIN, "polyDual")] + [str(a) for a in args], check=check)


def checkPolyMesh(*args, check=False):
    return run([os.path.join(BIN, "checkPolyMesh")] + [str(a) for a in args], check=check)


def gmsh(geo, out, *args, cwd=None):
    """Meshes a .geo script in 3D; returns the output path."""
    run(["gmsh", "-3", geo, "-o", out, "-v", "2"] + [str(a) for a in args], cwd=cwd)
    return out


def cached_gmsh(name, geo, *args):
    """Gmsh output cached under build/test-work/meshes (keyed by name), made once per build tree."""
    d = os.path.join(WORK, "meshes")
    os.makedirs(d, exist_ok=True)
    out = os.path.join(d, name)
    if not os.path.exists(out):
        tmp = "%s.tmp%d%s" % (out, os.getpid(), os.path.splitext(out)[1])
        gmsh(geo, tmp, *args)
        os.replace(tmp, out)
    return out


def openfoam(cmd, cwd=None, check=True):
    """Runs an OpenFOAM command line with the Debian OpenFOAM environment sourced."""
    return run(". %s; %s" % (OPENFOAM_ENV, cmd), cwd=cwd, check=check)


def ensure_system(case, writeFormat="ascii"):
    """Minimal system/ files so OpenFOAM utilities accept a case directory."""
    sysdir = os.path.join(case, "system")
    os.makedirs(sysdir, exist_ok=True)
    header = 'FoamFile { version 2.0; format ascii; class dictionary; object %s; }\n'
    files = {
        "controlDict": "application none; startFrom latestTime; startTime 0; stopAt endTime; endTime 0;"
                       " deltaT 1; writeControl timeStep; writeInterval 1; writeFormat %s;"
                       " writePrecision 12; writeCompression off; timeFormat general; timePrecision 6;"
                       " runTimeModifiable false;\n" % writeFormat,
        "fvSchemes": "ddtSchemes { default steadyState; } gradSchemes { default Gauss linear; }"
                     " divSchemes { default none; } laplacianSchemes { default Gauss linear corrected; }"
                     " interpolationSchemes { default linear; } snGradSchemes { default corrected; }\n",
        "fvSolution": "solvers {}\n",
    }
    for name, body in files.items():
        path = os.path.join(sysdir, name)
        if not os.path.exists(path):
            with open(path, "w") as f:
                f.write(header % name + body)


def checkMesh(case, *flags):
    """Runs OpenFOAM's checkMesh and parses its report. Judge 'ok', never the exit code."""
    ensure_system(case)
    p = openfoam("checkMesh -case %s %s" % (case, " ".join(flags)), check=False)
    return parse_checkMesh(p.stdout + p.stderr)


def _num(pattern, text, cast=float, default=None):
    m = re.search(pattern, text)
    return cast(m.group(1).rstrip(".")) if m else default


def parse_checkMesh(text):
    r = {"text": text}
    r["ok"] = "\nMesh OK." in text
    r["failed"] = _num(r"Failed (\d+) mesh checks", text, int, 0)
    r["crashed"] = "FOAM FATAL" in text or ("Mesh OK." not in text and "Failed" not in text)
    r["points"] = _num(r"\n\s+points:\s+(\d+)", text, int)
    r["faces"] = _num(r"\n\s+faces:\s+(\d+)", text, int)
    r["internalFaces"] = _num(r"internal faces:\s+(\d+)", text, int)
    r["cells"] = _num(r"\n\s+cells:\s+(\d+)", text, int)
    r["maxNonOrth"] = _num(r"non-orthogonality Max: ([-\d.e+]+)", text)
    r["avgNonOrth"] = _num(r"non-orthogonality Max: [-\d.e+]+ average: ([-\d.e+]+)", text)
    r["maxSkewness"] = _num(r"Max skewness = ([-\d.e+]+)", text)
    r["totalVolume"] = _num(r"Total volume = ([-\d.e+]+)", text)
    r["severeNonOrth"] = _num(r"Number of severely non-orthogonal \(> 70 degrees\) faces: (\d+)", text, int, 0)
    patches = {}
    block = re.search(r"Patch\s+Faces\s+Points.*?\n(.*?)\n\n", text, re.S)
    if block:
        for line in block.group(1).splitlines():
            parts = line.split()
            if len(parts) >= 3 and parts[1].isdigit():
                patches[parts[0]] = int(parts[1])
    r["patches"] = patches
    return r


# ---------------------------------------------------------------- independent polyMesh reader

def _open(path):
    if os.path.exists(path):
        return open(path, "rb").read()
    if os.path.exists(path + ".gz"):
        return gzip.open(path + ".gz", "rb").read()
    raise FileNotFoundError(path)


def _header(data):
    m = re.search(rb"FoamFile\s*\{(.*?)\}", data, re.S)
    h = {}
    for k, v in re.findall(rb"(\w+)\s+([^;]*);", m.group(1)):
        h[k.decode()] = v.decode().strip('"')
    return h, m.end()


def _skip_comments(data, pos):
    while True:
        m = re.compile(rb"\s*(//[^\n]*|/\*.*?\*/)?", re.S).match(data, pos)
        if m.end() == pos:
            return pos
        pos = m.end()


def _read_list(data, pos, binary, dtype, width):
    """One list 'N(...)' at pos: returns (numpy array, new pos)."""
    pos = _skip_comments(data, pos)
    m = re.compile(rb"\s*(\d+)\s*").match(data, pos)
    n = int(m.group(1))
    pos = m.end()
    if data[pos:pos + 1] == b"{":
        end = data.index(b"}", pos)
        return np.full(n * width, np.array(data[pos + 1:end].split()[0], dtype=dtype)), end + 1
    if binary:
        if n == 0 and data[pos:pos + 1] != b"(":
            return np.zeros(0, dtype=dtype), pos
        assert data[pos:pos + 1] == b"(", "expected ( at %d" % pos
        nbytes = n * width * np.dtype(dtype).itemsize
        arr = np.frombuffer(data, dtype=dtype, count=n * width, offset=pos + 1).copy()
        return arr, pos + 1 + nbytes + 1
    assert data[pos:pos + 1] == b"(", "expected ( at %d" % pos
    depth, i = 0, pos
    while True:
        c = data[i:i + 1]
        if c == b"(":
            depth += 1
        elif c == b")":
            depth -= 1
            if depth == 0:
                break
        i += 1
    body = data[pos + 1:i].replace(b"(", b" ").replace(b")", b" ")
    arr = np.array(body.split(), dtype=dtype) if n else np.zeros(0, dtype=dtype)
    return arr, i + 1


class PolyMeshData:
    """points (N,3), faces (offsets, values), owner, neighbour, patches [(name, type, start, size)]."""

    def __init__(self, case, region=""):
        d = os.path.join(case, "constant", region, "polyMesh")
        data = _open(os.path.join(d, "points"))
        h, pos = _header(data)
        self.points = _read_list(data, pos, h["format"] == "binary", np.float64, 3)[0].reshape(-1, 3)
        data = _open(os.path.join(d, "faces"))
        h, pos = _header(data)
        binary = h["format"] == "binary"
        if h["class"] == "faceCompactList":
            self.offsets, pos = _read_list(data, pos, binary, np.int32, 1)
            self.values, pos = _read_list(data, pos, binary, np.int32, 1)
        else:
            flat, _ = _read_list(data, pos, False, np.int64, 1)
            # flat is k0 v.. k1 v..: unpack sizes sequentially
            offsets, values, i = [0], [], 0
            while i < len(flat):
                k = int(flat[i])
                values.extend(flat[i + 1:i + 1 + k])
                offsets.append(offsets[-1] + k)
                i += 1 + k
            self.offsets = np.array(offsets, dtype=np.int64)
            self.values = np.array(values, dtype=np.int64)
        for name in ("owner", "neighbour"):
            data = _open(os.path.join(d, name))
            h, pos = _header(data)
            setattr(self, name, _read_list(data, pos, h["format"] == "binary", np.int32, 1)[0].astype(np.int64))
        text = _open(os.path.join(d, "boundary")).decode()
        text = text[_header(text.encode())[1]:]
        self.patches = []
        for name, body in re.findall(r"(\w+)\s*\{([^}]*)\}", text):
            kv = dict(re.findall(r"(\w+)\s+([^;]+);", body))
            self.patches.append((name, kv["type"].strip(), int(kv["startFace"]), int(kv["nFaces"])))

    @property
    def nFaces(self):
        return len(self.offsets) - 1

    @property
    def nCells(self):
        return int(max(self.owner.max(), self.neighbour.max() if len(self.neighbour) else -1)) + 1

    def face(self, f):
        return self.values[self.offsets[f]:self.offsets[f + 1]]

    def face_geometry(self):
        """Face area vectors and centres by OpenFOAM's fan about the vertex average."""
        sizes = np.diff(self.offsets)
        fid = np.repeat(np.arange(self.nFaces), sizes)
        p = self.points[self.values]
        avg = np.zeros((self.nFaces, 3))
        np.add.at(avg, fid, p)
        avg /= sizes[:, None]
        local = np.arange(len(self.values)) - np.repeat(self.offsets[:-1], sizes)
        nxt_idx = np.where(local + 1 < np.repeat(sizes, sizes), np.arange(len(self.values)) + 1,
                           np.repeat(self.offsets[:-1], sizes))
        q = self.points[self.values[nxt_idx]]
        n = np.cross(q - p, avg[fid] - p)
        a = np.linalg.norm(n, axis=1)
        c = p + q + avg[fid]
        S = np.zeros((self.nFaces, 3))
        np.add.at(S, fid, 0.5 * n)
        sa = np.zeros(self.nFaces)
        np.add.at(sa, fid, a)
        sac = np.zeros((self.nFaces, 3))
        np.add.at(sac, fid, a[:, None] * c)
        C = sac / (3 * np.maximum(sa, 1e-300))[:, None]
        tri = sizes == 3
        if tri.any():
            idx = self.offsets[:-1][tri]
            p0, p1, p2 = (self.points[self.values[idx + k]] for k in range(3))
            C[tri] = (p0 + p1 + p2) / 3
            S[tri] = 0.5 * np.cross(p1 - p0, p2 - p0)
        return S, C

    def cell_openness(self):
        """Per cell: |sum of outward area vectors| / sum of |area vectors|."""
        S, _ = self.face_geometry()
        nI = len(self.neighbour)
        total = np.zeros((self.nCells, 3))
        mags = np.zeros(self.nCells)
        np.add.at(total, self.owner, S)
        np.add.at(total, self.neighbour, -S[:nI])
        m = np.linalg.norm(S, axis=1)
        np.add.at(mags, self.owner, m)
        np.add.at(mags, self.neighbour, m[:nI])
        return np.linalg.norm(total, axis=1) / mags

    def cell_volumes(self):
        """Per cell, by the divergence theorem over its faces: V = 1/3 sum S_f . x_f."""
        S, C = self.face_geometry()
        nI = len(self.neighbour)
        flux = np.einsum("ij,ij->i", S, C) / 3.0
        V = np.zeros(self.nCells)
        np.add.at(V, self.owner, flux)
        np.add.at(V, self.neighbour, -flux[:nI])
        return V

    def total_volume(self):
        """Divergence theorem over the boundary faces: V = 1/3 sum S_f . x_f."""
        S, C = self.face_geometry()
        nI = len(self.neighbour)
        return float(np.sum(np.einsum("ij,ij->i", S[nI:], C[nI:])) / 3.0)


def read_zones(mesh_dir, kind):
    """{name: (labels, flipMap or None)} from an ASCII cellZones/faceZones file of the polyMesh
    directory mesh_dir (uniform lists, n{v}, included)."""
    path = os.path.join(mesh_dir, kind)
    if not os.path.exists(path):
        return {}
    text = open(path).read()
    text = text[text.index("}", text.index("FoamFile")) + 1:]
    zones = {}
    for name, body in re.findall(r"\n(\w+)\s*\{(.*?)\n\}", text, re.S):
        got = {}
        for key, n, values, uniform in re.findall(
                r"(cellLabels|faceLabels|flipMap)\s+List<\w+>\s+(\d+)\s*(?:\((.*?)\)|\{(\w+)\})", body, re.S):
            got[key] = (np.full(int(n), int(uniform), dtype=np.int64) if uniform
                        else np.array(values.split(), dtype=np.int64))
        zones[name] = (got.get("cellLabels", got.get("faceLabels")), got.get("flipMap"))
    return zones


def main():
    unittest.main(verbosity=2)


if __name__ == "__main__":
    sys.exit("pdtest is a helper module")


# ---------------------------------------------------------------- NETGEN (issue 6)

NETGEN_PYTHON = "/usr/bin/python3"  # Debian's python3-netgen


def netgen_available():
    """Whether NETGEN_PYTHON can import NETGEN's meshing module (python3-netgen installed)."""
    global _netgen_available
    if _netgen_available is None:
        try:
            _netgen_available = run([NETGEN_PYTHON, "-c", "import netgen.meshing"], check=False).returncode == 0
        except OSError:
            _netgen_available = False
    return _netgen_available


_netgen_available = None


def cached_netgen(name, script, second_order=False):
    """Runs a netgen.csg script (which must define `geo`, a CSGeometry, and `maxh`) once per
    build tree; returns (vol, neu) paths of the .vol and neutral-format exports."""
    d = os.path.join(WORK, "meshes")
    os.makedirs(d, exist_ok=True)
    vol, neu = os.path.join(d, name + ".vol"), os.path.join(d, name + ".neu")
    if not (os.path.exists(vol) and os.path.exists(neu)):
        tmp = "%s.tmp%d" % (os.path.join(d, name), os.getpid())
        program = ("from netgen.csg import *\n%s\nmesh = geo.GenerateMesh(maxh=maxh)\n%s"
                   "mesh.Save(%r)\nmesh.Export(%r, 'Neutral Format')\n"
                   % (script, "mesh.SecondOrder()\n" if second_order else "", tmp + ".vol", tmp + ".neu"))
        run([NETGEN_PYTHON, "-c", program], cwd=d)
        os.replace(tmp + ".neu", neu)
        os.replace(tmp + ".vol", vol)
    return vol, neu


def netgen_vol_sections(path):
    """Independent reading of a NETGEN .vol: dict with 'bcnames' {bcnr: name}, 'materials'
    {nr: name}, 'surface_bc' (list of bcnr per surface element), 'volume_np' (nodes per element),
    'volume_material' (material number per element), 'volume_nodes' (per element its 0-based
    nodes, as NETGEN lists them) and 'points' (N,3)."""
    tokens = open(path).read().split("\n")
    out = {"bcnames": {}, "materials": {}, "surface_bc": [], "volume_np": [], "volume_material": [],
           "volume_nodes": [], "points": np.zeros((0, 3))}
    i = 0
    while i < len(tokens):
        word = tokens[i].strip()
        if word in ("bcnames", "materials"):
            n = int(tokens[i + 1])
            for line in tokens[i + 2:i + 2 + n]:
                nr, name = line.split()[:2]
                out[word][int(nr)] = name
            i += 2 + n
        elif word == "surfaceelements":
            n = int(tokens[i + 1])
            out["surface_bc"] = [int(line.split()[1]) for line in tokens[i + 2:i + 2 + n]]
            i += 2 + n
        elif word == "volumeelements":
            n = int(tokens[i + 1])
            rows = [[int(v) for v in line.split()] for line in tokens[i + 2:i + 2 + n]]
            out["volume_np"] = [row[1] for row in rows]
            out["volume_material"] = [row[0] for row in rows]
            out["volume_nodes"] = [[v - 1 for v in row[2:2 + row[1]]] for row in rows]
            i += 2 + n
        elif word == "points":
            n = int(tokens[i + 1])
            out["points"] = np.array([line.split() for line in tokens[i + 2:i + 2 + n]], dtype=float).reshape(-1, 3)
            i += 2 + n
        else:
            i += 1
    return out
