"""Issue 20: help in OpenFOAM's form. -help lists single-dash options (-case <dir>), sorted, with
the exit statuses; the double-dash spellings still parse; -version prints the project version
and the git commit the binary was built from (cmake/version.cmake; "unknown" outside git); the
man pages generated from -help (cmake/help2man.py) say what -help says, rendered by groff as a
reader sees them."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import pdtest as t

APPS = ("polyDual", "checkPolyMesh")
CMAKE = os.environ.get("POLYDUAL_CMAKE", "cmake")


def project_version():
    with open(os.path.join(t.ROOT, "CMakeLists.txt")) as f:
        return re.search(r"project\(polyDual VERSION ([\d.]+)", f.read()).group(1)


def app(name, *args, check=True):
    return t.run([os.path.join(t.BIN, name)] + list(args), check=check)


def words(text):
    return text.split()


def help_sections(text):
    """-help as {"description": words, "options": {name: words}, "status": {code: words}}."""
    lines = text.rstrip("\n").split("\n")
    out = {"usage": lines[0], "description": [], "options": {}, "status": {}, "notes": []}
    section, current = "description", None
    for line in lines[1:]:
        if line in ("Options:", "Exit status:"):
            section = line
        elif section == "description":
            out["description"] += words(line)
        elif section == "Options:" and re.match(r"  -\S", line):
            name, _, rest = line.strip().partition("  ")
            current = out["options"][name] = words(rest)
        elif section == "Options:" and line.startswith("   "):
            current += words(line)
        elif section == "Options:" and line:
            out["notes"] += words(line)
        elif section == "Exit status:" and re.match(r"  \d+  ", line):
            code, _, rest = line.strip().partition("  ")
            current = out["status"][code] = words(rest)
        elif section == "Exit status:":
            current += words(line)
    return out


def render_man(page):
    """The man page as groff renders it for a terminal (ASCII, no hyphenation, wide lines)."""
    p = t.run(["groff", "-man", "-Tascii", "-P-cbou", "-rHY=0", "-rLL=300n", "-ww", page])
    return p.stdout, p.stderr


def man_sections(text):
    """A rendered man page as {"SECTION": [lines]} (section headings in column 0)."""
    sections, name = {}, None
    for line in text.split("\n"):
        if re.match(r"^[A-Z][A-Z ]+$", line):
            name = line.strip()
            sections[name] = []
        elif name and line[:1] == " ":  # (the page footer is not indented)
            sections[name].append(line)
    return sections


class Help(unittest.TestCase):
    def test_help_lists_single_dash_options_and_exit_statuses(self):
        for name in APPS:
            out = app(name, "-help").stdout
            h = help_sections(out)
            self.assertEqual(h["usage"].split()[:2], ["Usage:", name])
            self.assertIn("-help", h["options"])
            self.assertIn("-version", h["options"])
            self.assertIn("-case <dir>", h["options"])
            for option in h["options"]:
                self.assertRegex(option, r"^-[a-zA-Z]\w*( <[\w|]+>| \[<[\w|]+>\])?$")
            # no double-dash spelling is shown, except the one sentence saying they are accepted
            self.assertEqual([line for line in out.split("\n") if "--" in line],
                             ["Double-dash spellings (--case <dir>) are accepted too."])
            keys = [o.lower() for o in h["options"]]
            self.assertEqual(keys, sorted(keys), "options sorted by name, as OpenFOAM lists them")
            for line in out.split("\n"):
                self.assertLessEqual(len(line), 80, line)
        self.assertEqual(sorted(help_sections(app("polyDual", "-help").stdout)["status"]), ["0", "1", "2", "3"])
        self.assertEqual(sorted(help_sections(app("checkPolyMesh", "-help").stdout)["status"]), ["0", "1", "2"])

    def test_every_spelling_of_help_prints_the_same(self):
        for name in APPS:
            ref = app(name, "-help").stdout
            for spelling in ("-h", "--help"):
                self.assertEqual(app(name, spelling).stdout, ref, spelling)

    def test_options_parse_with_one_dash_and_with_two(self):
        mesh = t.cached_gmsh("help_cube.msh", os.path.join(t.GEOMETRY, "cube.geo"), "-setnumber", "size", "0.5")
        for dashes in ("-", "--"):
            case = t.workdir("help/case%d" % len(dashes))
            t.polyDual(mesh, dashes + "case", case, dashes + "format", "ascii", dashes + "noDual", dashes + "quiet")
            with open(os.path.join(case, "constant", "polyMesh", "owner"), "rb") as f:
                self.assertRegex(f.read(1000), rb"format\s+ascii;")
            p = t.checkPolyMesh(dashes + "case", case, dashes + "json", os.path.join(case, "check.json"))
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertTrue(os.path.exists(os.path.join(case, "check.json")))

    def test_bad_usage_exits_2_and_points_at_single_dash_help(self):
        for name in APPS:
            p = app(name, "-noSuchOption", check=False)
            self.assertEqual(p.returncode, 2)
            self.assertIn("(see %s -help)" % name, p.stderr)


class Version(unittest.TestCase):
    def test_version_names_the_project_version_and_the_commit(self):
        head = t.run(["git", "-C", t.ROOT, "rev-parse", "--short=12", "HEAD"], check=False)
        for name in APPS:
            out = app(name, "-version").stdout
            m = re.fullmatch(r"(\S+) (\S+) \(git (\S+)\)\n", out)
            self.assertTrue(m, out)
            self.assertEqual(m.group(1), name)
            self.assertEqual(m.group(2), project_version())
            if head.returncode == 0:  # built from this checkout (Alltest builds first)
                self.assertRegex(m.group(3), "^%s(-dirty)?$" % head.stdout.strip())
            self.assertEqual(app(name, "--version").stdout, out)

    def test_version_script_outside_git(self):
        """cmake/version.cmake in a source tree that is no git checkout: "unknown", or the
        commit a packager passes (POLYDUAL_GIT_COMMIT)."""
        with tempfile.TemporaryDirectory() as d:
            for extra, commit in (([], "unknown"), (["-DGIT_COMMIT=abc123def456"], "abc123def456")):
                out = os.path.join(d, "v.cpp")
                t.run([CMAKE, "-DSOURCE_DIR=" + d, "-DOUT=" + out, "-DVERSION=9.8"] + extra + ["-P",
                      os.path.join(t.ROOT, "cmake", "version.cmake")], cwd=d)
                with open(out) as f:
                    text = f.read()
                self.assertIn('polyDualVersion = "9.8";', text)
                self.assertIn('polyDualGitCommit = "%s";' % commit, text)


@unittest.skipUnless(shutil.which("groff"), "groff (groff-base) not installed")
class ManPages(unittest.TestCase):
    """The build tree's man/<app>.1 (what cmake --install puts in share/man/man1)."""

    def test_man_page_says_what_help_says(self):
        for name in APPS:
            page = os.path.join(t.BIN, "man", name + ".1")
            text, warnings = render_man(page)
            self.assertEqual(warnings, "", "groff warnings on %s" % page)
            h = help_sections(app(name, "-help").stdout)
            s = man_sections(text)
            self.assertEqual(list(s)[:5], ["NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "EXIT STATUS"])
            self.assertEqual(words(" ".join(s["SYNOPSIS"])), h["usage"].split()[1:])
            self.assertEqual(words(" ".join(s["DESCRIPTION"])), h["description"])
            # OPTIONS: each option at the left margin + 7, its description indented below
            options, current, notes = {}, None, []
            for line in s["OPTIONS"]:
                m = re.match(r"^ {7}(-\w+(?: <[^>]+>| \[<[^>]+>\])?)(?:\s+(.*))?$", line)
                if m:  # the option; its description below it, or beside it when it is short
                    current = options[m.group(1)] = words(m.group(2) or "")
                elif line.startswith(" " * 14) and current is not None:
                    current += words(line)
                elif line.strip():
                    current = None
                    notes += words(line)
            self.assertEqual(options, h["options"])
            self.assertEqual(notes, h["notes"])
            status, current = {}, None
            for line in s["EXIT STATUS"]:
                m = re.match(r"^ {7}(\d+)\s*(.*)$", line)
                if m:
                    current = status[m.group(1)] = words(m.group(2))
                elif line.strip():
                    current += words(line)
            self.assertEqual(status, h["status"])
            self.assertEqual(words(" ".join(s["VERSION"])), words(app(name, "-version").stdout))


if __name__ == "__main__":
    t.main()
