#!/usr/bin/env python3
"""Speed of the Python module against the C++ library and the CLI (a benchmark, not a test).

  1. Per-call overhead of a metrics-only simulate(): Python's time per call minus the C++
     call's (`hrimpact bench --json`, the same scenario: h = 20 mm, a = 3 m/s^2,
     t_end 0.5 s, rtol 1e-6), both as thread CPU time, best batch and median, over
     ROUNDS alternating rounds (the best of each).
  2. A sweep of 10^5 scenarios (Monte Carlo, all cores) from Python against
     `hrimpact sweep` writing its CSV, wall time, best of REPS alternating runs.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [build/bin/hrimpact]
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import hrimpact

CLI = sys.argv[1] if len(sys.argv) > 1 else os.path.join("build", "bin", "hrimpact")
REPS = 31
BATCH = 200
SWEEP_REPS = 3
ROUNDS = 5


def per_call(fn):
    times = []
    for _ in range(REPS):
        t0 = time.thread_time()
        for _ in range(BATCH):
            fn()
        times.append((time.thread_time() - t0) / BATCH * 1e6)
    return min(times), statistics.median(times)


def main():
    # C++ and Python batches alternate over ROUNDS rounds, the best of each taken: the
    # machine's load drifts between runs far more than the overhead measured.
    cxx_best, cxx_med, py = {}, {}, {}
    for _ in range(ROUNDS):
        cxx = json.loads(subprocess.run([CLI, "bench", "--json", "--reps", str(REPS)],
                                        capture_output=True, text=True, check=True).stdout)
        for model in ("pmla", "human"):
            m = cxx["models"][model]["metrics_only"]
            cxx_best[model] = min(cxx_best.get(model, 1e9), m["best_cpu_us"])
            cxx_med[model] = min(cxx_med.get(model, 1e9), m["cpu_us"])
            kw = dict(depth=0.02, decel=3.0, t_end=0.5, rtol=1e-6, samples=False)
            for name, fn in (("simulate()", lambda: hrimpact.simulate(model, **kw)),
                             ("simulate().metrics",
                              lambda: hrimpact.simulate(model, **kw).metrics)):
                best, med = per_call(fn)
                old = py.get((model, name), (1e9, 1e9))
                py[(model, name)] = (min(old[0], best), min(old[1], med))
    print("per call [us, thread CPU]      C++ best/median   Python best/median   overhead best/median")
    for (model, name), (best, med) in py.items():
        print(f"  {model:5} {name:20} {cxx_best[model]:7.2f} / {cxx_med[model]:6.2f}"
              f"   {best:7.2f} / {med:6.2f}      {best - cxx_best[model]:+6.2f} / "
              f"{med - cxx_med[model]:+6.2f}")

    n = 100_000
    args = ["--model", "pmla", "--depth", "5mm:30mm", "--decel", "1:5", "--random", str(n),
            "--seed", "1"]
    cli_t, py_t = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweep.csv")
        for _ in range(SWEEP_REPS):
            t0 = time.perf_counter()
            subprocess.run([CLI, "sweep", *args, "--quiet", "--output", out], check=True)
            cli_t.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            res = hrimpact.sweep("pmla", depth="5mm:30mm", decel="1:5", random=n, seed=1)
            py_t.append(time.perf_counter() - t0)
    assert len(res["index"]) == n
    threads = os.cpu_count()
    print(f"sweep of {n} scenarios, {threads} threads [s]: CLI best {min(cli_t):.3f} "
          f"(median {statistics.median(cli_t):.3f}), Python best {min(py_t):.3f} "
          f"(median {statistics.median(py_t):.3f}): Python/CLI = {min(py_t) / min(cli_t):.3f}")


if __name__ == "__main__":
    main()
