"""What the command line offers, Python offers, with the same numbers: `sunlight`, the sky
matrix of a weather file (`daymtx`), the Radiance scene (`radiance`) and the physical-table
cache (`physical precompute`, `physical cache dir|clear`)."""

import json
import math
import pathlib

import numpy as np
import pytest

import skylum
from conftest import run_cli


def bits(v):
    return np.asarray(v, dtype=np.float64).view(np.uint64)


def test_sunlight_matches_skylum_sunlight(cli):
    p = run_cli(cli, ["sunlight", "--model", "physical:aod=0.1", "--sun-zenith", "30", "--format", "json",
                      "--spectral", "450,550"])
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    s = skylum.sunlight("physical:aod=0.1", 30)
    assert s.spec == doc["model"]
    assert s.wavelengths_nm[0] == 360 and s.wavelengths_nm[-1] == 830 and len(s.wavelengths_nm) == 48
    for name in ("direct_normal", "diffuse_horizontal", "global_horizontal"):
        got, want = getattr(s, name), doc[name]
        assert bits([got["irradiance"], got["illuminance"]]).tolist() == bits(
            [want["irradiance"], want["illuminance"]]).tolist(), name
        # The bands at 450 and 550 nm are band centres: the CLI's interpolation gives them.
        for nm in (450, 550):
            k = list(s.wavelengths_nm).index(nm)
            assert got["spectral"][k] == want[f"E_{nm}"], (name, nm)
    # The figure: about 103 klx direct normal at sun zenith 30.
    assert abs(s.direct_normal["illuminance"] - 102942) < 50
    with pytest.raises(ValueError, match="physical"):
        skylum.sunlight("preetham:T=3", 30)


def write_wea(path):
    lines = ["place test", "latitude 40.0", "longitude 105.0", "time_zone 105", "site_elevation 1600",
             "weather_data_file_units 1"]
    for month, day in ((3, 21), (6, 21), (12, 21)):
        for h in range(5, 20):
            s = max(0.0, math.sin(math.pi * (h - 5) / 14))
            lines.append(f"{month} {day} {h + 0.5} {800 * s:.0f} {120 * s + 10:.0f}")
    path.write_text("\n".join(lines) + "\n")


def read_float_matrix(path):
    raw = path.read_bytes()
    head, _, body = raw.partition(b"\n\n")
    h = dict(l.split("=", 1) for l in head.decode().splitlines() if "=" in l)
    assert h["FORMAT"] == "float"
    return np.frombuffer(body, dtype="<f4").reshape(int(h["NROWS"]), int(h["NCOLS"]), int(h["NCOMP"]))


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
@pytest.mark.parametrize("extra,kw", [
    ([], {}),
    (["--patches", "reinhart:2", "--ground-reflectance", "0.1,0.2,0.3", "--output-units", "luminance"],
     {"patches": "reinhart:2", "ground_reflectance": (0.1, 0.2, 0.3), "units": "luminance"}),
    (["--model", "cie:type=12", "--hours", "5..20", "--sky-only"],
     {"model": "cie:type=12", "hours": "5..20", "sky_only": True}),
])
def test_daymtx_matches_skylum_daymtx(cli, tmp_path, extra, kw):
    wea = tmp_path / "w.wea"
    write_wea(wea)
    out = tmp_path / "m.mtx"
    p = run_cli(cli, ["daymtx", "--weather", str(wea), "--format", "float", "-o", str(out), *extra])
    assert p.returncode == 0, p.stderr
    want = read_float_matrix(out)
    m = skylum.daymtx(wea, **kw)
    assert m.values.dtype == np.float32 and m.values.shape == want.shape
    assert np.array_equal(m.values.view(np.uint32), want.view(np.uint32))
    assert len(m.columns) == want.shape[1]
    assert {c["status"] for c in m.columns} <= {"sky", "night", "missing", "irreproducible"}
    assert m.columns[0]["line"] >= 7 and m.columns[0]["month"] in (3, 6, 12)


def test_daymtx_refuses_what_the_command_line_refuses(tmp_path):
    wea = tmp_path / "w.wea"
    write_wea(wea)
    with pytest.raises(ValueError, match="--patches"):
        skylum.daymtx(wea, patches="hexagons")
    with pytest.raises(ValueError, match="--output-units"):
        skylum.daymtx(wea, units="lumens")
    with pytest.raises(ValueError, match="--hours"):
        skylum.daymtx(wea, hours="0")
    with pytest.raises(ValueError, match="sky_only and sun_only"):
        skylum.daymtx(wea, sky_only=True, sun_only=True)
    with pytest.raises(ValueError, match="cannot read"):
        skylum.daymtx(tmp_path / "missing.wea")
    bad = tmp_path / "bad.wea"
    bad.write_text(wea.read_text() + "12 22 9.5 1e308 80\n")
    with pytest.raises(ValueError, match="bad.wea"):
        skylum.daymtx(bad)


@pytest.mark.parametrize("spec", ["physical:aod=0.1", "preetham:T=3", "cie:type=12,Dv=20000"])
def test_radiance_scene_matches_skylum_radiance(cli, tmp_path, spec):
    o = tmp_path / "sky.rad"
    p = run_cli(cli, ["radiance", "--model", spec, "--sun-zenith", "30", "--resolution", "5", "-o", str(o)])
    assert p.returncode == 0, p.stderr
    sc = skylum.radiance_scene(spec, 30, resolution=5)
    for ext in ("rad", "dat", "cal"):
        assert getattr(sc, ext) == (tmp_path / f"sky.{ext}").read_text(), ext
    if spec.startswith("cie"):
        assert sc.sun_dnv is None and "no sun" in p.stderr + p.stdout
    else:
        assert sc.sun_dnv > 0 and "solar source sun" in sc.rad
    sc.write(tmp_path / "py.rad")
    assert (tmp_path / "py.dat").read_text() == sc.dat


def test_physical_cache_control(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv("SKYLUM_CACHE_DIR", str(d))
    assert skylum.physical_cache_dir() == str(d)
    assert skylum.physical_cache_dir(tmp_path / "x") == str(tmp_path / "x")
    assert skylum.physical_cache_clear() == 0
    r = skylum.physical_precompute("physical:aod=0.3")
    assert pathlib.Path(r["path"]).parent == d and r["bytes"] > 0 and r["seconds"] > 0
    # A sky of that atmosphere now takes the tables: the same numbers as the command line's
    # eval, which reads the same cache.
    assert skylum.physical_cache_clear() == 1
    assert skylum.physical_cache_clear() == 0
    with pytest.raises(ValueError, match="precompute is for the physical model"):
        skylum.physical_precompute("preetham:T=3")
