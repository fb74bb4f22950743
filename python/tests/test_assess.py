"""assess / limit: the library's verdict, equal to `hrimpact assess/limit --json` bit for bit."""

import os

import pytest

import hrimpact
from conftest import SOURCE, cli_error, cli_json, run_cli

ISO = os.path.join(SOURCE, "data", "iso15066.toml")


@pytest.mark.parametrize("flags,kwargs", [
    (["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region", "lower-arm"],
     dict(model="pmla", depth=0.02, decel=3, region="lower-arm")),
    (["--model", "human", "--depth", "20mm", "--decel", "3", "--region", "lower-arm",
      "--area", "1.5"],
     dict(model="human", depth="20mm", decel=3.0, region="lower-arm", area=1.5)),
    (["--model", "pmla", "--speed", "0.3", "--decel", "2", "--region", "lower-arm",
      "--area", "0.2", "--site", "forearm-muscle"],
     dict(model="pmla", speed=0.3, decel=2, region="lower-arm", area=0.2,
          site="forearm-muscle")),
    # A FAIL: a deep stop at a high deceleration on a small area.
    (["--model", "pmla", "--depth", "30mm", "--decel", "5", "--region", "lower-arm",
      "--area", "0.05"],
     dict(model="pmla", depth=0.03, decel=5, region="lower-arm", area=0.05)),
    # INVALID: the window ends before the robot stops.
    (["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region", "lower-arm",
      "--t-end", "50ms"],
     dict(model="pmla", depth=0.02, decel=3, region="lower-arm", t_end=0.05)),
    (["--model", "human", "--depth", "15mm", "--decel", "3", "--region", "hand",
      "--allow-other-region", "--set", "Kr=8000"],
     dict(model="human", depth=0.015, decel=3, region="hand", allow_other_region=True,
          params={"Kr": 8000})),
])
def test_assess_equals_cli_json(flags, kwargs):
    expected = cli_json("assess", *flags, "--json")
    got = hrimpact.assess(**kwargs)
    assert got == expected  # every key, floats to the last bit
    assert got["verdict"] in ("PASS", "FAIL", "INVALID")


def test_assess_covers_every_verdict():
    verdicts = {hrimpact.assess("pmla", depth=d, decel=a, region="lower-arm", area=area,
                                t_end=t)["verdict"]
                for d, a, area, t in ((0.005, 1, None, None), (0.03, 5, 0.05, None),
                                      (0.02, 3, None, 0.05))}
    assert verdicts == {"PASS", "FAIL", "INVALID"}


@pytest.mark.parametrize("flags,kwargs", [
    (["--model", "pmla", "--decel", "3", "--region", "lower-arm"],
     dict(model="pmla", decel=3, region="lower-arm")),
    (["--model", "human", "--decel", "2", "--region", "lower-arm", "--area", "1",
      "--max-depth", "40mm"],
     dict(model="human", decel=2, region="lower-arm", area=1, max_depth="40mm")),
    (["--model", "pmla", "--decel", "3", "--region", "lower-arm", "--max-speed", "0.4",
      "--t-end", "1"],
     dict(model="pmla", decel=3, region="lower-arm", max_speed=0.4, t_end=1.0)),
])
def test_limit_equals_cli_json(flags, kwargs):
    expected = cli_json("limit", *flags, "--json")
    got = hrimpact.limit(**kwargs)
    assert got == expected
    assert got["bound"] in ("fail", "invalid", "range", "none")


