"""Issue 20: installed and copied like an OpenFOAM tool.

`cmake --install` into a fresh prefix, and the Debian package (`cpack -G DEB`, unpacked with
`dpkg -x` into a scratch root), each give a tree that works on its own: the installed cube
tutorial, copied into a temporary directory outside the checkout, runs its Allrun to its RESULT
lines in an environment holding nothing but PATH = <prefix>/bin and the system's (no checkout
sourced, no POLYDUAL_* variable; OpenFOAM's environment the tutorial sources itself), and its
Allclean returns the copy to the installed original byte for byte. Small -size and -maxIter
keep it quick (the full tutorial runs in test_tutorials.py)."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import pdtest as t

CMAKE = os.environ.get("POLYDUAL_CMAKE", "cmake")
CPACK = os.environ.get("POLYDUAL_CPACK", "cpack")
SYSTEM_PATH = "/usr/bin:/bin"
CUBE_ARGS = ["-size", "0.25", "-maxIter", "20"]
RESULT = re.compile(r"^RESULT (tet|poly|hex) cells=(\d+) iterations=(\S+)$", re.M)


def clean_env(path, **extra):
    """Nothing of this test run's environment: PATH, a HOME, a locale."""
    home = tempfile.mkdtemp(prefix="polyDual-home-")
    return dict({"PATH": path, "HOME": home, "LANG": "C.UTF-8"}, **extra)


class InstalledTree:
    """Shared checks of an installed prefix (a mixin: PREFIX is set by setUpClass)."""
    PREFIX = None

    def test_layout(self):
        p = self.PREFIX
        for exe in ("bin/polyDual", "bin/checkPolyMesh", "etc/openfoam-env",
                    "share/polyDual/tutorials/cube/Allrun", "share/polyDual/tutorials/cube/Allclean",
                    "share/polyDual/tutorials/cylinder/Allrun", "share/polyDual/tutorials/cylinder/Allclean"):
            self.assertTrue(os.access(os.path.join(p, exe), os.X_OK), exe)
        for f in ("etc/bashrc", "share/man/man1/polyDual.1", "share/man/man1/checkPolyMesh.1",
                  "share/polyDual/tutorials/README.md", "share/polyDual/tutorials/cube/cube.geo",
                  "share/polyDual/tutorials/cube/system/controlDict"):
            self.assertTrue(os.path.isfile(os.path.join(p, f)), f)
        tutorials = os.path.join(p, "share", "polyDual", "tutorials")
        for d, dirs, files in os.walk(tutorials):
            for name in dirs + files:  # nothing an Allrun writes
                self.assertNotRegex(name, r"^(tet|poly|hex|run|results|log\..*|.*\.msh)$",
                                    os.path.join(d, name))

    def test_no_script_or_page_points_into_the_checkout(self):
        for d, _, files in os.walk(self.PREFIX):
            for name in files:
                with open(os.path.join(d, name), "rb") as f:
                    data = f.read()
                if not data.startswith(b"\x7fELF"):  # the binaries may name their sources
                    self.assertNotIn(t.ROOT.encode(), data, os.path.join(d, name))

    def test_bashrc_puts_bin_on_path(self):
        p = self.PREFIX
        script = ("source %s/etc/bashrc; source %s/etc/bashrc; echo \"$POLYDUAL_DIR\"; "
                  "echo \"$POLYDUAL_TUTORIALS\"; command -v polyDual; command -v checkPolyMesh; "
                  "echo \"$PATH\"; polyDual -version" % (p, p))
        out = t.run(["bash", "-c", script], env=clean_env(SYSTEM_PATH)).stdout.split("\n")
        self.assertEqual(out[0], p)
        self.assertEqual(out[1], os.path.join(p, "share", "polyDual", "tutorials"))
        self.assertEqual(out[2:4], [os.path.join(p, "bin", "polyDual"), os.path.join(p, "bin", "checkPolyMesh")])
        self.assertEqual(out[4], os.path.join(p, "bin") + ":" + SYSTEM_PATH)  # once, however often sourced
        self.assertEqual(out[5], t.run([os.path.join(t.BIN, "polyDual"), "-version"]).stdout.strip())

    def test_cube_tutorial_from_a_copy_with_only_path(self):
        self.assertIsNone(shutil.which("polyDual", path=SYSTEM_PATH), "a polyDual on the system PATH")
        installed = os.path.join(self.PREFIX, "share", "polyDual", "tutorials", "cube")
        run = tempfile.mkdtemp(prefix="polyDual-run-")  # outside the checkout
        self.addCleanup(shutil.rmtree, run, True)
        case = os.path.join(run, "cube")
        shutil.copytree(installed, case, symlinks=True)
        env = clean_env(os.path.join(self.PREFIX, "bin") + ":" + SYSTEM_PATH)
        self.assertFalse([k for k in env if k.startswith("POLYDUAL") or k.startswith("FOAM") or k.startswith("WM_")])
        p = t.run(["bash", "-c", "cd %s && ./Allrun %s" % (case, " ".join(CUBE_ARGS))], env=env, timeout=600)
        results = {m.group(1): (int(m.group(2)), m.group(3)) for m in RESULT.finditer(p.stdout)}
        self.assertEqual(set(results), {"tet", "poly", "hex"}, p.stdout[-3000:] + p.stderr[-3000:])
        self.assertEqual(results["hex"][0], 1331)
        self.assertGreater(results["tet"][0], results["poly"][0])
        self.assertGreater(results["poly"][0], 0)
        with open(os.path.join(case, "poly", "log.polyDual")) as f:
            self.assertIn("Summary", f.read())
        with open(os.path.join(case, "poly", "log.checkMesh")) as f:
            self.assertIn("\nMesh OK.", f.read())
        with open(os.path.join(case, "results", "results.md")) as f:
            self.assertIn(RESULT.search(p.stdout).group(0), f.read())
        self.assertNotEqual(t.tree_snapshot(case), t.tree_snapshot(installed))
        t.run(["bash", "-c", "cd %s && ./Allclean" % case], env=env)
        self.assertEqual(t.tree_snapshot(case), t.tree_snapshot(installed), "Allclean left the copy changed")

    def test_copy_without_polyDual_on_path_says_so(self):
        """The control: the same copy with only the system's PATH finds no polyDual (nothing
        falls back to the checkout or to the prefix it was copied from)."""
        run = tempfile.mkdtemp(prefix="polyDual-run-")
        self.addCleanup(shutil.rmtree, run, True)
        case = os.path.join(run, "cube")
        shutil.copytree(os.path.join(self.PREFIX, "share", "polyDual", "tutorials", "cube"), case)
        p = t.run(["bash", "-c", "cd %s && ./Allrun %s" % (case, " ".join(CUBE_ARGS))],
                  env=clean_env(SYSTEM_PATH), check=False)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("Allrun: polyDual not found", p.stderr)


