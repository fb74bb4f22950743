"""robot_mass=, drive_force= and contact_law= (docs/model.md §11-§12) against the tool: the
same typed request, the same numbers, the same refusals naming the argument."""

import numpy as np
import pytest

import hrimpact
from conftest import cli_error, cli_json, run_cli

REACTIVE = ["--motion", "reactive", "--speed", "0.3", "--detect-force", "50", "--latency",
            "10ms", "--brake", "5"]
REACTIVE_KW = dict(motion="reactive", speed=0.3, detect_force=50, latency="10ms", brake=5)


@pytest.mark.parametrize("model", ["pmla", "human"])
@pytest.mark.parametrize("body", [("10kg", 0), ("20", "15N")])
@pytest.mark.parametrize("law", [None, "hunt-crossley"])
def test_metrics_equal_cli(model, body, law):
    mass, drive = body
    args = ["--robot-mass", mass] + (["--drive-force", drive] if drive else [])
    kw = dict(REACTIVE_KW, robot_mass=mass, drive_force=drive or None)
    if law:
        args += ["--contact-law", law]
        kw["contact_law"] = law
    expected = cli_json("simulate", "--model", model, *REACTIVE, *args, "--metrics-json")
    m = hrimpact.simulate(model, **kw).metrics
    assert m == expected
    assert m["robot_mass"] == float(mass.rstrip("kg"))
    assert ("contact_law" in m) == (law is not None)


def test_samples_have_sdot_after_s_equal_cli(tmp_path):
    out = tmp_path / "s.csv"
    run_cli("simulate", "--model", "pmla", *REACTIVE, "--robot-mass", "10kg", "--output", out)
    header = out.read_text().splitlines()[0].split(",")
    cli = np.loadtxt(out, delimiter=",", skiprows=1)
    s = hrimpact.simulate("pmla", robot_mass=10, **REACTIVE_KW).samples
    assert list(s) == header and header[:3] == ["t", "s", "sdot"]
    np.testing.assert_allclose(s["sdot"], cli[:, 2], rtol=1e-9, atol=1e-12)
    assert "sdot" not in hrimpact.simulate("pmla", **REACTIVE_KW).samples


def test_assess_and_sweep_take_the_mass():
    a = hrimpact.assess("pmla", region="lower-arm", robot_mass="10kg", **REACTIVE_KW)
    cli = cli_json("assess", "--model", "pmla", *REACTIVE, "--robot-mass", "10kg",
                   "--region", "lower-arm", "--json")
    assert a["peak_force"] == cli["peak_force"] and a["verdict"] == cli["verdict"]
    assert a["iso_spring_model"] == cli["iso_spring_model"]
    assert a["iso_spring_model"]["robot_mass"] == 10
    lim = hrimpact.limit("pmla", region="lower-arm", decel=3, robot_mass=10, max_speed=1)
    cli_lim = cli_json("limit", "--model", "pmla", "--decel", "3", "--robot-mass", "10",
                       "--max-speed", "1", "--region", "lower-arm", "--json")
    assert lim["speed"] == cli_lim["speed"] and lim["iso_spring_model"] == cli_lim["iso_spring_model"]
    assert "iso_spring_model" not in hrimpact.assess("pmla", region="lower-arm", **REACTIVE_KW)
    s = hrimpact.sweep("pmla", depth=0.02, decel=3, robot_mass=(5, 20, 5))
    np.testing.assert_array_equal(s["robot_mass"], [5, 10, 15, 20])
    for m, f in zip(s["robot_mass"], s["peak_force"]):
        one = hrimpact.simulate("pmla", depth=0.02, decel=3, robot_mass=m, rtol=1e-6,
                                samples=False)
        assert f == pytest.approx(one.metrics["peak_force"], rel=1e-9)


@pytest.mark.parametrize("kw,flags", [
    (dict(robot_mass=-1), ["--robot-mass", "-1"]),
    (dict(robot_mass=0), ["--robot-mass", "0"]),
    (dict(drive_force=5), ["--drive-force", "5"]),
    (dict(robot_mass=10, after="retract", retract_speed=0.1),
     ["--robot-mass", "10", "--after", "retract", "--retract-speed", "0.1"]),
])
def test_bad_values_are_the_tools_message_naming_the_argument(kw, flags):
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.simulate("pmla", **dict(REACTIVE_KW, **kw))
    cli = cli_error("simulate", "--model", "pmla", *REACTIVE, *flags)
    # The same message, the field named as the argument there and as the flag here.
    assert str(e.value).split(":")[0] in ("robot_mass", "drive_force")
    assert cli.replace("--robot-mass", "robot_mass").replace("--drive-force", "drive_force") \
        .replace("--after", "after") == str(e.value)


def test_wrong_type_and_unknown_law_are_named():
    with pytest.raises(hrimpact.InputError, match="^robot_mass: 'heavy' is not a number"):
        hrimpact.simulate("pmla", robot_mass="heavy", **REACTIVE_KW)
    with pytest.raises(TypeError, match="robot_mass"):
        hrimpact.simulate("pmla", robot_mass=[10], **REACTIVE_KW)
    with pytest.raises(hrimpact.InputError, match="^contact_law: unknown contact law 'hertz'"):
        hrimpact.simulate("pmla", contact_law="hertz", **REACTIVE_KW)
    with pytest.raises(hrimpact.InputError, match="robot_mass"):
        hrimpact.RealtimeSession("pmla", robot_mass=10, **REACTIVE_KW)


def test_sweep_contact_law_sweeps_its_parameters():
    s = hrimpact.sweep("pmla", depth=0.02, decel=3, contact_law="hunt-crossley",
                       axes={"Kh": (2e4, 4e4, 1e4)})
    _, out, _ = run_cli("sweep", "--model", "pmla", "--depth", "20mm", "--decel", "3",
                        "--contact-law", "hunt-crossley", "--set", "Kh=2e4:4e4:1e4", "--quiet",
                        "--output", "-")
    cli = [float(line.split(",")[8]) for line in out.splitlines()[1:]]
    assert list(s["peak_force"]) == cli and list(s["Kh"]) == [2e4, 3e4, 4e4]