@pytest.mark.parametrize("fn,flags,kwargs,field", [
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region", "skull"],
     dict(model="pmla", depth=0.02, decel=3, region="skull"), "region"),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region", "hand"],
     dict(model="pmla", depth=0.02, decel=3, region="hand"), "region"),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region",
                "lower-arm", "--area", "-1"],
     dict(model="pmla", depth=0.02, decel=3, region="lower-arm", area=-1), "area"),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--speed", "0.3", "--decel", "3",
                "--region", "lower-arm"],
     dict(model="pmla", depth=0.02, speed=0.3, decel=3, region="lower-arm"), "depth"),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "0", "--region",
                "lower-arm"],
     dict(model="pmla", depth=0.02, decel=0, region="lower-arm"), "decel"),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region",
                "lower-arm", "--site", "elbow"],
     dict(model="pmla", depth=0.02, decel=3, region="lower-arm", site="elbow"), "site"),
    ("limit", ["--model", "pmla", "--decel", "3", "--region", "lower-arm", "--max-depth",
               "20mm", "--max-speed", "0.3"],
     dict(model="pmla", decel=3, region="lower-arm", max_depth=0.02, max_speed=0.3),
     "max_depth"),
    ("limit", ["--model", "pmla", "--decel", "3", "--region", "lower-arm", "--t-end", "-1"],
     dict(model="pmla", decel=3, region="lower-arm", t_end=-1), "t_end"),
])
def test_errors_name_the_argument_the_cli_refuses(fn, flags, kwargs, field):
    with pytest.raises(hrimpact.InputError) as e:
        getattr(hrimpact, fn)(iso_data=ISO, **kwargs)
    assert str(e.value).startswith(f"{field}: "), str(e.value)
    assert isinstance(e.value, ValueError)
    assert cli_error(fn, *flags, "--iso-data", ISO)  # refused there too (exit 2)


def test_iso_data_file_error_names_file_and_line(tmp_path):
    bad = tmp_path / "iso.toml"
    bad.write_text("standard = \n")
    with pytest.raises(hrimpact.InputError, match=f"^{bad}:1:"):
        hrimpact.assess("pmla", depth=0.02, decel=3, region="lower-arm", iso_data=bad)


def test_numerical_failure_raises_simulation_error():
    # A stiffness far beyond the arm's drives the integrator to its step budget.
    code, _, err = run_cli("assess", "--model", "pmla", "--depth", "20mm", "--decel", "3",
                           "--region", "lower-arm", "--set", "Kr=1e12", check=False)
    if code != 3:
        pytest.skip("this parameter set does not fail numerically")
    with pytest.raises(hrimpact.SimulationError) as e:
        hrimpact.assess("pmla", depth=0.02, decel=3, region="lower-arm", params={"Kr": 1e12})
    assert e.value.status in err


REACTIVE_FLAGS = ["--motion", "reactive", "--speed", "0.25", "--detect-force", "30",
                  "--latency", "10ms", "--brake", "3"]
REACTIVE = dict(motion="reactive", speed=0.25, detect_force=30, latency="10ms", brake=3)


