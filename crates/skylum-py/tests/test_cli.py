"""The Python package against the `skylum` command line: the same bits for the same
directions, the same catalogue, the same comparison numbers, the same error messages."""

import json

import numpy as np
import pytest

import skylum
from conftest import run_cli

SPECS = [
    ("preetham:T=2.4", 60.0, 0.0),
    ("preetham:T=3.7,coefficients=code", 35.0, 123.0),
    ("preetham-cie:T=6", 70.0, 350.0),
    ("cie:type=12,Dv=20000", 40.0, 200.0),
    ("cie:type=7", 20.0, 10.0),
    ("cie:type=16,Lz=2000", 50.0, 0.0),
    ("perez:dni=600,dhi=150,doy=172", 45.0, 180.0),
    ("hosek:T=3,albedo=0.1", 30.0, 90.0),
]


def directions(n=400, seed=7):
    rng = np.random.default_rng(seed)
    z = rng.uniform(0, 90, n)
    a = rng.uniform(-200, 560, n)
    # The zenith, the horizon, whole degrees.
    z[:5] = [0, 90, 45, 89.999999, 1e-9]
    a[:5] = [0, 360, -90, 12.5, 720]
    return z, a


def bits(v):
    return np.asarray(v, dtype=np.float64).view(np.uint64)


