#!/usr/bin/python3
"""Per-scenario speed of hrimpact against scipy (LSODA) on the same grid, in one run.

The grid is the paper's decel plane, h = 10..30 mm (step 0.2 mm) x a = 1..5 m/s^2 (step
0.04 m/s^2): 101 x 101 = 10 201 scenarios, bilateral contact, default parameters, a
0.5 s window, rtol 1e-6 on both sides (hrimpact's atol = rtol * 1e-2, the same for
scipy). hrimpact is timed as a user runs it: `hrimpact sweep --threads 1` writing its
CSV (process start included). Both sides are timed in CPU time (the child process's
user + system time; the interpreter's process time), so that other work on the
machine does not move the ratio. scipy is the independent reference implementation of
tools/reference/hrimpact_ref.py with method LSODA, timed per scenario on every
`--stride`-th scenario of the same grid (all of them by default). The peak forces of
the scenarios both ran are compared, so that the two compute the same thing.

    python3 tools/reference/speed_vs_scipy.py --hrimpact build/bin/hrimpact
    python3 tools/reference/speed_vs_scipy.py --hrimpact build/bin/hrimpact --stride 10

Prints a Markdown table (docs/performance.md shows one) and exits 1 when a ratio is
below --min-ratio (default 0: report only).
"""
import argparse
import csv
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hrimpact_ref as ref  # noqa: E402
import scipy.integrate._ivp.ivp as scipy_ivp  # noqa: E402

# LSODA's dense output does not reproduce a step's end values exactly, so an event
# function that changed sign between the step's ends can have the same sign at the ends
# of the interpolant, and scipy's brentq raises. The event is then taken at the step's
# end (what the step values say); the work scipy did is unchanged.
_solve_event_equation = scipy_ivp.solve_event_equation
EVENT_FALLBACKS = [0]


def _tolerant_event_equation(event, sol, t_old, t):
    try:
        return _solve_event_equation(event, sol, t_old, t)
    except ValueError:
        EVENT_FALLBACKS[0] += 1
        return t


scipy_ivp.solve_event_equation = _tolerant_event_equation

DEPTHS = [0.010 + 0.0002 * i for i in range(101)]
DECELS = [1.0 + 0.04 * j for j in range(101)]
T_END = 0.5


def time_hrimpact(binary, model, rtol, method):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweep.csv")
        cmd = [binary, "sweep", "--model", model, "--depth", "10mm:30mm:0.2mm",
               "--decel", "1:5:0.04", "--t-end", str(T_END), "--rtol", str(rtol),
               "--threads", "1", "--quiet", "--output", out]
        if method:
            cmd += ["--method", method]
        u0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(cmd, check=True)
        u1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (u1.ru_utime + u1.ru_stime) - (u0.ru_utime + u0.ru_stime)
        with open(out) as f:
            rows = [r for r in csv.DictReader(f)]
    peaks = {(round(float(r["depth"]), 7), round(float(r["decel"]), 5)): float(r["peak_force"])
             for r in rows}
    return cpu / len(rows), len(rows), peaks


def time_scipy(model, rtol, stride):
    ref.RTOL, ref.ATOL, ref.MAX_STEP = rtol, rtol * 1e-2, 5e-3
    grid = [(h, a) for h in DEPTHS for a in DECELS][::stride]
    peaks = {}
    t0 = time.process_time()
    for h, a in grid:
        res, _ = ref.run(model=model, depth=h, decel=a, t_end=T_END, method="LSODA")
        peaks[(round(h, 7), round(a, 5))] = res["peak_force"]
    return (time.process_time() - t0) / len(grid), len(grid), peaks


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hrimpact", required=True, help="the hrimpact binary")
    ap.add_argument("--models", default="pmla,human")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--method", default="", help="hrimpact's stepper (default: its default)")
    ap.add_argument("--stride", type=int, default=1, help="scipy: every N-th scenario")
    ap.add_argument("--min-ratio", type=float, default=0.0)
    args = ap.parse_args()
    print("| model | scenarios (hrimpact / scipy) | hrimpact [CPU µs/scenario] | "
          "scipy LSODA [CPU ms/scenario] | ratio | peak force max rel. diff |")
    print("|---|---|---|---|---|---|")
    worst = math.inf
    for model in args.models.split(","):
        h_s, h_n, h_peaks = time_hrimpact(args.hrimpact, model, args.rtol, args.method)
        s_s, s_n, s_peaks = time_scipy(model, args.rtol, args.stride)
        diff = max(abs(h_peaks[k] - v) / abs(v) for k, v in s_peaks.items())
        ratio = s_s / h_s
        worst = min(worst, ratio)
        print(f"| {model} | {h_n} / {s_n} | {h_s * 1e6:.2f} | {s_s * 1e3:.2f} | "
              f"{ratio:.0f}x | {diff:.1e} |", flush=True)
    return 1 if worst < args.min_ratio else 0


if __name__ == "__main__":
    sys.exit(main())
