"""Campaign.load / fit / validate against the command-line tool."""

import re

import numpy as np
import pytest

import hrimpact
from conftest import PMLA_CAMPAIGN, cli_error, cli_json, run_cli


def test_campaign_arrays_are_views(pmla_campaign):
    c = pmla_campaign
    assert c.model == "pmla" and len(c) == len(c.experiments) == 30
    e = c["h20_a3"]
    assert e.name == "h20_a3" and e.depth == pytest.approx(0.02) and e.decel == 3.0
    t = e.t
    assert t.dtype == np.float64 and t.ndim == 1 and t[e.onset] == 0.0
    # No copy: two accesses share the campaign's own buffer, which is read-only.
    assert np.shares_memory(t, e.t)
    assert not t.flags.writeable
    ch = e.channels
    assert set(ch) == {"force", "omega", "disp"}
    assert all(a.shape == t.shape for a in ch.values())
    assert np.shares_memory(ch["force"], e.channels["force"])


def test_campaign_error_is_the_library_message(tmp_path):
    (tmp_path / "campaign.toml").write_text('model = "pmla"\n[[experiment]]\nname = "a"\n'
                                            'file = "missing.csv"\ndepth = 0.02\ndecel = 3\n')
    with pytest.raises(hrimpact.InputError) as e:
        hrimpact.Campaign.load(tmp_path)
    # The campaign is loaded before the parameter file is read.
    assert str(e.value) == cli_error("validate", "--campaign", tmp_path, "--params", "unused.toml")
    assert "missing.csv" in str(e.value)


def test_unknown_experiment(pmla_campaign):
    with pytest.raises(hrimpact.InputError, match="nope"):
        pmla_campaign["nope"]


@pytest.fixture(scope="module")
def quick_fit(pmla_campaign, tmp_path_factory):
    out = tmp_path_factory.mktemp("fit") / "fit.toml"
    cli = cli_json("fit", "--campaign", PMLA_CAMPAIGN, "--train", "h20_a3", "--method",
                   "fminsearch", "--fit", "Kr,br,b", "--max-evals", "60", "--json", "--quiet",
                   "--output", out)
    py = hrimpact.fit(pmla_campaign, train="h20_a3", method="fminsearch", fit=["Kr", "br", "b"],
                      max_evals=60)
    return cli, py, out


def test_fit_equals_cli(quick_fit):
    cli, py, _ = quick_fit
    assert [e["name"] for e in py.estimates] == [p["name"] for p in cli["parameters"]]
    for e, p in zip(py.estimates, cli["parameters"]):
        assert e["value"] == p["value"] and e["start"] == p["start"]
        assert py.params[e["name"]] == p["value"]
    assert py.criterion_value == cli["criterion_value"]
    assert py.evaluations == cli["evaluations"] and py.train == cli["train"]
    assert py.converged == cli["converged"]
    assert py.termination == cli["termination"] == "no_convergence"
    assert "\n" not in py.brief_report() and "termination: no_convergence" in py.brief_report()
    full = py.full_report()
    assert full.startswith("fit pmla on ") and "raise max_evals" in full
    assert "\n".join(cli["identifiability"]["summary"]) in full
    ident = py.identifiability
    assert ident.names == cli["identifiability"]["names"]
    assert ident.identifiable == cli["identifiability"]["identifiable"]
    assert ident.sensitivity == cli["identifiability"]["sensitivity"]


def test_fit_summary_saves_the_cli_parameter_file(quick_fit, tmp_path):
    _, py, out = quick_fit
    mine = tmp_path / "mine.toml"
    py.save(mine)
    # Everything but the wall-clock time.
    strip = lambda s: [re.sub(r"[0-9.]+ s$", "", l) for l in s.splitlines() if "seconds" not in l]
    assert strip(mine.read_text()) == strip(out.read_text())


def test_validate_equals_cli(pmla_campaign, quick_fit):
    _, py, out = quick_fit
    cli = cli_json("validate", "--campaign", PMLA_CAMPAIGN, "--params", out, "--json")
    rep = hrimpact.validate(pmla_campaign, py)
    assert len(rep.rows) == len(cli["experiments"])
    for r, c in zip(rep.rows, cli["experiments"]):
        assert r.name == c["name"] and r.train == c["train"]
        assert r.peak_force_model == c["peak_force_model"]
        assert r.err_peak_force_pct == c["err_peak_force_pct"]
        assert r.rmse == {k: v for k, v in c["rmse"].items() if v is not None}
    for group in ("held_out", "all"):
        mine, theirs = getattr(rep, group), cli["summary"][group]
        assert mine.count == theirs["count"]
        for q in ("force", "vel", "disp"):
            for stat in ("mean", "max"):
                v = getattr(mine, f"{stat}_{q}")
                assert (v if np.isfinite(v) else None) == theirs[f"{stat}_abs_err_{q}_pct"]
    # The same with the parameter file, whose [meta] names the training experiment.
    rep2 = hrimpact.validate(pmla_campaign, out)
    assert [r.train for r in rep2.rows] == [r.train for r in rep.rows]
    assert rep2.all.mean_force == rep.all.mean_force


def test_fit_needs_train(pmla_campaign):
    with pytest.raises(hrimpact.InputError, match="train"):
        hrimpact.fit(pmla_campaign, train=[])
    with pytest.raises(hrimpact.InputError, match="nope"):
        hrimpact.fit(pmla_campaign, train="nope")