def cli_eval(cli, spec, sz, sa, z, a):
    rows = "".join(f"{zi!r},{ai!r}\n" for zi, ai in zip(z.tolist(), a.tolist()))
    p = run_cli(
        cli,
        ["eval", "--model", spec, "--sun-zenith", repr(sz), "--sun-azimuth", repr(sa), "--format", "json",
         "--precision", "full"],
        stdin="zenith_deg,azimuth_deg\n" + rows,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def col(doc, key):
    # null: not available; the strings "NaN", "inf", "-inf": not finite.
    return np.array([np.nan if s[key] is None else float(s[key]) for s in doc["samples"]], dtype=np.float64)


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
@pytest.mark.parametrize("spec,sz,sa", SPECS)
def test_eval_is_bit_identical_to_skylum_eval(cli, spec, sz, sa):
    z, a = directions()
    doc = cli_eval(cli, spec, sz, sa, z, a)
    r = skylum.Sky(spec, sun_zenith=sz, sun_azimuth=sa).eval(z, a)
    for key in ("luminance", "relative", "x", "y"):
        want = col(doc, key)
        got = getattr(r, key)
        nan = np.isnan(want)
        assert np.array_equal(nan, np.isnan(got)), key
        assert np.array_equal(bits(got[~nan]), bits(want[~nan])), (
            f"{spec} {key}: {np.count_nonzero(bits(got[~nan]) != bits(want[~nan]))} values differ"
        )
    zl = skylum.Sky(spec, sz, sa).zenith().luminance
    assert (doc["zenith_luminance"] is None and np.isnan(zl)) or doc["zenith_luminance"] == zl


def test_eval_csv_output_parses_to_the_same_bits(cli):
    # The CSV at --precision full too; the default (8 significant digits) to its digits.
    z, a = directions(50, seed=3)
    rows = "".join(f"{zi!r},{ai!r}\n" for zi, ai in zip(z.tolist(), a.tolist()))
    rounded = run_cli(cli, ["eval", "--model", "preetham:T=2.4", "--sun-zenith", "60"],
                      stdin="zenith_deg,azimuth_deg\n" + rows)
    assert rounded.returncode == 0, rounded.stderr
    lines = rounded.stdout.strip().splitlines()
    r8 = np.array([float(line.split(",")[lines[0].split(",").index("luminance")]) for line in lines[1:]])
    assert np.allclose(r8, skylum.Sky("preetham:T=2.4", sun_zenith=60).eval(z, a).luminance, rtol=1e-7, atol=0)
    p = run_cli(cli, ["eval", "--model", "preetham:T=2.4", "--sun-zenith", "60", "--precision", "full"],
                stdin="zenith_deg,azimuth_deg\n" + rows)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    header = lines[0].split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    r = skylum.Sky("preetham:T=2.4", sun_zenith=60).eval(z, a)
    got = r.luminance
    want = data[:, header.index("luminance")]
    assert np.array_equal(bits(got), bits(want))


def test_models_match_skylum_models_json(cli):
    p = run_cli(cli, ["models", "--format", "json"])
    assert p.returncode == 0, p.stderr
    assert skylum.models() == json.loads(p.stdout)


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_compare_matches_skylum_compare(cli):
    p = run_cli(cli, ["compare", "--a", "preetham:T=2.4", "--b", "cie:type=12,Dv=20000",
                      "--sun-zenith", "40", "--format", "json"])
    assert p.returncode == 0, p.stderr
    row = json.loads(p.stdout)["rows"][0]
    c = skylum.compare("preetham:T=2.4", "cie:type=12,Dv=20000", sun_zenith=40)
    assert c.quantity == row["quantity"]
    for k, v in row["stats"].items():
        assert c.stats[k] == v, k


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_fit_matches_skylum_fit(cli):
    p = run_cli(cli, ["fit", "--model", "preetham", "--to", "cie:type=12", "--sun-zenith", "40",
                      "--error", "relative", "--format", "json"])
    assert p.returncode == 0, p.stderr
    want = json.loads(p.stdout)["targets"][0]["fits"][0]
    f = skylum.fit("preetham", "cie:type=12", sun_zenith=40)
    assert f.best.spec == want["best"]["spec"]
    assert f.best.error == want["best"]["error"]
    runner = want["runner_up"]
    assert (f.runner_up is None) == (runner is None)
    if runner is not None:
        assert f.runner_up.spec == runner["spec"]


def test_sun_matches_skylum_sun(cli):
    p = run_cli(cli, ["sun", "--lat", "48.2", "--lon", "16.37", "--time", "2024-06-21T14:00:00+02:00",
                      "--format", "json", "--precision", "full"])
    assert p.returncode == 0, p.stderr
    want = json.loads(p.stdout)
    got = skylum.sun(48.2, 16.37, "2024-06-21T14:00:00+02:00")
    assert (got.zenith_deg, got.azimuth_deg) == (want["zenith_deg"], want["azimuth_deg"])


@pytest.mark.parametrize(
    "spec",
    ["preetham:T=0.5", "nosuch:T=2", "preetham:T=2,foo=1", "cie:type=17", "cie:type=12,Lz=1,Dv=2",
     "preetham", "cie:type=12,Lz=nan"],
)
def test_bad_specs_raise_the_cli_message(cli, spec):
    p = run_cli(cli, ["zenith", "--model", spec, "--sun-zenith", "30"])
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        skylum.Sky(spec, sun_zenith=30)
    msg = str(e.value)
    # The CLI prints `skylum: error: --model SPEC: MESSAGE`; Python `spec SPEC: MESSAGE`.
    assert msg.startswith(f"spec {spec}: ")
    assert p.stderr.strip() == "skylum: error: --model " + msg[len("spec "):]


def test_bad_directions_raise_the_cli_message(cli):
    p = run_cli(cli, ["eval", "--model", "preetham:T=2", "--sun-zenith", "30"],
                stdin="zenith_deg,azimuth_deg\n10,0\n95,0\n")
    assert p.returncode == 2
    sky = skylum.Sky("preetham:T=2", sun_zenith=30)
    with pytest.raises(ValueError) as e:
        sky.eval([10, 95], 0)
    assert str(e.value) == "zenith_deg[1]: view zenith = 95 is not valid: expected 0..=90 deg"
    # The CLI names the line where Python names the index; the message after it is the same.
    assert "<stdin>:3: view zenith = 95 is not valid: expected 0..=90 deg" in p.stderr


def test_bad_sun_raises_the_cli_message(cli):
    p = run_cli(cli, ["zenith", "--model", "preetham:T=2", "--sun-zenith", "100"])
    with pytest.raises(ValueError) as e:
        skylum.Sky("preetham:T=2", sun_zenith=100)
    # `--sun-zenith/--sun-azimuth: MESSAGE` and `sun_zenith/sun_azimuth: MESSAGE`.
    assert str(e.value) == "sun_zenith/sun_azimuth: sun zenith = 100 is not valid: expected 0..=90 deg"
    assert p.stderr.strip() == "skylum: error: --sun-zenith/--sun-azimuth: " + str(e.value).split(": ", 1)[1]
