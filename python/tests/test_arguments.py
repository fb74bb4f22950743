"""Arguments to typed values: a wrong type is a TypeError naming the argument, an unknown
keyword is refused listing the expected ones, a bad value is the library's InputError
naming it; no message carries a raw control byte or is cut at a NUL; Ctrl-C stops a long
call."""

import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import hrimpact

DECEL = {"depth": 0.02, "decel": 3}
REGION = {"region": "lower-arm"}


@pytest.mark.parametrize("fn,kwargs,name", [
    (hrimpact.simulate, {**DECEL, "depth": [0.02]}, "depth"),
    (hrimpact.simulate, {**DECEL, "decel": None}, None),  # None: not given, required
    (hrimpact.simulate, {**DECEL, "params": {"Kr": None}}, "params['Kr']"),
    (hrimpact.simulate, {**DECEL, "params": 5}, "params"),
    (hrimpact.simulate, {**DECEL, "rtol": "tight"}, "rtol"),
    (hrimpact.simulate, {**DECEL, "samples": 1}, "samples"),
    (hrimpact.simulate, {**DECEL, "contact": 1}, "contact"),
    (hrimpact.simulate, {**DECEL, "motion": ["decel"]}, "motion"),
    (hrimpact.simulate, {**DECEL, "t_end": True}, "t_end"),
    (hrimpact.simulate_at, {**DECEL, "times": "0.1"}, "times"),
    (hrimpact.assess, {**DECEL, "region": 7}, "region"),
    (hrimpact.assess, {**DECEL, **REGION, "area": [1]}, "area"),
    (hrimpact.assess, {**DECEL, **REGION, "allow_other_region": "yes"}, "allow_other_region"),
    (hrimpact.limit, {"decel": 3, **REGION, "max_depth": {}}, "max_depth"),
    (hrimpact.sweep, {"depth": (0.01, [0.02], 0.01), "decel": 3}, "depth"),
    (hrimpact.sweep, {**DECEL, "threads": 1.5}, "threads"),
    (hrimpact.sweep, {**DECEL, "random": "10"}, "random"),
    (hrimpact.sweep, {**DECEL, "axes": {"Kr": None}}, "axes['Kr']"),
])
def test_wrong_type_is_a_type_error_naming_the_argument(fn, kwargs, name):
    if name is None:
        with pytest.raises(hrimpact.InputError, match="^decel: required"):
            fn("pmla", **kwargs)
        return
    with pytest.raises(TypeError) as e:
        fn("pmla", **kwargs)
    assert str(e.value).startswith(f"{name}: expected "), str(e.value)
    assert "Unable to cast" not in str(e.value)


@pytest.mark.parametrize("fn,kwargs,expected", [
    (hrimpact.simulate, DECEL, "samples"),
    (hrimpact.simulate_at, {**DECEL, "times": [0.0]}, "times"),
    (hrimpact.assess, {**DECEL, **REGION}, "allow_other_region"),
    (hrimpact.limit, {"decel": 3, **REGION}, "max_speed"),
    (hrimpact.sweep, DECEL, "raise_on_failure"),
])
def test_unknown_keyword_is_refused_listing_the_expected(fn, kwargs, expected):
    with pytest.raises(TypeError) as e:
        fn("pmla", aera=0.05, **kwargs)
    msg = str(e.value)
    assert f"unexpected keyword argument 'aera'" in msg
    assert "expected one of " in msg and expected in msg and "decel" in msg
    with pytest.raises(TypeError, match="unexpected keyword argument 'aera'"):
        hrimpact.RealtimeSession("pmla", aera=1)


@pytest.mark.parametrize("times,needle", [
    ([0.0, math.nan, 0.1], r"^times: sample time nan s \(times\[1\]\) is not finite"),
    ([0.0, 0.1, math.inf], r"^times: sample time inf s \(times\[2\]\) is not finite"),
    ([0.0, 0.2, 0.1], "^times: sample times must be sorted ascending"),
])
def test_simulate_at_refuses_non_finite_and_unsorted_times(times, needle):
    with pytest.raises(hrimpact.InputError, match=needle):
        hrimpact.simulate_at("pmla", times=times, **DECEL)


def test_sweep_rtol_is_named():
    with pytest.raises(hrimpact.InputError, match=r"^rtol: must be in \(0, 1\) \(got 0\)"):
        hrimpact.sweep("pmla", depth=(0.01, 0.02, 0.01), decel=3, rtol=0)


@pytest.mark.parametrize("value,shown", [
    ("lower-arm\0junk", "lower-arm\\x00junk"),
    ("lower-arm\x1b[31mjunk", "lower-arm\\x1b[31mjunk"),
    ("lower\narm", "lower\\narm"),
])
def test_messages_escape_control_bytes_and_keep_the_whole_value(value, shown):
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.assess("pmla", region=value, **DECEL)
    msg = str(e.value)
    assert msg.startswith("region: ") and shown in msg, msg
    assert not any(ord(c) < 0x20 or ord(c) == 0x7f for c in msg), repr(msg)


def test_control_bytes_in_other_arguments_are_escaped():
    for kwargs in ({"contact": "bi\x1blateral"}, {"motion": "de\0cel"},
                   {"params": {"K\x1br": 1.0}}):
        with pytest.raises(hrimpact.InputError) as e:
            hrimpact.simulate("pmla", **{**DECEL, **kwargs})
        msg = str(e.value)
        assert "\\x1b" in msg or "\\x00" in msg, msg
        assert not any(ord(c) < 0x20 for c in msg), repr(msg)


def test_numpy_scalars_are_numbers():
    a = hrimpact.simulate("pmla", depth=np.float64(0.02), decel=np.int64(3), samples=False)
    b = hrimpact.simulate("pmla", depth=0.02, decel=3.0, samples=False)
    assert a.metrics == b.metrics


_INTERRUPT = textwrap.dedent("""
    import sys, time, hrimpact
    print("start", flush=True)
    t0 = time.monotonic()
    try:
        hrimpact.sweep("human", depth=(0.005, 0.03, 0.00001), decel=(1, 5, 0.01), threads=2)
        print("finished", time.monotonic() - t0, flush=True)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
""")


def test_ctrl_c_stops_a_long_sweep_within_a_second():
    # 2 501 x 401 = 1 002 901 rows: about 12 s of work on two idle threads (100 000 rows
    # took 1.2 s, which can end before the signal).
    env = dict(os.environ)
    p = subprocess.Popen([sys.executable, "-c", _INTERRUPT], stdout=subprocess.PIPE, text=True,
                         env=env)
    try:
        assert p.stdout.readline().strip() == "start"
        time.sleep(1.5)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        line = p.stdout.readline().split()
        assert p.wait(timeout=30) == 0
    finally:
        p.kill()
    assert line[0] == "interrupted", line
    assert float(line[1]) - sent < 1.0, float(line[1]) - sent
