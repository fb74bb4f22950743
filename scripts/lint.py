#!/usr/bin/env python3
"""Source-shape rules the build keeps (docs/architecture.md): every C++ file is
clang-format clean, no source file is over 600 lines and no function body over 120, and
every repository path a file names (such as docs/model.md or hrimpact/core/simulate.hpp)
exists (a generated header: its .in template).

Usage: scripts/lint.py [--clang-format PATH]   (run from anywhere; exit 1 on a violation)

Function bodies are found lexically: a line that opens a brace after a parameter list's
closing parenthesis (or a lambda's) starts a body that ends at the matching brace;
strings, character literals and comments are skipped. Crude but conservative: a nested
lambda counts towards its enclosing function too.
"""
import argparse
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 120
CXX = re.compile(r"\.(cpp|hpp|h|cc)$")
SKIP = ("third_party/", "node_modules/")
HEAD = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>,\s*&]+)?\s*\{\s*$")
NOT_FUNCTION = re.compile(r"^\s*(if|for|while|switch|catch|else|do)\b|^\s*}?\s*else\b|=\s*\[|\(\s*\[")


# A path into the repository as comments and docs name it; placeholders (<dir>, {name},
# *) end the match, so patterns are not checked.
REFERENCE = re.compile(
    r"(?<![\w/.-])((?:docs|src|include|tests|apps|examples|scripts|fuzz|viewer|python|bench)"
    r"/[\w./-]+\.(?:md|cpp|hpp|h|py|pyi|toml|js|svg|sh|ipynb|html)"
    r"|hrimpact/(?:core|data|estimation|sweep|safety|report|fmu|util)/\w+\.hpp)(?![\w<{*])")
TEXT = re.compile(r"\.(cpp|hpp|h|cc|py|pyi|md|js|txt|cmake|sh|toml)$|(^|/)(Makefile|CMakeLists\.txt)$")


def tracked(pattern):
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout.split()
    return [f for f in out if pattern.search(f) and not f.startswith(SKIP)]


def missing_references(path):
    """(line, reference) of each repository path `path` names that does not exist."""
    found = []
    for n, line in enumerate((ROOT / path).read_text(errors="replace").splitlines(), 1):
        for m in REFERENCE.finditer(line):
            ref = m.group(1).rstrip(".")
            base = ROOT / "include" if ref.startswith("hrimpact/") else ROOT
            candidates = (base / ref, base / (ref + ".in"), (ROOT / path).parent / ref)
            if not any(c.exists() for c in candidates):
                found.append((n, ref))
    return found


def tracked_sources():
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout.split()
    return [f for f in out if CXX.search(f) and not f.startswith(SKIP)]


def strip_literals(line, in_comment):
    """The line without string/char literals and comments; whether a /* */ stays open."""
    out, i = [], 0
    while i < len(line):
        if in_comment:
            j = line.find("*/", i)
            if j < 0:
                return "".join(out), True
            i, in_comment = j + 2, False
        elif line.startswith("//", i):
            break
        elif line.startswith("/*", i):
            in_comment, i = True, i + 2
        elif line[i] in "\"'":
            quote, i = line[i], i + 1
            while i < len(line) and line[i] != quote:
                i += 2 if line[i] == "\\" else 1
            i += 1
        else:
            out.append(line[i])
            i += 1
    return "".join(out), in_comment


def long_functions(path):
    lines = (ROOT / path).read_text(errors="replace").splitlines()
    found, stack, in_comment = [], [], False
    for n, raw in enumerate(lines, 1):
        code, in_comment = strip_literals(raw, in_comment)
        if code.strip().startswith("#"):
            continue
        starts_function = bool(HEAD.search(code)) and not NOT_FUNCTION.search(code)
        for ch in code:
            if ch == "{":
                stack.append((n, starts_function))
                starts_function = False
            elif ch == "}" and stack:
                start, is_function = stack.pop()
                if is_function and n - start - 1 > MAX_FUNCTION_LINES:
                    found.append((start, n - start - 1))
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clang-format", default="clang-format")
    args = ap.parse_args()
    files = tracked_sources()
    problems = []
    for f in files:
        n = len((ROOT / f).read_text(errors="replace").splitlines())
        if n > MAX_FILE_LINES:
            problems.append(f"{f}: {n} lines (at most {MAX_FILE_LINES}: split it by job)")
        for start, length in long_functions(f):
            problems.append(f"{f}:{start}: function body of {length} lines "
                            f"(at most {MAX_FUNCTION_LINES}: split it into named steps)")
    for f in tracked(TEXT):
        for n, ref in missing_references(f):
            problems.append(f"{f}:{n}: names {ref}, which does not exist")
    fmt = subprocess.run([args.clang_format, "--dry-run", "--Werror", *files], cwd=ROOT,
                         capture_output=True, text=True)
    if fmt.returncode != 0:
        unformatted = sorted({l.split(":")[0] for l in fmt.stderr.splitlines()
                              if ": error:" in l})
        problems += [f"{f}: not clang-format clean (clang-format -i {f})" for f in unformatted]
    for p in problems:
        print(p)
    print(f"lint: {len(files)} files, {len(problems)} problem(s)", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
