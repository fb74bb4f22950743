"""simulate / simulate_at / params against the command-line tool, bit for bit."""

import numpy as np
import pytest

import hrimpact
from conftest import cli_error, cli_json, run_cli


@pytest.mark.parametrize("model,extra,kwargs", [
    # Both default to the same window: the robot's stop + settling (Resolve's).
    ("pmla", [], {}),
    ("human", [], {}),
    ("pmla", ["--contact", "unilateral", "--t-end", "0.3"], {"contact": "unilateral", "t_end": 0.3}),
    ("human", ["--set", "Kr=8000", "--set", "r=12cm"], {"params": {"Kr": 8000, "r": "12cm"}}),
    # --metrics-json stores no samples; DOP853 evaluates its dense-output stages (counted
    # in rhs_evals) only where output is taken, so the two match metrics-only.
    ("human", ["--method", "dop853"], {"method": "dop853", "samples": False}),
])
def test_metrics_equal_cli_json(model, extra, kwargs):
    expected = cli_json("simulate", "--model", model, "--depth", "20mm", "--decel", "3",
                        "--metrics-json", *extra)
    r = hrimpact.simulate(model, depth=0.02, decel=3.0, **kwargs)
    assert r.metrics == expected  # same keys, floats equal to the last bit
    assert r.events == expected["events"]
    assert r.status == "ok"


def test_unknown_method_is_refused_by_name():
    with pytest.raises(hrimpact.InputError, match=r"^method: unknown integrator 'rk4'"):
        hrimpact.simulate("pmla", depth=0.02, decel=3.0, method="rk4")


def test_depth_with_unit_equals_metres():
    a = hrimpact.simulate("pmla", depth="20mm", decel=3, samples=False).metrics
    b = hrimpact.simulate("pmla", depth=0.02, decel=3, samples=False).metrics
    assert a == b


