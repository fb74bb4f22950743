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


@pytest.mark.parametrize("fn,flags,kwargs", [
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region", "skull"],
     dict(model="pmla", depth=0.02, decel=3, region="skull")),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region", "hand"],
     dict(model="pmla", depth=0.02, decel=3, region="hand")),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region",
                "lower-arm", "--area", "-1"],
     dict(model="pmla", depth=0.02, decel=3, region="lower-arm", area=-1)),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--speed", "0.3", "--decel", "3",
                "--region", "lower-arm"],
     dict(model="pmla", depth=0.02, speed=0.3, decel=3, region="lower-arm")),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "0", "--region",
                "lower-arm"],
     dict(model="pmla", depth=0.02, decel=0, region="lower-arm")),
    ("assess", ["--model", "pmla", "--depth", "20mm", "--decel", "3", "--region",
                "lower-arm", "--site", "elbow"],
     dict(model="pmla", depth=0.02, decel=3, region="lower-arm", site="elbow")),
    ("limit", ["--model", "pmla", "--decel", "3", "--region", "lower-arm", "--max-depth",
               "20mm", "--max-speed", "0.3"],
     dict(model="pmla", decel=3, region="lower-arm", max_depth=0.02, max_speed=0.3)),
    ("limit", ["--model", "pmla", "--decel", "3", "--region", "lower-arm", "--t-end", "-1"],
     dict(model="pmla", decel=3, region="lower-arm", t_end=-1)),
])
def test_errors_are_the_clis_with_argument_names(fn, flags, kwargs):
    with pytest.raises(hrimpact.InputError) as e:
        getattr(hrimpact, fn)(iso_data=ISO, **kwargs)
    cli = cli_error(fn, *flags, "--iso-data", ISO)
    assert str(e.value) == cli.replace("--allow-other-region", "allow_other_region").replace(
        "--max-depth", "max_depth").replace("--max-speed", "max_speed").replace(
        "--t-end", "t_end").replace("--", "")
    assert isinstance(e.value, ValueError)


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
