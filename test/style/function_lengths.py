#!/usr/bin/python3
"""Lists the functions of src/ and applications/ longer than a limit (default 150 lines) and
exits 1 when there is one: a function that does not fit on two screens is several functions.

The sources are clang-formatted with Allman braces, so a function body is a `{` line at the
indentation of its signature, closed by a `}` line at the same indentation. Lambdas inside a
function count towards it. Types' and namespaces' bodies are not functions.

    /usr/bin/python3 test/style/function_lengths.py [--limit N] [--all]
"""
import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NOT_FUNCTION = re.compile(r"^\s*(namespace|struct|class|enum|union|extern)\b|=\s*$|^\s*(template\s*<.*>\s*)?(struct|class)\b")


def functions(path):
    """(name line, first line, length) of every function body in the file."""
    with open(path) as f:
        lines = f.read().split("\n")
    out = []
    for i, line in enumerate(lines):
        m = re.fullmatch(r"( *)\{", line)
        if not m or i == 0:
            continue
        indent = m.group(1)
        # The signature: the nearest non-blank lines above at the same indentation.
        j = i - 1
        while j >= 0 and not lines[j].strip():
            j -= 1
        k = j
        # Continuation lines of the signature are indented further.
        while k > 0 and lines[k].startswith(indent + " ") and lines[k - 1].strip():
            k -= 1
        while k > 0 and lines[k - 1].startswith(indent) and not lines[k - 1][len(indent):len(indent) + 1].isspace() \
                and lines[k - 1].strip() and not lines[k - 1].rstrip().endswith((";", "}", "{")) \
                and not lines[k - 1].strip().startswith(("//", "#")):
            k -= 1
        signature = " ".join(l.strip() for l in lines[k:j + 1])
        if "(" not in signature or NOT_FUNCTION.search(lines[k]) or signature.startswith(("//", "#")):
            continue
        if re.match(r"^(if|for|while|switch|catch|else|do|try)\b", signature):
            continue
        end = i + 1
        while end < len(lines) and not lines[end].startswith(indent + "}"):
            end += 1
        out.append((signature[:90], k + 1, end - k + 1))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=150)
    ap.add_argument("--all", action="store_true", help="list every function over 60 lines")
    a = ap.parse_args()
    long_ones = []
    for top in ("src", "applications"):
        for root, _, names in os.walk(os.path.join(ROOT, top)):
            for n in sorted(names):
                if n.endswith((".cpp", ".hpp")):
                    path = os.path.join(root, n)
                    for sig, first, length in functions(path):
                        if length > (60 if a.all else a.limit):
                            long_ones.append((length, os.path.relpath(path, ROOT), first, sig))
    for length, path, first, sig in sorted(long_ones, reverse=True):
        print("%4d lines  %s:%d  %s" % (length, path, first, sig))
    over = [x for x in long_ones if x[0] > a.limit]
    if over:
        print("%d functions longer than %d lines" % (len(over), a.limit))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
