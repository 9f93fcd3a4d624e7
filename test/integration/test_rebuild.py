"""Issue 20: a build cannot clash with a run. ./Allwmake replaces platforms/bin/polyDual while a
polyDual started from there is running: etc/install-binaries writes a temporary file beside it
and renames it into place, so the copy neither fails ("Text file busy", which a plain cp gives:
checked first, as the control) nor disturbs the running program, which keeps its old file and
finishes normally.

The running polyDual is held at a known point without a big mesh: its case's
system/polyDualDict is a FIFO, which it reads (and blocks on) before reading the mesh; the test
writes the dictionary's end after the rebuild. The rebuild is the real Allwmake in a scratch copy of its
scripts, with a stand-in for cmake on PATH whose --build puts new binaries in build/ (compiling
is not what is tested, and the build tree of this test run must stay as it is)."""
import os
import shutil
import stat
import subprocess
import tempfile
import time
import unittest

import pdtest as t

FAKE_CMAKE = """#!/usr/bin/env bash
# Stands in for cmake: configuring does nothing; --build DIR makes DIR/polyDual and
# DIR/checkPolyMesh, the real ones with a marker appended (an ELF runs with trailing bytes).
if [[ "${1:-}" == --build ]]; then
    mkdir -p "$2"
    for app in polyDual checkPolyMesh; do
        cp %(bin)s/$app "$2/$app"
        printf 'rebuilt' >> "$2/$app"
    done
fi
"""


def hold(proc, fifo, timeout=30):
    """Waits until proc opens the FIFO to read, and opens its writing end, returned: proc then
    blocks reading it until the test writes and closes (a reader blocked in open() already
    counts, so the non-blocking open for writing succeeds from then on)."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc.poll() is not None:
            raise AssertionError("polyDual ended early: %s" % (proc.communicate(),))
        try:
            return os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
        except OSError:
            time.sleep(0.05)
    raise AssertionError("polyDual never opened %s" % fifo)


class RebuildWhileRunning(unittest.TestCase):
    def setUp(self):
        self.open_fds = set()
        self.tmp = tempfile.mkdtemp(prefix="polyDual-rebuild-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        # a scratch "checkout": Allwmake and its copy step, and a platforms/bin with a polyDual
        self.checkout = os.path.join(self.tmp, "checkout")
        os.makedirs(os.path.join(self.checkout, "etc"))
        shutil.copy2(os.path.join(t.ROOT, "Allwmake"), self.checkout)
        shutil.copy2(os.path.join(t.ROOT, "etc", "install-binaries"), os.path.join(self.checkout, "etc"))
        self.platforms = os.path.join(self.checkout, "platforms", "bin")
        t.run([os.path.join(t.ROOT, "etc", "install-binaries"), self.platforms,
               os.path.join(t.BIN, "polyDual"), os.path.join(t.BIN, "checkPolyMesh")])
        self.fakebin = os.path.join(self.tmp, "fakebin")
        os.makedirs(self.fakebin)
        with open(os.path.join(self.fakebin, "cmake"), "w") as f:
            f.write(FAKE_CMAKE % {"bin": t.BIN})
        os.chmod(os.path.join(self.fakebin, "cmake"), 0o755)
        self.mesh = t.cached_gmsh("rebuild_cube.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.3")

    def start_held_polyDual(self):
        """platforms/bin/polyDual on the cube, held in the open() of its polyDualDict FIFO."""
        case = os.path.join(self.tmp, "case")
        os.makedirs(os.path.join(case, "system"))
        fifo = os.path.join(case, "system", "polyDualDict")
        os.mkfifo(fifo)
        proc = subprocess.Popen([os.path.join(self.platforms, "polyDual"), self.mesh, "-case", case],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.addCleanup(lambda: proc.poll() is None and proc.kill())
        writer = hold(proc, fifo)
        self.addCleanup(lambda: os.close(writer) if writer in self.open_fds else None)
        self.open_fds.add(writer)
        return proc, case, writer

    def release(self, proc, writer):
        os.write(writer, b"// no settings\n")
        os.close(writer)
        self.open_fds.discard(writer)
        out, err = proc.communicate(timeout=120)
        return proc.returncode, out, err

    def test_plain_cp_onto_the_running_binary_fails(self):
        """The control: the clash the atomic copy avoids is real here."""
        proc, _, writer = self.start_held_polyDual()
        p = t.run(["cp", os.path.join(t.BIN, "polyDual"), os.path.join(self.platforms, "polyDual")], check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("Text file busy", p.stderr)
        self.assertEqual(self.release(proc, writer)[0], 0)

    def test_allwmake_while_polyDual_runs(self):
        old = os.stat(os.path.join(self.platforms, "polyDual"))
        proc, case, writer = self.start_held_polyDual()
        env = dict(os.environ, PATH=self.fakebin + ":" + os.environ["PATH"])
        p = t.run([os.path.join(self.checkout, "Allwmake"), "-notest"], env=env)
        self.assertIn("Allwmake: built Release in build", p.stdout)
        for app in ("polyDual", "checkPolyMesh"):
            path = os.path.join(self.platforms, app)
            with open(path, "rb") as f:
                self.assertTrue(f.read().endswith(b"rebuilt"), app + " not replaced")
            self.assertEqual(stat.S_IMODE(os.stat(path).st_mode), 0o755)
        self.assertEqual(sorted(os.listdir(self.platforms)), ["checkPolyMesh", "polyDual"])  # no temporaries
        self.assertNotEqual(os.stat(os.path.join(self.platforms, "polyDual")).st_ino, old.st_ino)
        # the running program still runs its own, old file (now unlinked) ...
        self.assertTrue(os.readlink("/proc/%d/exe" % proc.pid).endswith(" (deleted)"))
        # ... and finishes its job
        rc, out, err = self.release(proc, writer)
        self.assertEqual(rc, 0, out + err)
        self.assertIn("Summary", out)
        self.assertTrue(os.path.exists(os.path.join(case, "constant", "polyMesh", "faces")))
        # the new binary runs
        p = t.run([os.path.join(self.platforms, "polyDual"), "-version"])
        self.assertTrue(p.stdout.startswith("polyDual "))

    def test_install_binaries_leaves_no_temporary_when_a_copy_fails(self):
        p = t.run([os.path.join(t.ROOT, "etc", "install-binaries"), self.platforms,
                   os.path.join(self.tmp, "no-such-binary")], check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertEqual(sorted(os.listdir(self.platforms)), ["checkPolyMesh", "polyDual"])


if __name__ == "__main__":
    t.main()
