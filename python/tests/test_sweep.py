"""sweep: the CLI's rows bit for bit, threads, the GIL released, failures."""

import csv
import io
import threading
import time

import numpy as np
import pytest

import hrimpact
from conftest import run_cli


def cli_sweep(*args):
    text = run_cli("sweep", "--quiet", *args)[1]
    return list(csv.DictReader(io.StringIO(text)))


def assert_rows_equal(res, rows):
    assert len(res["index"]) == len(rows)
    # The same columns in the same order (model and contact are the call's constants).
    assert list(res) == [c for c in rows[0] if c not in ("model", "contact")]
    for col in rows[0]:
        if col in ("model", "contact"):
            continue
        a = res[col]
        if col == "status":
            assert a.tolist() == [r[col] for r in rows]
        else:
            # CSV numbers are printed in shortest round-trip form: parsed, they are the doubles.
            b = np.array([float(r[col]) for r in rows])
            assert np.array_equal(a.astype(np.float64), b, equal_nan=True), col


def test_grid_equals_cli():
    rows = cli_sweep("--model", "pmla", "--depth", "5mm:30mm:5mm", "--decel", "1:5:2",
                     "--set", "Kr=4000:6000:1000", "--set", "b=0.3", "--threads", "2")
    res = hrimpact.sweep("pmla", depth="5mm:30mm:5mm", decel=(1, 5, 2),
                         axes={"Kr": (4000, 6000, 1000)}, params={"b": 0.3})
    assert list(res)[:4] == ["index", "depth", "decel", "Kr"]
    assert_rows_equal(res, rows)
    assert res["index"].dtype == np.uint64 and res["peak_force"].dtype == np.float64
    assert res["steps"].dtype == np.int64


def test_random_equals_cli():
    rows = cli_sweep("--model", "human", "--depth", "10mm:30mm", "--decel", "1:5",
                     "--random", "64", "--seed", "7", "--contact", "unilateral")
    res = hrimpact.sweep("human", depth=(0.01, 0.03), decel="1:5", random=64, seed=7,
                         contact="unilateral")
    assert_rows_equal(res, rows)


def test_result_does_not_depend_on_threads():
    kw = dict(depth=(0.005, 0.03, 0.0025), decel=(1, 5, 0.5))
    one = hrimpact.sweep("pmla", threads=1, **kw)
    two = hrimpact.sweep("pmla", threads=2, **kw)
    assert list(one) == list(two)
    for k in one:
        assert np.array_equal(one[k], two[k]), k


def test_gil_released_during_sweep():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    hrimpact.sweep("pmla", depth=(0.005, 0.03, 0.0001), decel=(1, 5, 0.1), threads=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # With the GIL held the whole call, the thread could not have run during it.
    assert end - start > 0.05
    assert len(during) >= 5


def test_bad_axes_raise_input_error():
    with pytest.raises(hrimpact.InputError, match="Kx"):
        hrimpact.sweep("pmla", depth=(0.01, 0.02, 0.01), decel=3, axes={"Kx": (1, 2, 1)})
    with pytest.raises(hrimpact.InputError, match="depth"):
        hrimpact.sweep("pmla", depth="5mm:1mm:1mm", decel=3)
    with pytest.raises(hrimpact.InputError, match="threads"):
        hrimpact.sweep("pmla", depth=0.01, decel=3, threads=-1)


def test_failures_raise_or_return_status():
    # r beyond the lower arm's length l2 = 0.27 m is invalid for the human model.
    kw = dict(depth=(0.01, 0.02, 0.01), decel=3, axes={"r": (0.2, 0.3, 0.1)})
    with pytest.raises(hrimpact.InputError, match="2 of 4 scenarios"):
        hrimpact.sweep("human", **kw)
    res = hrimpact.sweep("human", raise_on_failure=False, **kw)
    assert res["status"].tolist().count("ok") == 2
    assert set(res["status"].tolist()) == {"ok", "invalid_input"}


def test_in_domain_equals_cli_and_varies():
    # 2..40 mm at 1..9 m/s^2: inside and outside the validated 5-30 mm, 1-5 m/s^2 grid.
    rows = cli_sweep("--model", "pmla", "--depth", "2mm:40mm:6mm", "--decel", "1:9:4")
    res = hrimpact.sweep("pmla", depth="2mm:40mm:6mm", decel="1:9:4")
    assert_rows_equal(res, rows)
    assert res["in_domain"].dtype == np.float64
    assert set(res["in_domain"].tolist()) == {0.0, 1.0}


def test_reactive_sweep_equals_cli():
    args = dict(speed="0.1:0.3:0.1", detect_force=(30, 60, 30), latency="10ms", brake=5)
    rows = cli_sweep("--model", "pmla", "--motion", "reactive", "--speed", "0.1:0.3:0.1",
                     "--detect-force", "30:60:30", "--latency", "10ms", "--brake", "5")
    res = hrimpact.sweep("pmla", motion="reactive", **args)
    assert list(res)[:6] == ["index", "speed", "detect_force", "latency", "brake", "v_init"]
    assert "t_detect" in res and "stop_depth" in res
    assert_rows_equal(res, rows)
    retract = hrimpact.sweep("human", motion="reactive", after="retract", retract_speed=0.1,
                             speed=0.2, detect_force=40, brake=(3, 6, 3))
    rows = cli_sweep("--model", "human", "--motion", "reactive", "--after", "retract",
                     "--retract-speed", "0.1", "--speed", "0.2", "--detect-force", "40",
                     "--brake", "3:6:3")
    assert_rows_equal(retract, rows)


@pytest.mark.parametrize("kwargs,message", [
    (dict(motion="reactive", speed=0.2, detect_force=40), "brake: required by motion reactive"),
    (dict(motion="reactive", speed=0.2, detect_force=40, brake=3, depth=0.02),
     "depth: not used by motion reactive"),
    (dict(depth=0.02, decel=3, latency=0.01), "latency: not used by motion decel"),
    (dict(depth=0.02, decel=3, after="retract"), "after: not used by motion decel"),
    (dict(motion="profile", depth=0.02, decel=3), "motion: a profile cannot be swept"),
    (dict(depth=0.02), "decel: required by motion decel"),
])
def test_motion_arguments_checked_as_the_cli(kwargs, message):
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.sweep("pmla", **kwargs)
    assert str(e.value).startswith(message)
    with pytest.raises(hrimpact.InputError, match=r"axes\['speed'\]: give the robot's motion"):
        hrimpact.sweep("pmla", motion="reactive", speed=0.2, detect_force=40, brake=3,
                       axes={"speed": (0.1, 0.2, 0.1)})
