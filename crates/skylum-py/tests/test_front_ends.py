"""Every front end gives the same answer: for every model of the catalogue, the same spec and
directions give the same bits of luminance, relative luminance, chromaticity and spectral
radiance through the command line (`skylum eval --precision full [--spectral]`), the Python
package (`Sky.eval`, `Sky.spectrum`) and the viewer (`/api/eval.json?precision=full`), with the
physical-table cache empty and with the atmosphere's tables in it (each front end takes them
from the cache by the same policy)."""

import json
import os
import re
import subprocess
import urllib.parse
import urllib.request

import numpy as np
import pytest

import skylum
from conftest import run_cli

# One spec per model of the catalogue (the test below checks that none is missing).
SPECS = {
    "preetham": "preetham:T=2.4",
    "preetham-cie": "preetham-cie:T=4",
    "cie": "cie:type=12,Dv=20000",
    "perez": "perez:dni=600,dhi=150,doy=172",
    "hosek": "hosek:T=3,albedo=0.1",
    "physical": "physical:aod=0.1",
    "physical-fast": "physical-fast:aod=0.1",
}
SUN = (40.0, 0.0)
DIRS = [(30.0, 180.0), (0.0, 0.0), (75.0, 40.0), (89.5, 300.0)]
WAVELENGTHS = [450, 550, 650]


def bits(v):
    return np.asarray(v, dtype=np.float64).view(np.uint64)


def num(v):
    return np.nan if v is None else float(v)


@pytest.fixture(scope="module")
def cache_dirs(cli, tmp_path_factory):
    """An empty cache, and one holding the tables of physical:aod=0.1 (made by the command
    line's `physical precompute`)."""
    empty = tmp_path_factory.mktemp("cache-empty")
    full = tmp_path_factory.mktemp("cache-full")
    p = run_cli(cli, ["physical", "precompute", "--model", SPECS["physical"], "--cache-dir", str(full)])
    assert p.returncode == 0, p.stderr
    assert any(full.iterdir())
    return {"empty": empty, "full": full}


class Viewer:
    """`skylum view` on a free port, with its own environment."""

    def __init__(self, cli, env):
        self.proc = subprocess.Popen(
            [cli, "view", "--port", "0"], env=env, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True
        )
        line = self.proc.stderr.readline()
        m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
        assert m, line
        self.url = m.group(1)

    def eval(self, spec, z, a, spectral=None):
        q = {"spec": spec, "sun_zenith": SUN[0], "sun_azimuth": SUN[1], "zenith_deg": z, "azimuth_deg": a,
             "precision": "full"}
        if spectral:
            q["spectral"] = ",".join(repr(w) for w in spectral)
        url = self.url + "api/eval.json?" + urllib.parse.urlencode(q)
        with urllib.request.urlopen(url, timeout=120) as r:
            return json.loads(r.read())["values"][0]

    def close(self):
        self.proc.terminate()
        self.proc.wait(timeout=10)


def test_every_model_is_covered():
    assert sorted(SPECS) == sorted(m["name"] for m in skylum.models())


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
@pytest.mark.parametrize("cache", ["empty", "full"])
def test_cli_python_and_viewer_agree_bit_for_bit(cli, cache_dirs, cache, monkeypatch):
    cache_dir = str(cache_dirs[cache])
    monkeypatch.setenv("SKYLUM_CACHE_DIR", cache_dir)
    env = dict(os.environ, SKYLUM_CACHE_DIR=cache_dir)
    viewer = Viewer(cli, env)
    try:
        for name, spec in SPECS.items():
            spectra = next(m for m in skylum.models() if m["name"] == name)["spectra"]
            args = ["eval", "--model", spec, "--sun-zenith", repr(SUN[0]), "--sun-azimuth", repr(SUN[1]),
                    "--format", "json", "--precision", "full"]
            if spectra:
                args += ["--spectral", ",".join(repr(w) for w in WAVELENGTHS)]
            rows = "".join(f"{z!r},{a!r}\n" for z, a in DIRS)
            p = subprocess.run([cli, *args], input="zenith_deg,azimuth_deg\n" + rows, capture_output=True,
                               text=True, env=env, check=False)
            assert p.returncode == 0, p.stderr
            doc = json.loads(p.stdout)
            sky = skylum.Sky(spec, sun_zenith=SUN[0], sun_azimuth=SUN[1])
            z = np.array([d[0] for d in DIRS])
            a = np.array([d[1] for d in DIRS])
            r = sky.eval(z, a)
            for i, (zi, ai) in enumerate(DIRS):
                row = doc["samples"][i]
                v = viewer.eval(spec, zi, ai, WAVELENGTHS if spectra else None)
                for key, py in (("luminance", r.luminance), ("relative", r.relative), ("x", r.x), ("y", r.y)):
                    want = num(row[key])
                    got = [py[i], num(v[key])]
                    ctx = f"{spec} ({zi}, {ai}) {key}, cache {cache}: cli {want!r}, python {got[0]!r}, view {got[1]!r}"
                    if np.isnan(want):
                        assert all(np.isnan(g) for g in got), ctx
                    else:
                        assert bits(got).tolist() == bits([want, want]).tolist(), ctx
                if spectra:
                    want = [float(row[f"L_{w}"]) for w in WAVELENGTHS]
                    sp = sky.spectrum(zi, ai)
                    got_py = [float(sp.values[list(sp.wavelengths_nm).index(w)]) for w in WAVELENGTHS]
                    got_view = [float(x) for x in v["spectral"]]
                    ctx = f"{spec} ({zi}, {ai}) spectra, cache {cache}: cli {want}, python {got_py}, view {got_view}"
                    assert bits(got_py).tolist() == bits(want).tolist(), ctx
                    assert bits(got_view).tolist() == bits(want).tolist(), ctx
    finally:
        viewer.close()


