"""The reactive and profile motions of simulate / simulate_at against the tool, bit for bit."""

import numpy as np
import pytest

import hrimpact
from conftest import cli_error, cli_json

REACTIVE = ["--motion", "reactive", "--speed", "0.25", "--detect-force", "30", "--latency",
            "10ms", "--brake", "5"]
REACTIVE_KW = dict(motion="reactive", speed=0.25, detect_force=30, latency="10ms", brake=5)

MOTION_KWARGS = ("motion", "depth", "decel", "speed", "detect_force", "latency", "brake",
                 "after", "retract_speed", "profile", "contact")

KNOTS = np.array([[0.0, 0.0, 0.2], [0.05, 0.009, 0.15], [0.1, 0.014, 0.05], [0.15, 0.015, 0.0]])


def write_profile(path, knots, columns="t,s,v"):
    n = len(columns.split(","))
    path.write_text(columns + "\n" + "".join(",".join(repr(float(x)) for x in row[:n]) + "\n"
                                             for row in knots))
    return path


@pytest.mark.parametrize("model", ["pmla", "human"])
@pytest.mark.parametrize("after", [[], ["--after", "retract", "--retract-speed", "100mm/s"]])
def test_reactive_metrics_equal_cli(model, after):
    expected = cli_json("simulate", "--model", model, *REACTIVE, *after, "--metrics-json")
    kw = dict(REACTIVE_KW)
    if after:
        kw.update(after="retract", retract_speed="100mm/s")
    m = hrimpact.simulate(model, **kw).metrics
    assert m == expected
    assert m["motion"] == "reactive" and m["t_detect"] is not None
    for key in ("t_detect", "t_react", "t_stop", "stop_depth", "warnings"):
        assert key in m


def test_never_detected_gives_none_and_a_warning():
    m = hrimpact.simulate("pmla", motion="reactive", speed=0.25, detect_force=1000, brake=5,
                          t_end=0.5, samples=False).metrics
    assert m["t_detect"] is None and m["t_react"] is None and m["t_stop"] is None
    assert any(w.startswith("not detected") for w in m["warnings"])
    assert m == cli_json("simulate", "--model", "pmla", "--motion", "reactive", "--speed",
                         "0.25", "--detect-force", "1000", "--brake", "5", "--t-end", "0.5",
                         "--metrics-json")


def test_settled_window_is_the_clis_default():
    expected = cli_json("simulate", "--model", "pmla", *REACTIVE, "--metrics-json")
    assert hrimpact.simulate("pmla", t_end=None, **REACTIVE_KW).metrics == expected
    expected = cli_json("simulate", "--model", "pmla", "--depth", "20mm", "--decel", "3",
                        "--metrics-json")
    assert hrimpact.simulate("pmla", depth=0.02, decel=3, t_end=None).metrics == expected


@pytest.mark.parametrize("model", ["pmla", "human"])
def test_profile_csv_equals_cli(model, tmp_path):
    path = write_profile(tmp_path / "log.csv", KNOTS)
    expected = cli_json("simulate", "--model", model, "--motion", "profile", "--profile", path,
                        "--metrics-json")
    assert hrimpact.simulate(model, motion="profile", profile=path).metrics == expected
    assert hrimpact.simulate(model, motion="profile", profile=str(path)).metrics == expected


@pytest.mark.parametrize("columns", ["t,s,v", "t,s"])
def test_profile_arrays_equal_the_csv(columns, tmp_path):
    n = len(columns.split(","))
    path = write_profile(tmp_path / "log.csv", KNOTS, columns)
    expected = hrimpact.simulate("pmla", motion="profile", profile=path).metrics
    knots = KNOTS[:, :n]
    forms = [knots, np.asfortranarray(knots), tuple(knots.T), list(knots.T),
             dict(zip(columns.split(","), knots.T)), (KNOTS[:, 0].tolist(), KNOTS[:, 1])]
    if n == 3:
        forms.pop()
    for form in forms:
        assert hrimpact.simulate("pmla", motion="profile", profile=form).metrics == expected
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame(knots, columns=columns.split(","))
    assert hrimpact.simulate("pmla", motion="profile", profile=df).metrics == expected


def test_profile_samples_follow_the_knots():
    r = hrimpact.simulate_at("pmla", motion="profile", profile=KNOTS, times=KNOTS[:, 0])
    np.testing.assert_allclose(r.samples["s"], KNOTS[:, 1], rtol=0, atol=1e-15)
    assert r.metrics["motion"] == "profile" and r.metrics["knots"] == 4


