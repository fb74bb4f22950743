#!/usr/bin/env python3
"""Source-shape rules the build keeps (docs/architecture.md): every C++ file is
clang-format clean, no source file is over 600 lines and no function body over 120, and
every repository path a file names (such as docs/model.md or hrimpact/core/simulate.hpp)
exists (a generated header: its .in template), and no include points up the layer order
of docs/architecture.md (LAYERS below).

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


# The layer order of docs/architecture.md, lowest first: a file may include headers of its
# own layer and of the layers below it. Each folder (src/<folder>/ private headers,
# include/hrimpact/<folder>/ public ones) belongs to one layer.
LAYERS = {
    "util": 0,
    "core": 1, "engine": 1, "models": 1,
    "data": 2,
    "estimation": 3, "sweep": 3, "safety": 3,
    "robot": 4,
    "report": 5,
    "fmu": 6, "fmi": 6,
    "apps": 7, "python": 7, "viewer": 7,
}
# Inside core: the engine knows nothing of the models (docs/architecture.md), and the
# private headers of both are core's own, never a front-end's or another layer's.
CORE_INNER = {"engine": 0, "models": 1, "core": 2}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(path):
    """The layer folder of a repository file, or None (tests, benchmarks, fuzzers)."""
    parts = path.split("/")
    if parts[0] in ("src", "include") and len(parts) > 2:
        return parts[2] if parts[0] == "include" else parts[1]
    if parts[0] in ("apps", "python", "viewer"):
        return parts[0]
    return None


def included_folder(path, inc):
    """(folder, private) of the header `inc` that `path` includes, or None if unknown."""
    head = inc.split("/")[0]
    if head == "hrimpact" and inc.count("/") >= 2:
        return inc.split("/")[1], False
    if (ROOT / "src" / head).is_dir() and "/" in inc:
        return head, True
    return None


def layer_violations(path):
    """(line, message) of each include in `path` that points up the layer order."""
    own = folder_of(path)
    if own not in LAYERS:
        return []
    found = []
    for n, line in enumerate((ROOT / path).read_text(errors="replace").splitlines(), 1):
        m = INCLUDE.match(line)
        target = included_folder(path, m.group(1)) if m else None
        if target is None:
            continue
        folder, private = target
        if folder not in LAYERS:
            continue
        if LAYERS[folder] > LAYERS[own]:
            found.append((n, f"{own} includes {m.group(1)} of the higher layer {folder}"))
        elif private and folder in CORE_INNER and own not in CORE_INNER:
            found.append((n, f"{own} includes core's private header {m.group(1)}"))
        elif own in CORE_INNER and folder in CORE_INNER and private and \
                CORE_INNER[folder] > CORE_INNER[own]:
            found.append((n, f"{own} includes {m.group(1)}: {folder} is above {own} in core"))
    return found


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
        for n, why in layer_violations(f):
            problems.append(f"{f}:{n}: {why} (docs/architecture.md's layer order)")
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
