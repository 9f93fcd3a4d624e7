#!/usr/bin/env python3
"""Writes a man page (roff, section 1) from an application's -help and -version output, at
build time, so the page says what -help says and cannot drift from it:

    help2man.py BINARY SUMMARY OUT

The -help layout it reads is applications/common/help.cpp's: "Usage: ..." line, description
paragraphs, "Options:" with "  -name <arg>  description" rows (continuation lines indented),
further paragraphs, and "Exit status:" with "  N  meaning" rows."""
import re
import subprocess
import sys


def roff(text):
    """Text as roff: backslashes, dashes and line-leading control characters escaped."""
    text = text.replace("\\", "\\e").replace("-", "\\-")
    return "\\&" + text if text[:1] in (".", "'") else text


def parse(help_text):
    """(usage, description paragraphs, [(option, description)], notes, [(status, meaning)])."""
    lines = help_text.rstrip("\n").split("\n")
    m = re.match(r"Usage: (.*)$", lines[0])
    if not m:
        raise SystemExit("help2man.py: -help does not start with 'Usage:'")
    usage, section = m.group(1), "description"
    paragraphs, options, notes, statuses = [[]], [], [[]], []
    for line in lines[1:]:
        if line == "Options:":
            section = "options"
        elif line == "Exit status:":
            section = "status"
        elif section == "description":
            if line:
                paragraphs[-1].append(line)
            elif paragraphs[-1]:
                paragraphs.append([])
        elif section in ("options", "notes") and re.match(r"  -\S", line):
            section = "options"
            name, _, rest = line.strip().partition("  ")
            options.append([name.strip(), rest.strip()])
        elif section == "options" and line.startswith("   "):
            options[-1][1] = (options[-1][1] + " " + line.strip()).strip()
        elif section in ("options", "notes") and line:
            section = "notes"
            notes[-1].append(line)
        elif section == "notes" and not line and notes[-1]:
            notes.append([])
        elif section == "status" and re.match(r"  \d+  ", line):
            status, _, meaning = line.strip().partition("  ")
            statuses.append([status, meaning.strip()])
        elif section == "status" and line.startswith("   "):
            statuses[-1][1] += " " + line.strip()
    join = lambda groups: [" ".join(g) for g in groups if g]
    return usage, join(paragraphs), options, join(notes), statuses


def man_page(help_text, version, summary):
    usage, paragraphs, options, notes, statuses = parse(help_text)
    name = usage.split()[0]
    out = ['.TH %s 1 "" "%s" "User Commands"' % (name.upper(), roff(version)),
           ".SH NAME", "%s \\- %s" % (name, roff(summary)),
           ".SH SYNOPSIS", ".B %s" % name, roff(usage[len(name):].strip()),
           ".SH DESCRIPTION"]
    for i, p in enumerate(paragraphs):
        out += ([".PP"] if i else []) + [roff(p)]
    out.append(".SH OPTIONS")
    for option, description in options:
        out += [".TP", ".B %s" % roff(option), roff(description)]
    for p in notes:
        out += [".PP", roff(p)]
    if statuses:
        out.append(".SH EXIT STATUS")
        for status, meaning in statuses:
            out += [".TP", ".B %s" % status, roff(meaning)]
    out += [".SH VERSION", roff(version)]
    return "\n".join(out) + "\n"


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    binary, summary, out = sys.argv[1:]
    help_text = subprocess.run([binary, "-help"], check=True, capture_output=True, text=True).stdout
    version = subprocess.run([binary, "-version"], check=True, capture_output=True, text=True).stdout.strip()
    page = man_page(help_text, version, summary)
    with open(out, "w") as f:
        f.write(page)


if __name__ == "__main__":
    main()
