#!/usr/bin/env python3
"""Re-runs the `$ hrimpact ...` commands shown in README.md and docs/*.md and compares (or,
with --update, replaces) the output printed below each one with the current tool's.

    scripts/doc-outputs.py [--update] [--bin build/bin/hrimpact] [FILE.md ...]

A command is a line `$ hrimpact ARGS` (or `$ build/bin/hrimpact ARGS`) inside a ``` block;
its output is the lines up to the next `$ ` line or the block's end (a command shown
without output is an illustration, not compared; an output with `...` lines is abridged:
the lines shown must appear in order, and it is never rewritten). Commands run from the
repository root with stderr merged (warnings print first, as in a terminal). A block whose
command names a file that does not exist here (an illustration, e.g. the user's log.csv),
writes files or runs for minutes (fit, report, synth, fmu) is skipped and reported. Lines of a timing (`... s`, `µs`) differ from run to run: a block with
`<!-- doc-outputs: skip -->` on the line before its fence is never compared.
"""
import argparse
import pathlib
import shlex
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def blocks(lines):
    """(start, end) line indices of every ``` block's body, with its skip mark."""
    i = 0
    while i < len(lines):
        if lines[i].startswith("```"):
            skip = i > 0 and "doc-outputs: skip" in lines[i - 1]
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            yield i + 1, j, skip
            i = j + 1
        else:
            i += 1


def commands(lines, start, end):
    """(line index, argv text, output start, output end) of each command in a block."""
    idx = [k for k in range(start, end) if lines[k].startswith("$ ")]
    for n, k in enumerate(idx):
        stop = idx[n + 1] if n + 1 < len(idx) else end
        yield k, lines[k][2:], k + 1, stop


def run(cmd, binary):
    try:
        words = shlex.split(cmd)
    except ValueError:
        return None  # a continued line (\): shown, not re-run
    if any(w in (">", "|", "<", ">>", "&&") for w in words):
        return None
    if not words or pathlib.Path(words[0]).name != "hrimpact":
        return None
    for w in words[1:]:
        for part in w.split("="):
            is_path = part.endswith((".csv", ".toml", ".json", ".fmu", ".urdf")) or part.startswith(
                ("data/", "examples/", "docs/"))
            if is_path and not part.startswith("-") and not (ROOT / part).exists():
                return None
        if w.startswith(("--out", "--output")) or w in ("fit", "report", "synth", "fmu"):
            return None  # writes files or runs for minutes: shown, not re-run here
    argv = [str(binary)] + words[1:]
    p = subprocess.run(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=600)
    return p.stdout.rstrip("\n").split("\n") if p.stdout else []


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--update", action="store_true")
    ap.add_argument("--bin", default=str(ROOT / "build/bin/hrimpact"))
    ap.add_argument("files", nargs="*")
    a = ap.parse_args()
    files = [pathlib.Path(f) for f in a.files] or [ROOT / "README.md"] + sorted(
        (ROOT / "docs").glob("*.md"))
    differ = 0
    for f in files:
        lines = f.read_text().split("\n")
        edits = []
        for start, end, skip in blocks(lines):
            if skip:
                continue
            for k, cmd, o0, o1 in commands(lines, start, end):
                if o0 == o1:
                    continue  # a command shown without its output: an illustration
                out = run(cmd, a.bin)
                if out is None:
                    print(f"{f.name}:{k + 1}: skipped: {cmd}")
                    continue
                shown = lines[o0:o1]
                if "..." in (x.strip() for x in shown):
                    # An abridged output: the lines shown must appear in order.
                    it = iter(out)
                    if all(x.strip() == "..." or any(x == y for y in it) for x in shown):
                        continue
                    print(f"{f.name}:{k + 1}: differs (abridged, update by hand): {cmd}")
                    differ += 1
                    continue
                if out != shown:
                    differ += 1
                    print(f"{f.name}:{k + 1}: differs: {cmd}")
                    edits.append((o0, o1, out))
        if a.update and edits:
            for o0, o1, out in reversed(edits):
                lines[o0:o1] = out
            f.write_text("\n".join(lines))
    print(f"{differ} block(s) differ" + (" (updated)" if a.update and differ else ""))
    return 1 if differ and not a.update else 0


if __name__ == "__main__":
    sys.exit(main())
