#!/usr/bin/python3
"""Issue 22: threads that never cost time. polyDual's summary reports the threads it runs with
("threads N" on its time line); these are the cores the process may use (its affinity mask, a
cgroup CPU quota) unless OMP_NUM_THREADS says otherwise, and the OpenMP threads wait passively
(libgomp's spin count 0) unless the user chose a wait policy. Whatever the thread count, the
output is the same, byte for byte. No timing here: bench/busy_bench.py measures the time.
"""
import filecmp
import os
import re
import shutil
import unittest

import pdtest as t


def threads_of(stdout):
    m = re.search(r"^\s*time [0-9.]+ s, peak memory [0-9.]+ MB, threads (\d+)$", stdout, re.M)
    assert m, "no thread count in the summary:\n" + stdout
    return int(m.group(1))


def cgroup_dirs(version):
    """This process's cgroup directory and its ancestors' in the v2 hierarchy (version 2) or the
    v1 hierarchy holding the cpu controller (version 1), from /proc/self/cgroup and mountinfo."""
    with open("/proc/self/cgroup") as f:
        lines = f.read().splitlines()
    path = None
    for line in lines:
        hid, controllers, rest = line.split(":", 2)
        if (version == 2 and hid == "0" and controllers == "") or (version == 1 and "cpu" in controllers.split(",")):
            path = rest
            break
    with open("/proc/self/mountinfo") as f:
        mounts = [line.split() for line in f.read().splitlines()]
    mount = None
    for words in mounts:
        kind, options = words[words.index("-") + 1], words[-1].split(",")
        if (version == 2 and kind == "cgroup2") or (version == 1 and kind == "cgroup" and "cpu" in options):
            mount = (words[3], words[4])
            break
    if path is None or mount is None:
        return []
    root, point = mount
    if root != "/":
        path = path[len(root):] if path.startswith(root) else ""
    dirs = []
    while True:
        path = path.rstrip("/")
        dirs.append(point + path)
        if path == "":
            return dirs
        path = os.path.dirname(path)


def quota_cores():
    """The cgroup CPU quota of this process in whole cores, rounded down (0: none), read here
    independently of polyDual: the tightest along its cgroup's path, v2 cpu.max or v1 CFS."""
    def read(path):
        try:
            with open(path) as f:
                return f.read().split()
        except OSError:
            return None

    limits = []
    for d in cgroup_dirs(2):
        words = read(os.path.join(d, "cpu.max"))
        if words and words[0] != "max":
            limits.append((int(words[0]), int(words[1])))
    for d in cgroup_dirs(1):
        quota, period = read(os.path.join(d, "cpu.cfs_quota_us")), read(os.path.join(d, "cpu.cfs_period_us"))
        if quota and period and int(quota[0]) > 0:
            limits.append((int(quota[0]), int(period[0])))
    cores = [max(1, q // p) for q, p in limits if q > 0 and p > 0]
    return min(cores) if cores else 0


class ThreadCap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = t.workdir("thread_cap")
        # ~180k tets: big enough that the loops pass the grain size and the dual runs on more
        # than one thread (one per 50k cells, dual/buildPartitionedDual.cpp).
        cls.mesh = t.cached_gmsh("cube_0.03.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.03",
                                 "-format", "msh22")
        cls.small = t.cached_gmsh("cube_0.1.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.1",
                                  "-format", "msh22")
        cls.base_env = {k: v for k, v in os.environ.items()
                        if k not in ("OMP_NUM_THREADS", "OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OMP_DISPLAY_ENV")}

    def run_polyDual(self, source, case, env=None, cpus=None):
        cmd = [os.path.join(t.BIN, "polyDual"), source, "-case", case, "-quiet"]
        if cpus is not None:
            if not shutil.which("taskset"):
                self.skipTest("taskset not installed")
            cmd = ["taskset", "-c", cpus] + cmd
        return t.run(cmd, env=dict(self.base_env, **(env or {})))

    def test_threads_are_the_usable_cores(self):
        p = self.run_polyDual(self.small, os.path.join(self.work, "default"))
        cores = len(os.sched_getaffinity(0))
        quota = quota_cores()
        self.assertEqual(threads_of(p.stdout), min(cores, quota) if quota else cores)

    def test_one_cpu_means_one_thread(self):
        p = self.run_polyDual(self.small, os.path.join(self.work, "one_cpu"), cpus="0")
        self.assertEqual(threads_of(p.stdout), 1)

    def test_omp_num_threads_wins(self):
        # The user's choice, even above the cores the process may use.
        for n in (1, 3):
            p = self.run_polyDual(self.small, os.path.join(self.work, "omp_%d" % n), env={"OMP_NUM_THREADS": str(n)},
                                  cpus="0")
            self.assertEqual(threads_of(p.stdout), n)

    def test_waits_are_passive_unless_the_user_chose(self):
        # libgomp prints its settings at start-up (twice: before and after polyDual's
        # re-execution); the last block is what the run used.
        def spin_count(env):
            p = self.run_polyDual(self.small, os.path.join(self.work, "waits"), env=dict(env, OMP_DISPLAY_ENV="VERBOSE"))
            counts = re.findall(r"GOMP_SPINCOUNT = '(\d+)'", p.stderr)
            if not counts:
                self.skipTest("not libgomp: no GOMP_SPINCOUNT in OMP_DISPLAY_ENV's report")
            return int(counts[-1])

        self.assertEqual(spin_count({}), 0)
        self.assertGreater(spin_count({"OMP_WAIT_POLICY": "ACTIVE"}), 0)
        self.assertEqual(spin_count({"GOMP_SPINCOUNT": "1234"}), 1234)

    def test_same_output_for_any_thread_count(self):
        variants = {"omp1": ({"OMP_NUM_THREADS": "1"}, None), "omp2": ({"OMP_NUM_THREADS": "2"}, None),
                    "omp4": ({"OMP_NUM_THREADS": "4"}, None), "default": ({}, None), "one_cpu": ({}, "0"),
                    "active": ({"OMP_WAIT_POLICY": "ACTIVE"}, None)}
        cases = {}
        for name, (env, cpus) in variants.items():
            case = os.path.join(self.work, "same_" + name)
            p = self.run_polyDual(self.mesh, case, env=env, cpus=cpus)
            if name == "omp4":
                self.assertEqual(threads_of(p.stdout), 4)
            cases[name] = os.path.join(case, "constant", "polyMesh")
        files = sorted(os.listdir(cases["omp1"]))
        self.assertIn("faces", files)
        for name, mesh in cases.items():
            self.assertEqual(sorted(os.listdir(mesh)), files, name)
            for f in files:
                self.assertTrue(filecmp.cmp(os.path.join(cases["omp1"], f), os.path.join(mesh, f), shallow=False),
                                "%s: %s differs from one thread's" % (name, f))


if __name__ == "__main__":
    unittest.main()
