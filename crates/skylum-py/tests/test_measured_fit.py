"""Measured scans read and fitted; fits to a spec and to arrays."""

import json

import numpy as np
import pytest

import skylum
from conftest import run_cli


def write_scan(path, sky, n=200, seed=1):
    rng = np.random.default_rng(seed)
    z = np.degrees(np.arccos(rng.uniform(0.05, 1.0, n)))
    a = rng.uniform(0, 360, n)
    lum = sky.eval(z, a).luminance
    lines = [f"# sun_zenith: {sky.sun_zenith}", f"# sun_azimuth: {sky.sun_azimuth}",
             "zenith_deg,azimuth_deg,luminance"]
    lines += [f"{zi!r},{ai!r},{li!r}" for zi, ai, li in zip(z.tolist(), a.tolist(), lum.tolist())]
    path.write_text("\n".join(lines) + "\n")
    return z, a, lum


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_a_csv_scan_of_a_preetham_sky_fits_back_to_its_turbidity(tmp_path):
    truth = skylum.Sky("preetham:T=3.3", sun_zenith=45, sun_azimuth=100)
    f = tmp_path / "scan.csv"
    z, a, lum = write_scan(f, truth)
    m = skylum.read_measured(f)
    assert len(m) == 200 and m.sun_zenith == pytest.approx(45)
    assert np.array_equal(m.luminance, lum)
    assert abs(m.solid_angle.sum() - 2 * np.pi) < 1e-9
    assert not m.bad.any() and np.isnan(m.x).all()
    for to in (str(f), f, m):
        r = skylum.fit("preetham", to, error="absolute")
        assert r.best.spec == "preetham:T=3.3" and r.best.error < 1e-9
    # The same from arrays.
    r = skylum.fit("preetham", zenith_deg=z, azimuth_deg=a, luminance=lum, sun_zenith=45,
                   sun_azimuth=100, error="absolute")
    assert r.best.spec == "preetham:T=3.3" and r.samples == 200


def test_fit_cie_to_a_spec():
    r = skylum.fit("cie", "cie:type=7,Lz=3000", sun_zenith=35)
    assert r.best.spec == "cie:type=7,Lz=3000" and r.best.error < 1e-9
    assert r.runner_up is not None and r.runner_up.error > r.best.error
    assert len(r.curve) == 16


def test_fit_refusals(tmp_path):
    with pytest.raises(ValueError, match="not a file or directory, and not a model spec"):
        skylum.fit("preetham", "nosuch:T=1", sun_zenith=30)
    with pytest.raises(ValueError, match="relative only"):
        skylum.fit("preetham", "cie:type=12", sun_zenith=30, error="absolute")
    with pytest.raises(ValueError, match="sun's position is needed"):
        skylum.fit("preetham", "cie:type=12")
    with pytest.raises(ValueError, match="model sun: expected one of preetham, .*perez.*, all"):
        skylum.fit("sun", "cie:type=12", sun_zenith=30)
    with pytest.raises(OSError):
        skylum.read_measured(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n10,0,100\n20,0,abc\n")
    with pytest.raises(ValueError, match=r"bad\.csv:4"):
        skylum.read_measured(bad)


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_a_kider_capture_is_read_and_fitted(kider_root, cli):
    cap = sorted(p for p in kider_root.iterdir() if p.is_dir() and any(p.glob("*.asd.rad.txt")))[0]
    m = skylum.read_measured(cap)
    assert len(m) >= 81 and m.sun_zenith is not None and m.time is not None
    assert abs(m.solid_angle[~m.bad].sum() - 2 * np.pi) < 1e-6
    assert np.all(m.luminance[~m.bad] >= 0) and np.isfinite(m.x[~m.bad]).all()
    assert any("azimuth offset" in n for n in m.notes)
    r = skylum.fit("preetham", m)
    # The same fit as `skylum fit --to CAPTURE`.
    p = run_cli(cli, ["fit", "--model", "preetham", "--to", str(cap), "--error", "relative",
                      "--format", "json"])
    assert p.returncode == 0, p.stderr
    want = json.loads(p.stdout)["targets"][0]
    assert r.samples == want["samples"]
    assert r.best.spec == want["fits"][0]["best"]["spec"]
    assert r.best.error == want["fits"][0]["best"]["error"]
    c = skylum.fit("cie", cap)
    assert c.best.spec.startswith("cie:type=")
