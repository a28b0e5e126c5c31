"""skylum.fit over every model the catalogue declares fittable, and model="all", against the
command line (`skylum fit --format json`): the same specs and errors."""

import json

import pytest

import skylum
from conftest import run_cli


def cli_fits(cli, args):
    p = run_cli(cli, ["fit", *args, "--format", "json"])
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)["targets"][0]["fits"]


def test_fittable_models_come_from_the_catalogue():
    names = skylum.fittable_models()
    assert names == [m["name"] for m in skylum.models() if m["fit"]]
    assert {"preetham", "cie", "perez", "hosek", "physical"} <= set(names)
    hosek = next(m for m in skylum.models() if m["name"] == "hosek")["fit"]
    assert [p["key"] for p in hosek["params"]] == ["T", "albedo"]
    assert hosek["level"] == {"kind": "own"}
    perez = next(m for m in skylum.models() if m["name"] == "perez")["fit"]
    assert perez["level"] == {"kind": "solved", "key": "Dv"}
    assert perez["params"][0]["scan"]["kind"] == "levels"


@pytest.mark.parametrize(
    "model, target, sun, error",
    [
        ("hosek", "hosek:T=5.2,albedo=0.4", 45, "absolute"),
        ("hosek", "hosek:T=5.2,albedo=0.4", 45, "relative"),
        ("perez", "perez:epsilon=2,delta=0.3,Dv=15000", 30, "relative"),
    ],
)
def test_hosek_and_perez_fit_as_the_command_line_does(cli, model, target, sun, error):
    r = skylum.fit(model, target, sun_zenith=sun, error=error, grid=30)
    want = cli_fits(cli, ["--model", model, "--to", target, "--sun-zenith", str(sun),
                          "--error", error, "--grid", "30"])[0]
    assert r.model == model and r.measure == want["measure"]
    assert r.best.spec == want["best"]["spec"]
    assert r.best.error == want["best"]["error"]
    assert (r.runner_up and r.runner_up.spec) == (want["runner_up"] and want["runner_up"]["spec"])
    assert r.best.error < 1e-3  # recovered from the model's own sky


def test_perez_recovers_its_bin_brightness_and_level():
    r = skylum.fit("perez", "perez:epsilon=5,delta=0.15,Dv=30000", sun_zenith=50, grid=30)
    # epsilon 5 is in bin 7 (4.5..6.2), named by its lower bound.
    assert r.best.spec.startswith("perez:epsilon=4.5,delta=0.15")
    assert len(r.curve) == 8


def test_all_is_ranked_as_the_command_line_ranks(cli):
    rs = skylum.fit("all", "cie:type=12,Lz=5000", sun_zenith=40, grid=12)
    assert [r.model for r in rs] != [] and len(rs) == len(skylum.fittable_models())
    errors = [r.best.error for r in rs]
    assert errors == sorted(errors)
    assert rs[0].best.spec == "cie:type=12,Lz=5000"
    fits = cli_fits(cli, ["--model", "all", "--to", "cie:type=12,Lz=5000", "--sun-zenith", "40",
                          "--grid", "12", "--error", "relative"])
    ranking = fits[0]["ranking"]
    assert [e["model"] for e in ranking] == [r.model for r in rs]
    assert [e["best"]["spec"] for e in ranking] == [r.best.spec for r in rs]
    assert [e["best"]["error"] for e in ranking] == errors


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_kider_sample_0_is_left_out_by_default_as_on_the_command_line(kider_root, cli):
    cap = kider_root / "2013-05-27___11.00.00"
    if not cap.is_dir():
        pytest.skip("no capture 2013-05-27___11.00.00")
    m = skylum.read_measured(cap)
    assert m.bad[0] and "left out by default" in m.bad_reasons[0]
    assert any("sample 0 left out by default" in n for n in m.notes)
    kept = skylum.read_measured(cap, bad="none")
    assert not kept.bad.any()
    for model in ("hosek", "perez", "cie"):
        r = skylum.fit(model, cap)
        want = cli_fits(cli, ["--model", model, "--to", str(cap), "--error", "relative"])[0]
        assert r.best.spec == want["best"]["spec"], model
        assert r.best.error == want["best"]["error"], model
    r = skylum.fit("cie", cap, bad="none")
    want = cli_fits(cli, ["--model", "cie", "--to", str(cap), "--bad", "none"])[0]
    assert r.best.spec == want["best"]["spec"] and r.best.error == want["best"]["error"]
    with pytest.raises(ValueError, match="sample indices or 'none'"):
        skylum.read_measured(cap, bad="some")
