"""hrimpact.robot against `hrimpact robot mass --json` and `robot map`."""

import os

import numpy as np
import pytest

import hrimpact
from conftest import cli_json, run_cli

UR5E = os.path.join(os.environ.get("HRIMPACT_SOURCE_DIR", "."), "data", "robots", "ur5e.urdf")
HOME = [0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0]


def test_mass_equals_cli():
    q = ",".join(f"{v:.17g}" for v in HOME)
    cli = cli_json("robot", "mass", "--urdf", UR5E, "--tip", "tool0", "--offset", "0,0,0.05",
                   "--q", q, "--direction", "0,0,-1", "--payload", "1", "--json")
    m = hrimpact.robot.mass(UR5E, tip="tool0", offset=(0, 0, 0.05), q=HOME,
                            direction=(0, 0, -1), payload=1.0)
    for key in ("effective_mass", "iso_effective_mass", "moving_mass", "payload", "speed_limit",
                "iso_speed_limit"):
        assert m[key] == cli[key], key
    assert list(m["position"]) == cli["position"]
    assert m["joints"] == cli["joints"]


def test_map_columns_and_errors():
    df = hrimpact.robot.map(UR5E, tip="tool0", seed=HOME, lower=(-0.7, -0.4, 0.3),
                            upper=(-0.3, 0.2, 0.3), steps=(5, 4, 1), direction=(0, 1, 0))
    assert len(df["x"]) == 20
    reach = np.asarray(df["reachable"], dtype=bool)
    assert reach.any()
    assert np.all(np.isfinite(np.asarray(df["effective_mass"])[reach]))
    with pytest.raises(hrimpact.InputError, match="tip: unknown link"):
        hrimpact.robot.mass(UR5E, tip="nowhere", q=HOME, direction=(1, 0, 0))
    with pytest.raises(hrimpact.InputError, match="q: "):
        hrimpact.robot.mass(UR5E, tip="tool0", q=[0.0], direction=(1, 0, 0))


def test_map_with_a_model_equals_the_cli_and_limit():
    kw = dict(tip="tool0", offset=(0, 0, 0.05), payload=1.0, seed=HOME,
              lower=(-0.5, -0.1333, 0.3), upper=(-0.3, -0.1333, 0.5), steps=(3, 1, 2),
              direction=(0, 0, -1))
    limit = dict(motion="reactive", detect_force=10, brake=5, max_speed=5)
    df = hrimpact.robot.map(UR5E, model="human", threads=2, **kw, **limit)
    cli = run_cli("robot", "map", "--urdf", UR5E, "--tip", "tool0", "--offset", "0,0,0.05",
                   "--payload", "1", "--seed", "0,-90deg,90deg,-90deg,-90deg,0",
                   "--box", "-0.5,-0.1333,0.3:-0.3,-0.1333,0.5", "--steps", "3,1,2",
                   "--direction", "0,0,-1", "--model", "human", "--motion", "reactive",
                   "--detect-force", "10", "--brake", "5", "--max-speed", "5", "--quiet")[1]
    rows = [line.split(",") for line in cli.splitlines()[2:]]
    speeds = np.asarray(df["model_speed"])
    assert len(rows) == len(speeds) == 6
    for row, v, b in zip(rows, speeds, list(df["model_bound"])):
        assert float(row[6]) == pytest.approx(v, rel=1e-8)  # the CSV's 9 digits
        assert row[7] == b
    # Each point is limit() with the finite robot mass m_u (here only through its m_u:
    # limit() has no robot mass of its own, so the limit must fall with a heavier payload).
    heavy = hrimpact.robot.map(UR5E, model="human", **{**kw, "payload": 4.0}, **limit)
    assert np.all(np.asarray(heavy["model_speed"]) < speeds)
    with pytest.raises(TypeError, match="need model="):
        hrimpact.robot.map(UR5E, **kw, motion="reactive")
    with pytest.raises(hrimpact.InputError, match="robot_mass: not used by map"):
        hrimpact.robot.map(UR5E, model="human", **kw, **limit, robot_mass=5)
    pushed = hrimpact.robot.map(UR5E, model="human", **kw, **limit, drive_force=20)
    assert np.all(np.asarray(pushed["model_speed"]) != speeds)
    with pytest.raises(hrimpact.InputError, match="drive_force: must be finite"):
        hrimpact.robot.map(UR5E, model="human", **kw, **limit, drive_force=-1)
    with pytest.raises(hrimpact.InputError, match="max_depth: not used by motion reactive"):
        hrimpact.robot.map(UR5E, model="pmla", **kw, **limit, max_depth=0.01)