class CMakeInstall(InstalledTree, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="polyDual-install-")
        cls.PREFIX = os.path.join(cls.tmp, "prefix")
        t.run([CMAKE, "--install", t.BIN, "--prefix", cls.PREFIX])

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, True)

    def test_man_pages_are_the_build_trees(self):
        for name in ("polyDual", "checkPolyMesh"):
            with open(os.path.join(self.PREFIX, "share", "man", "man1", name + ".1")) as a, \
                    open(os.path.join(t.BIN, "man", name + ".1")) as b:
                self.assertEqual(a.read(), b.read())


class DebianPackage(InstalledTree, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="polyDual-deb-")
        t.run([CPACK, "-G", "DEB", "--config", os.path.join(t.BIN, "CPackConfig.cmake"),
               "-B", os.path.join(cls.tmp, "package")], cwd=cls.tmp)
        debs = [f for f in os.listdir(os.path.join(cls.tmp, "package")) if f.endswith(".deb")]
        assert len(debs) == 1, debs
        cls.deb = os.path.join(cls.tmp, "package", debs[0])
        cls.root = os.path.join(cls.tmp, "root")
        t.run(["dpkg", "-x", cls.deb, cls.root])  # dpkg's unpacking, as root or not
        cls.PREFIX = os.path.join(cls.root, "opt", "polyDual")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, True)

    def field(self, name):
        return t.run(["dpkg-deb", "-f", self.deb, name]).stdout.strip()

    def test_control_fields(self):
        self.assertEqual(self.field("Package"), "polydual")
        self.assertEqual(self.field("Version"), t.run([os.path.join(t.BIN, "polyDual"), "-version"]).stdout.split()[1])
        self.assertEqual(self.field("Architecture"), t.run(["dpkg", "--print-architecture"]).stdout.strip())
        depends = self.field("Depends")
        needed = self.packages_of_loaded_libraries()
        self.assertIn("libc6", needed)
        for package in needed:
            self.assertRegex(depends, r"(^|, )%s \(>= " % re.escape(package), depends)
        suggests = [s.strip() for s in self.field("Suggests").split(",")]
        for tool in ("openfoam", "gmsh", "python3-netgen"):
            self.assertIn(tool, suggests)

    def packages_of_loaded_libraries(self):
        """The Debian packages of the shared libraries the packaged executables load (ldd):
        libc6 and METIS's with the runtime linked in (POLYDUAL_STATIC_RUNTIME), more without."""
        packages = set()
        for name in ("polyDual", "checkPolyMesh"):
            listing = t.run(["ldd", os.path.join(self.PREFIX, "bin", name)]).stdout
            for m in re.finditer(r"=> (/\S+) \(", listing):
                path = m.group(1)
                for candidate in (path, os.path.realpath(path), "/usr" + path):
                    q = t.run(["dpkg", "-S", candidate], check=False)
                    if q.returncode == 0:
                        packages.add(q.stdout.split(":")[0])
                        break
                else:
                    self.fail("no installed package ships " + path)
        return packages

    def test_dependencies_are_satisfied_on_this_system(self):
        """Every Depends entry names a package installed here at a version it accepts."""
        for entry in self.field("Depends").split(","):
            ok = []
            for alternative in entry.split("|"):
                m = re.fullmatch(r"\s*([\w.+-]+)(?: \((\S+) (\S+)\))?\s*", alternative)
                self.assertTrue(m, alternative)
                q = t.run(["dpkg-query", "-W", "-f", "${Status} ${Version}", m.group(1)], check=False)
                if q.returncode != 0 or not q.stdout.startswith("install ok installed"):
                    continue
                installed = q.stdout.split()[-1]
                ok.append(not m.group(2) or subprocess.run(
                    ["dpkg", "--compare-versions", installed, m.group(2), m.group(3)]).returncode == 0)
            self.assertTrue(any(ok), "unsatisfied dependency: " + entry)

    def test_everything_under_opt(self):
        listing = t.run(["dpkg-deb", "-c", self.deb]).stdout
        paths = [line.split()[5] for line in listing.splitlines()]
        self.assertTrue(paths)
        for path in paths:
            self.assertTrue(path in ("./", "./opt/") or path.startswith("./opt/polyDual/"), path)


if __name__ == "__main__":
    t.main()