def write_profile(path):
    # An approach at 0.2 m/s braking at 2 m/s^2 to rest at 10 mm, with speeds given.
    import numpy as np
    t = np.linspace(0.0, 0.15, 31)
    s = np.where(t < 0.1, 0.2 * t - t * t, 0.01)
    v = np.where(t < 0.1, 0.2 - 2 * t, 0.0)
    path.write_text("t,s,v\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in zip(t, s, v)))
    return t, s, v


@pytest.mark.parametrize("flags,kwargs", [
    (["--model", "pmla", "--region", "lower-arm", *REACTIVE_FLAGS],
     dict(model="pmla", region="lower-arm", **REACTIVE)),
    (["--model", "human", "--region", "lower-arm", "--area", "1", "--contact", "unilateral",
      *REACTIVE_FLAGS, "--after", "retract", "--retract-speed", "0.1"],
     dict(model="human", region="lower-arm", area=1, contact="unilateral", after="retract",
          retract_speed=0.1, **REACTIVE)),
])
def test_assess_reactive_equals_cli_json(flags, kwargs):
    got = hrimpact.assess(**kwargs)
    assert got == cli_json("assess", *flags, "--json")
    assert got["speed"] == 0.25 and got["verdict"] in ("PASS", "FAIL", "INVALID")


def test_assess_profile_from_csv_and_arrays_equals_cli_json(tmp_path):
    csv = tmp_path / "profile.csv"
    t, s, v = write_profile(csv)
    expected = cli_json("assess", "--model", "pmla", "--region", "lower-arm", "--motion",
                        "profile", "--profile", csv, "--json")
    assert expected["speed"] == 0.2  # the profile's contact speed
    assert hrimpact.assess("pmla", region="lower-arm", motion="profile", profile=csv) == expected
    assert hrimpact.assess("pmla", region="lower-arm", motion="profile",
                           profile=(t, s, v)) == expected


@pytest.mark.parametrize("flags,kwargs", [
    (["--model", "pmla", "--region", "lower-arm", *REACTIVE_FLAGS],
     dict(model="pmla", region="lower-arm", **REACTIVE)),
    (["--model", "pmla", "--region", "lower-arm", "--area", "0.5", "--max-speed", "0.6",
      *REACTIVE_FLAGS],
     dict(model="pmla", region="lower-arm", area=0.5, max_speed=0.6, **REACTIVE)),
])
def test_limit_reactive_searches_the_speed_like_the_cli(flags, kwargs):
    # The CLI's --speed is the search's start; limit() takes no speed (it is the answer).
    kwargs = {k: v for k, v in kwargs.items() if k != "speed"}
    flags = [f for i, f in enumerate(flags) if f != "--speed" and flags[i - 1] != "--speed"]
    got = hrimpact.limit(**kwargs)
    assert got == cli_json("limit", *flags, "--json")
    assert got["searched"] == "speed"
    assert got["bound"] in ("fail", "invalid", "range", "none")
    if got["bound"] in ("fail", "invalid"):
        assert 0 < got["speed"] <= kwargs.get("max_speed", 1.0)


@pytest.mark.parametrize("fn,flags,kwargs,field", [
    ("limit", ["--model", "pmla", "--region", "lower-arm", "--motion", "profile", "--profile",
               "x.csv"],
     dict(model="pmla", region="lower-arm", motion="profile", profile="x.csv"), "x.csv"),
    ("limit", ["--model", "pmla", "--region", "lower-arm", "--motion", "reactive",
               "--detect-force", "30", "--brake", "3", "--decel", "3"],
     dict(model="pmla", region="lower-arm", motion="reactive", detect_force=30, brake=3,
          decel=3), "decel"),
    ("limit", ["--model", "pmla", "--region", "lower-arm", "--motion", "reactive",
               "--detect-force", "30", "--brake", "3", "--max-depth", "20mm"],
     dict(model="pmla", region="lower-arm", motion="reactive", detect_force=30, brake=3,
          max_depth="20mm"), "max_depth"),
    ("assess", ["--model", "pmla", "--region", "lower-arm", *REACTIVE_FLAGS, "--decel", "3"],
     dict(model="pmla", region="lower-arm", decel=3, **REACTIVE), "decel"),
    ("assess", ["--model", "pmla", "--region", "lower-arm", "--motion", "reactive", "--speed",
                "0.25", "--brake", "3"],
     dict(model="pmla", region="lower-arm", motion="reactive", speed=0.25, brake=3),
     "detect_force"),
    ("assess", ["--model", "pmla", "--region", "lower-arm", "--motion", "profile"],
     dict(model="pmla", region="lower-arm", motion="profile"), "profile"),
])
def test_motion_errors_name_the_argument_the_cli_refuses(fn, flags, kwargs, field):
    with pytest.raises(hrimpact.InputError) as e:
        getattr(hrimpact, fn)(**kwargs)
    assert str(e.value).startswith(field), str(e.value)
    assert cli_error(fn, *flags)  # refused there too (exit 2)


def test_profile_file_error_names_file_line_col(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,s\n0,0\n0.1,x\n")
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.assess("pmla", region="lower-arm", motion="profile", profile=bad)
    assert str(e.value) == cli_error("assess", "--model", "pmla", "--region", "lower-arm",
                                     "--motion", "profile", "--profile", bad)
    assert str(e.value).startswith(f"{bad}:3:")


def test_limit_takes_no_depth_or_speed():
    for extra in (dict(depth=0.02), dict(speed=0.3)):
        with pytest.raises(TypeError, match="unexpected keyword argument"):
            hrimpact.limit("pmla", region="lower-arm", decel=3, **extra)
