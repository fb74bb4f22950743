"""RealtimeSession: the ticks of `hrimpact rt` for the same inputs, statuses, state, reset."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import hrimpact
from conftest import CLI, SOURCE

EXAMPLE = os.path.join(SOURCE, "examples", "python", "realtime_session.py")


def ramp_ticks(n=120, v=0.25, s0=0.0, dt=1e-3):
    """A ramp into the arm that stops after 60 ms, with a late (repeated) tick inside."""
    ticks = []
    for k in range(n):
        t = k * dt
        ticks.append((t, s0 + v * min(t, 0.06), v if t < 0.06 else 0.0))
        if k == 30:
            ticks.append(ticks[-1])  # late: not after the previous tick
    return ticks


def rt_line(model, r):
    """A tick as `hrimpact rt` prints it (%.12g)."""
    g = lambda x: f"{x:.12g}"  # noqa: E731
    head = [g(r.t), g(r.force), g(r.render_force), g(r.peak_force), g(r.x), g(r.disp),
            g(r.vel), r.status]
    if model == "pmla":
        return ",".join(head + [g(r.phi1), g(r.omega1), str(r.mode1)])
    return ",".join(head + [g(r.phi1), g(r.omega1), g(r.phi2), g(r.omega2), str(r.mode1),
                            str(r.mode2)])


@pytest.mark.parametrize("model,flags,kwargs,s0", [
    ("pmla", [], {}, 0.0),
    ("human", ["--contact", "unilateral", "--haptic-scale", "0.5", "--force-max", "20N",
               "--set", "Kr=8000"],
     dict(contact="unilateral", haptic_scale=0.5, force_max="20N", params={"Kr": 8000}), -0.002),
])
def test_ticks_equal_hrimpact_rt(model, flags, kwargs, s0):
    ticks = ramp_ticks(s0=s0)
    text = "".join(f"{t!r},{s!r},{v!r}\n" for t, s, v in ticks)
    out = subprocess.run([CLI, "rt", "--model", model, *flags], input=text, text=True,
                         capture_output=True, check=True).stdout.splitlines()
    session = hrimpact.RealtimeSession(model, **kwargs)
    got = [rt_line(model, session.step(t, s, v)) for t, s, v in ticks]
    assert got == out[1:]
    assert [line.split(",")[7] for line in got].count("late") == 1


def test_tick_fields_and_types():
    session = hrimpact.RealtimeSession("human", haptic_scale=0.5, force_max=10.0)
    first = session.step(0.0, 0.0, 0.25)
    assert first.status == "first" and math.isclose(session.time, 0.0)
    r = session.step(0.02, 0.005, 0.25)
    assert r.status == "ok" and r.sim_status == "ok"
    assert isinstance(r.force, float) and isinstance(r.mode1, int)
    assert r.render_force == min(10.0, max(0.0, 0.5 * r.force))
    assert r.peak_force >= r.force
    assert isinstance(r.events, list)
    assert "ok" in repr(r)


def test_refused_ticks_leave_the_state():
    session = hrimpact.RealtimeSession("pmla")
    assert math.isnan(session.time)
    assert session.step(0.0, 0.001, 0.1).status == "bad_start"  # bilateral starts at s = 0
    session.step(0.0, 0.0, 0.25)
    a = session.step(0.01, 0.0025, 0.25)
    assert session.step(0.01, 0.0025, 0.25).status == "late"
    assert session.step(0.005, 0.0, 0.25).status == "late"
    assert session.step(float("nan"), 0.0, 0.25).status == "non_finite"
    assert session.time == 0.01
    b = session.step(0.02, 0.005, 0.25)
    fresh = hrimpact.RealtimeSession("pmla")
    fresh.step(0.0, 0.0, 0.25)
    assert fresh.step(0.01, 0.0025, 0.25).force == a.force
    assert fresh.step(0.02, 0.005, 0.25).force == b.force
    with pytest.raises(hrimpact.InputError, match="no built-in motion"):
        session.advance_to(0.1)


def test_reset_and_state_rollback():
    session = hrimpact.RealtimeSession("human")
    ticks = ramp_ticks(n=40)
    first = [session.step(*x).force for x in ticks]
    session.reset()
    assert math.isnan(session.time)
    assert [session.step(*x).force for x in ticks] == first
    saved = session.get_state()
    assert isinstance(saved, bytes)
    a = session.step(0.05, 0.0125, 0.25)
    assert session.set_state(saved) is True
    assert session.time == ticks[-1][0]
    b = session.step(0.05, 0.0125, 0.25)
    assert (a.force, a.disp, a.phi2) == (b.force, b.disp, b.phi2)
    other = hrimpact.RealtimeSession("human", params={"Kr": 8000})
    assert other.set_state(saved) is False
    with pytest.raises(hrimpact.InputError, match="state: expected the"):
        session.set_state(b"short")


def test_advance_to_equals_simulate_at():
    motion = dict(motion="reactive", speed=0.25, detect_force=30, latency=0.01, brake=5)
    session = hrimpact.RealtimeSession("pmla", **motion)
    times = np.arange(0.0, 0.2, 0.01)
    forces = [session.advance_to(t).force for t in times]
    ref = hrimpact.simulate_at("pmla", times=times, t_end=0.2, **motion)
    # Restarted at every communication point: equal within the integration tolerance.
    np.testing.assert_allclose(forces, ref.samples["force"], rtol=1e-6, atol=1e-6)
    assert session.step(0.3, 0.0, 0.0).status == "wrong_mode"


@pytest.mark.parametrize("kwargs,message", [
    (dict(haptic_scale=1.5), "haptic scale"),
    (dict(force_max=-1), "force max"),
    (dict(force_max="20 furlongs"), "force_max"),
    (dict(contact="sticky"), "contact"),
    (dict(params={"Kx": 1}), "Kx"),
    (dict(depth=0.02), "need motion="),
    (dict(motion="decel", depth=0.02), "^decel: required by motion decel"),
    (dict(motion="reactive", speed=0.2, detect_force=30, brake=5, latency=-1), "latency"),
])
def test_bad_configuration_raises_input_error(kwargs, message):
    with pytest.raises(hrimpact.InputError, match=message):
        hrimpact.RealtimeSession("pmla", **kwargs)


def test_keyword_errors_are_type_errors():
    with pytest.raises(TypeError, match="unexpected keyword argument 'scale'"):
        hrimpact.RealtimeSession("pmla", scale=0.5)
    with pytest.raises(TypeError):
        hrimpact.RealtimeSession("pmla").step(0.0, 0.0)


def test_example_script_runs():
    p = subprocess.run([sys.executable, EXAMPLE, "--ticks", "120"], capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].split()[:2] == ["t", "[ms]"]
    assert any(line.startswith("peak force over the session") for line in lines)
    assert "a repeated tick at 120.0 ms: late" in lines
    assert lines[-1].endswith("(identical)")
