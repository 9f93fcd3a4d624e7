# ctest-labels: sanitize
"""Issue 20: checkPolyMesh -json always parses. A real polyMesh (polyDual -noDual, ASCII) whose
boundary, cellZones and faceZones files are edited to names holding every byte an OpenFOAM
word can carry here that JSON must escape or cannot carry raw: control characters, DEL,
backslashes, UTF-8, and bytes that are not UTF-8. Python's json module (strict: no raw control
character in a string) parses the file as UTF-8, and the names come back exactly (bytes that
are not UTF-8 as U+FFFD). Quotes, tabs and newlines, which end a word in a polyMesh file, are
checked by the unit tests of jsonString."""
import json
import os
import re
import subprocess
import unittest

import pdtest as t

CUBE = os.path.join(t.GEOMETRY, "cube.geo")
# every control character but those that end a word in a polyMesh file (whitespace; NUL, which
# the reader takes for the end of the text)
CONTROLS = bytes(c for c in range(1, 0x20) if c not in b"\t\n\r\f\v")
NAMES = {  # original patch -> new name (bytes)
    "inlet": b"in\\let\\\\" + CONTROLS[:14],
    "outlet": b"out" + CONTROLS[14:] + b"\x7f\x1b[31m",
    "walls": "w\u00e4lls_\u20ac_\U0001F600".encode() + b"_\xff\xc3_\xed\xa0\x80",
}
CELL_ZONE = b"zone\\\x01\x02\x1f"
FACE_ZONE = b"fz\x08\x7f"


def expected(name):
    """What JSON's string must decode to: the UTF-8 text, each other byte as U+FFFD."""
    return name.decode("utf-8", errors="replace")


class JsonNames(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("json")
        mesh = t.cached_gmsh("json_cube.msh", CUBE, "-setnumber", "size", "0.4")
        cls.case = os.path.join(cls.work, "case")
        t.polyDual(mesh, "-noDual", "-format", "ascii", "-case", cls.case)
        before = t.PolyMeshData(cls.case)  # (its boundary reader wants plain names)
        cls.patchFaces, cls.nCells = [p[3] for p in before.patches], before.nCells
        d = os.path.join(cls.case, "constant", "polyMesh")
        with open(os.path.join(d, "boundary"), "rb") as f:
            boundary = f.read()
        for old, new in NAMES.items():
            boundary, n = re.subn(rb"(?m)^(\s*)%s(\s*\{)" % old.encode(), lambda m: m.group(1) + new + m.group(2), boundary)
            assert n == 1, old
        with open(os.path.join(d, "boundary"), "wb") as f:
            f.write(boundary)
        with open(os.path.join(d, "cellZones"), "rb") as f:
            zones = f.read()
        zones, n = re.subn(rb"(?m)^fluid$", lambda m: CELL_ZONE, zones)
        assert n == 1
        with open(os.path.join(d, "cellZones"), "wb") as f:
            f.write(zones)
        header = zones[:zones.index(b"FoamFile")]
        with open(os.path.join(d, "faceZones"), "wb") as f:
            f.write(header + b"FoamFile\n{\n    version 2.0;\n    format ascii;\n    class regIOobject;\n"
                    b"    object faceZones;\n}\n1\n(\n" + FACE_ZONE + b"\n{\n    type faceZone;\n"
                    b"    faceLabels List<label> 2(0 1);\n    flipMap List<bool> 2(0 0);\n}\n)\n")
        cls.json = os.path.join(cls.work, "check.json")
        # (the report prints the names as they are: not text to decode strictly)
        cls.p = subprocess.run([os.path.join(t.BIN, "checkPolyMesh"), "-case", cls.case, "-json", cls.json],
                               capture_output=True)
        with open(cls.json, "rb") as f:
            cls.raw = f.read()

    def test_checkPolyMesh_read_the_edited_mesh(self):
        self.assertIn(self.p.returncode, (0, 1), self.p.stderr)
        self.assertIn(b"Wrote " + self.json.encode(), self.p.stdout)
        self.assertIn(NAMES["walls"], self.p.stdout)

    def test_json_parses_strictly_as_utf8(self):
        text = self.raw.decode("utf-8")  # raises on a byte that is not UTF-8
        data = json.loads(text)  # strict: raises on a raw control character in a string
        self.assertEqual(data["ok"], self.p.returncode == 0)
        for c in self.raw:
            self.assertFalse(c < 0x20 and c not in b"\n", "raw control character %#x in the JSON" % c)

    def test_names_come_back(self):
        data = json.loads(self.raw.decode("utf-8"))
        self.assertEqual([p["name"] for p in data["patches"]], [expected(n) for n in NAMES.values()])
        self.assertEqual([p["type"] for p in data["patches"]], ["patch"] * 3)
        self.assertEqual([p["faces"] for p in data["patches"]], self.patchFaces)
        self.assertEqual(data["cellZones"], [{"name": expected(CELL_ZONE), "cells": self.nCells}])
        self.assertEqual(data["faceZones"], [{"name": expected(FACE_ZONE), "faces": 2}])
        self.assertIn("\ufffd", data["patches"][2]["name"])


if __name__ == "__main__":
    t.main()