@pytest.mark.parametrize("model", ["pmla", "human"])
def test_samples_equal_cli_csv(model, tmp_path):
    out = tmp_path / "s.csv"
    run_cli("simulate", "--model", model, "--depth", "15mm", "--decel", "2", "--dt", "0.002",
            "--t-end", "0.5", "--output", out)
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    s = hrimpact.simulate(model, depth=0.015, decel=2, dt=0.002, t_end=0.5).samples
    assert list(s) == header
    n = len(lines) - 1
    for name, a in s.items():
        assert a.shape == (n,)
        assert a.flags.c_contiguous and a.flags.owndata
        assert a.dtype == (np.int32 if name.startswith("mode") else np.float64)
    # The CLI prints t with %.9g and the rest with %.12g: the same text from the arrays.
    for i in (0, 1, n // 2, n - 1):
        row = [f"{s['t'][i]:.9g}"] + [
            str(int(s[c][i])) if c.startswith("mode") else f"{s[c][i]:.12g}" for c in header[1:]]
        assert ",".join(row) == lines[i + 1]


def test_arrays_built_once_and_cached():
    r = hrimpact.simulate("pmla", depth=0.02, decel=3)
    assert r.samples is r.samples
    assert r.samples["force"] is r.samples["force"]
    assert r.metrics is r.metrics


def test_metrics_only_has_no_samples():
    r = hrimpact.simulate("pmla", depth=0.02, decel=3, samples=False)
    assert r.samples["t"].shape == (0,)
    assert r.metrics["peak_force"] == hrimpact.simulate("pmla", depth=0.02, decel=3).metrics["peak_force"]


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = hrimpact.simulate("human", depth=0.02, decel=3)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(r.samples)
    assert np.array_equal(df["force"].to_numpy(), r.samples["force"])


def test_simulate_at_equals_grid_samples():
    r = hrimpact.simulate("pmla", depth=0.02, decel=3, dt=0.01)
    times = r.samples["t"]
    at = hrimpact.simulate_at("pmla", times=times, depth=0.02, decel=3)
    for k in ("t", "force", "disp", "vel", "phi"):
        np.testing.assert_allclose(at.samples[k], r.samples[k], rtol=1e-12, atol=1e-15)
    assert at.metrics == r.metrics


def test_simulate_at_before_contact_is_rest():
    at = hrimpact.simulate_at("pmla", times=np.array([-0.01, 0.0, 0.01]), depth=0.02, decel=3)
    assert at.samples["force"][0] == 0.0 and at.samples["disp"][0] == 0.0
    assert at.samples["t"].tolist() == [-0.01, 0.0, 0.01]


def test_params_equal_cli_defaults():
    for model in ("pmla", "human"):
        text = run_cli("params", "--model", model)[1]
        values = {}
        for line in text.splitlines():
            line = line.split("#")[0].strip()
            if "=" in line and not line.startswith("model"):
                k, v = (x.strip() for x in line.split("=", 1))
                values[k] = float(v)
        assert hrimpact.params(model) == values
        assert [p["name"] for p in hrimpact.param_info(model)] == list(values)


def test_params_file_and_its_error(tmp_path):
    good = tmp_path / "p.toml"
    good.write_text('model = "pmla"\nKr = 6000\n')
    a = hrimpact.simulate("pmla", depth=0.02, decel=3, params=good, samples=False).metrics
    b = hrimpact.simulate("pmla", depth=0.02, decel=3, params={"Kr": 6000}, samples=False).metrics
    assert a == b
    bad = tmp_path / "bad.toml"
    bad.write_text('model = "pmla"\nKr = 6000\nKx = 1\n')
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.simulate("pmla", depth=0.02, decel=3, params=str(bad))
    assert str(e.value) == cli_error("simulate", "--model", "pmla", "--depth", "20mm",
                                     "--decel", "3", "--params", bad)
    assert str(e.value).startswith(f"{bad}:3:1: ")


@pytest.mark.parametrize("kwargs,needle", [
    ({"depth": -0.01, "decel": 3}, "depth"),
    ({"depth": 0.02, "decel": float("nan")}, "^decel: "),
    ({"depth": "20 furlongs", "decel": 3}, "depth"),
    ({"depth": 0.02, "decel": 3, "t_end": 1e6}, "t_end"),
    ({"depth": 0.02, "decel": 3, "contact": "sticky"}, "contact"),
    ({"depth": 0.02, "decel": 3, "params": {"Kx": 1.0}}, "Kx"),
    ({"depth": 0.02, "decel": 3, "params": {"Kr": -5.0}}, "Kr"),
    ({"depth": 0.02, "decel": 3, "motion": "teleport"}, "motion"),
])
def test_bad_input_raises_input_error(kwargs, needle):
    with pytest.raises(hrimpact.InputError, match=needle) as e:
        hrimpact.simulate("pmla", **kwargs)
    assert isinstance(e.value, ValueError)
    assert "\n" not in str(e.value)


def test_unknown_model():
    with pytest.raises(ValueError, match="unknown model 'elbow'"):
        hrimpact.simulate("elbow", depth=0.02, decel=3)


def test_numerical_failure_raises_simulation_error():
    # A tolerance double precision cannot meet: the integrator's step underflows.
    with pytest.raises(hrimpact.SimulationError) as e:
        hrimpact.simulate("pmla", depth=0.02, decel=3, rtol=1e-300)
    assert e.value.status in ("step_underflow", "too_many_steps")
    assert str(e.value).startswith(f"simulation failed ({e.value.status}): ")
    assert isinstance(e.value, RuntimeError)


def test_signature_is_keyword_only():
    with pytest.raises(TypeError, match="unexpected keyword argument 'dept'"):
        hrimpact.simulate("pmla", dept=0.02, decel=3)
    with pytest.raises(TypeError):
        hrimpact.simulate("pmla", 0.02, 3)
    with pytest.raises(TypeError, match="^t_end: expected a number or a str with a unit"):
        hrimpact.simulate("pmla", depth=0.02, decel=3, t_end=[1])
    with pytest.raises(hrimpact.InputError, match="^t_end: 'long' is not"):
        hrimpact.simulate("pmla", depth=0.02, decel=3, t_end="long")
    with pytest.raises(TypeError, match="times"):
        hrimpact.simulate_at("pmla", depth=0.02, decel=3)
    r = hrimpact.simulate(model="pmla", depth=0.02, decel=3, samples=False)
    assert r.model == "pmla"


def test_version_is_the_tools():
    assert run_cli("--version")[1].split() == ["hrimpact", hrimpact.__version__]


def test_speed_instead_of_depth_equals_cli():
    expected = cli_json("simulate", "--model", "pmla", "--speed", "0.3", "--decel", "3",
                        "--metrics-json")
    assert hrimpact.simulate("pmla", speed=0.3, decel=3).metrics == expected
    with pytest.raises(hrimpact.InputError, match="^depth: give the stop depth or the speed"):
        hrimpact.simulate("pmla", speed=0.3, depth=0.02, decel=3)
    with pytest.raises(hrimpact.InputError, match="depth"):
        hrimpact.simulate("pmla", decel=3)


def test_arguments_of_other_motions_are_refused():
    with pytest.raises(hrimpact.InputError, match="detect_force"):
        hrimpact.simulate("pmla", depth=0.02, decel=3, detect_force=50)
    with pytest.raises(hrimpact.InputError, match="reactive"):
        hrimpact.simulate("pmla", motion="reactive", speed=0.3, detect_force=50)


@pytest.mark.parametrize("depth,decel", [(0.02, 3), (0.1 + 0.2 - 0.29, 2.718281828459045),
                                         (0.0123456789012345, 1e-3), (1, 10000)])
def test_numbers_equal_their_text(depth, decel):
    # A number is the value; a str is read by the library's unit parser: the same scenario.
    a = hrimpact.simulate("pmla", depth=depth, decel=decel, samples=False).metrics
    b = hrimpact.simulate("pmla", depth=repr(depth), decel=repr(decel), samples=False).metrics
    assert a == b


@pytest.mark.parametrize("depth,decel", [(0.0, 3), (2.0, 3), (0.02, 0.0), (0.02, 1e5),
                                         (float("inf"), 3), (0.02, float("nan"))])
def test_bad_numbers_are_refused_naming_the_argument(depth, decel):
    # As a number (the library's request check) and as its text (the unit parser): both
    # refused, naming the same argument.
    with pytest.raises(hrimpact.InputError) as a:
        hrimpact.simulate("pmla", depth=depth, decel=decel)
    with pytest.raises(hrimpact.InputError) as b:
        hrimpact.simulate("pmla", depth=repr(depth), decel=repr(decel))
    field = str(a.value).split(":")[0]
    assert field in ("depth", "decel")
    assert str(b.value).split(":")[0] == field