def test_physical_spectrum_is_the_models_own_bands(cli):
    """The defect of issue 21: Python rebuilt the physical sky's spectrum from the CIE daylight
    basis (12 % off at 650 nm). Its own bands at 10 nm are the band values themselves."""
    sky = skylum.Sky("physical:aod=0.1", sun_zenith=40)
    full = sky.spectrum(30, 180, band="full")
    assert full.wavelengths_nm[0] == 360 and full.wavelengths_nm[-1] == 830
    p = run_cli(cli, ["eval", "--model", "physical:aod=0.1", "--sun-zenith", "40", "--format", "json",
                      "--precision", "full", "--spectral", "360..830:10"], stdin="zenith_deg,azimuth_deg\n30,180\n")
    assert p.returncode == 0, p.stderr
    row = json.loads(p.stdout)["samples"][0]
    want = [float(row[f"L_{w}"]) for w in range(360, 831, 10)]
    assert bits(full.values).tolist() == bits(want).tolist()
    # A visible-band spectrum is the same values cut to 380..780 nm.
    vis = sky.spectrum(30, 180)
    assert bits(vis.values).tolist() == bits(full.values[2:43]).tolist()


def test_envmap_sun_of_a_physical_sky_is_its_own_beam(cli):
    """The defect of issue 21: Python's envmap asked a physical sky for a Preetham turbidity
    sun. Now its sun is the model's direct beam, as `skylum envmap --sun`, and a turbidity is
    refused as the command line refuses `--sun-turbidity`."""
    size = (256, 128)
    with_sun = skylum.envmap("physical:aod=0.1", 30, 180, sun=True, size=size)
    sky_only = skylum.envmap("physical:aod=0.1", 30, 180, size=size)
    sun_only = skylum.envmap("physical:aod=0.1", 30, 180, sun=True, sky=False, size=size)
    assert with_sun.shape == sky_only.shape == (128, 256, 3)
    assert (with_sun != sky_only).any()
    # The disc's light: its pixels times their solid angles give the direct normal
    # illuminance `skylum sunlight` reports, within the disc's pixel coverage.
    h, w = sun_only.shape[:2]
    theta = (np.arange(h) + 0.5) * np.pi / h
    omega = (2 * np.pi / w) * (np.pi / h) * np.sin(theta)
    # Rec. 709 luminance of W m^-2 sr^-1 radiance, times 683 lm/W.
    y = 683.0 * (0.2126 * sun_only[..., 0] + 0.7152 * sun_only[..., 1] + 0.0722 * sun_only[..., 2])
    ev = float((y * omega[:, None]).sum())
    p = run_cli(cli, ["sunlight", "--model", "physical:aod=0.1", "--sun-zenith", "30", "--format", "json"])
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    dnv = next(v for k, v in _flatten(doc) if "direct_normal" in k and "illuminance" in k)
    assert abs(ev / dnv - 1) < 0.02, (ev, dnv)
    with pytest.raises(ValueError, match="sun_turbidity"):
        skylum.envmap("physical:aod=0.1", 30, 180, sun=True, sun_turbidity=3, size=size)
    # A model without a sun of its own still needs the turbidity.
    with pytest.raises(ValueError, match="sun_turbidity"):
        skylum.envmap("cie:type=12,Dv=20000", 30, 180, sun=True, size=size)


def _flatten(doc, prefix=""):
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _flatten(v, f"{prefix}{k}.")
    elif isinstance(doc, (int, float)) and not isinstance(doc, bool):
        yield prefix, doc


def test_envmap_sun_as_a_light_is_the_clis_sidecar(cli, tmp_path):
    """`envmap(sun="light")` gives what `skylum envmap --sun light` writes: the map without the
    sun, and the sun light of FILE.sun.json (all but the map's file name)."""
    size = (128, 64)
    img, light = skylum.envmap("physical:aod=0.1", 30, 135, sun="light", size=size)
    sky_only = skylum.envmap("physical:aod=0.1", 30, 135, size=size)
    # A black ground: the map without the sun is the sky alone, bit for bit.
    assert bits(img.astype(np.float64)).tolist() == bits(sky_only.astype(np.float64)).tolist()
    out = tmp_path / "sky.exr"
    p = run_cli(cli, ["envmap", "--model", "physical:aod=0.1", "--sun-zenith", "30", "--sun-azimuth", "135",
                      "--size", "128x64", "--sun", "light", "-o", str(out)])
    assert p.returncode == 0, p.stderr
    doc = json.loads((tmp_path / "sky.sun.json").read_text())
    doc.pop("map")
    assert light == doc
    assert light["mitsuba"]["dict"]["type"] == "directional"
    # With the metadata too, and in pbrt-v4's square equal-area layout.
    img2, meta, light2 = skylum.envmap("physical:aod=0.1", 30, 135, sun="light", size=(64, 64),
                                       layout="equal-area", metadata=True)
    assert img2.shape == (64, 64, 3) and meta and light2["zenith_deg"] == light["zenith_deg"]
    with pytest.raises(ValueError, match="sun"):
        skylum.envmap("physical:aod=0.1", 30, 135, sun="moon", size=size)
    with pytest.raises(ValueError, match="square|equal-area"):
        skylum.envmap("physical:aod=0.1", 30, 135, layout="equal-area", size=(64, 32))