def test_reactive_simulate_at_equals_grid():
    r = hrimpact.simulate("human", dt=0.01, **REACTIVE_KW)
    at = hrimpact.simulate_at("human", times=r.samples["t"], **REACTIVE_KW)
    assert at.metrics == r.metrics
    np.testing.assert_allclose(at.samples["force"], r.samples["force"], rtol=1e-12, atol=1e-12)


def test_bad_profile_csv_has_the_clis_file_line_message(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,s\n0,0\n0.1,0.01\n0.05,0.02\n")
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.simulate("pmla", motion="profile", profile=bad)
    assert str(e.value) == cli_error("simulate", "--model", "pmla", "--motion", "profile",
                                     "--profile", bad)
    assert str(e.value).startswith(f"{bad}:4:1: ")
    bad.write_text("t,s\n0,0\n0.1,ten\n")
    with pytest.raises(hrimpact.InputError, match=f"^{bad}:3:5: "):
        hrimpact.simulate("pmla", motion="profile", profile=bad)


@pytest.mark.parametrize("profile,message", [
    (np.array([[0, 0], [0.1, 0.01], [0.05, 0.02]]), "profile: row 3: "),
    (np.array([[0, 0.001], [0.1, 0.01]]), "profile: row 1: "),
    (np.array([[0, 0], [0.1, np.nan]]), "profile: row 2: "),
    (np.array([[0.0, 0.0]]), "profile: "),
    (np.zeros((3, 4)), "profile: expected a CSV path, an (n, 2) or (n, 3) array"),
    (np.zeros(3), "profile: expected a CSV path"),
    ((np.zeros(3), np.zeros(2)), "profile: t, s and v must have the same length"),
    ({"t": [0, 0.1]}, "profile: no column 's'"),
    ((np.zeros((2, 2)), np.zeros(2)), "profile: t must be a 1-D array"),
])
def test_bad_profile_arrays_raise_input_error(profile, message):
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.simulate("pmla", motion="profile", profile=profile)
    assert str(e.value).startswith(message), str(e.value)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("kwargs,flags", [
    (dict(motion="reactive", speed=0.25, detect_force=30), ["--motion", "reactive", "--speed",
                                                            "0.25", "--detect-force", "30"]),
    (dict(motion="reactive", speed=0.25, detect_force=30, brake=5, after="retract"),
     ["--motion", "reactive", "--speed", "0.25", "--detect-force", "30", "--brake", "5",
      "--after", "retract"]),
    (dict(motion="reactive", speed=0.25, detect_force=-30, brake=5),
     ["--motion", "reactive", "--speed", "0.25", "--detect-force", "-30", "--brake", "5"]),
    (dict(motion="reactive", speed=0.25, detect_force=30, brake=5, latency=-0.01),
     ["--motion", "reactive", "--speed", "0.25", "--detect-force", "30", "--brake", "5",
      "--latency", "-0.01"]),
    (dict(motion="reactive", speed=0.25, detect_force=30, brake=5, after="bounce"),
     ["--motion", "reactive", "--speed", "0.25", "--detect-force", "30", "--brake", "5",
      "--after", "bounce"]),
    (dict(motion="reactive", speed=0.25, detect_force=30, brake=5, depth=0.02),
     ["--motion", "reactive", "--speed", "0.25", "--detect-force", "30", "--brake", "5",
      "--depth", "0.02"]),
    (dict(depth=0.02, decel=3, brake=5), ["--depth", "0.02", "--decel", "3", "--brake", "5"]),
    (dict(depth=0.02, decel=3, motion="teleport"), ["--depth", "0.02", "--decel", "3",
                                                    "--motion", "teleport"]),
    (dict(motion="profile"), ["--motion", "profile"]),
])
def test_motion_errors_name_the_argument_the_cli_refuses(kwargs, flags):
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.simulate("pmla", **kwargs)
    cli = cli_error("simulate", "--model", "pmla", *flags)  # refused there too (exit 2)
    # The library's message (ResolveMotion), naming the keyword argument the flag sets.
    field = str(e.value).split(":")[0]
    assert field in MOTION_KWARGS, str(e.value)
    assert "--" not in str(e.value) and cli


def test_profile_arrays_refused_by_other_motions():
    with pytest.raises(hrimpact.InputError, match="^profile: not used by motion decel"):
        hrimpact.simulate("pmla", depth=0.02, decel=3, profile=KNOTS)
