"""The test vectors of the Rust tests (crates/skylum/src/models/*.rs, shared/references/models.md),
through the Python interface."""

import numpy as np
import pytest

import skylum

# models.md section 3, "Zenith test vectors [C, paper coefficients]":
# T, theta_s -> Yz [kcd/m^2], xz, yz (as crates/skylum/src/models/preetham.rs).
PREETHAM_ZENITH = [
    (2.0, 0.0, 15.500672, 0.266740, 0.277200),
    (2.0, 30.0, 5.886743, 0.251421, 0.255924),
    (2.0, 60.0, 3.487327, 0.238013, 0.241988),
    (3.0, 30.0, 10.413087, 0.253434, 0.259793),
    (6.0, 60.0, 9.585270, 0.265468, 0.281789),
    (10.0, 85.0, 2.503446, 0.310683, 0.337436),
]


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
@pytest.mark.parametrize("t,ts,yz,xz,ycz", PREETHAM_ZENITH)
def test_preetham_zenith_vectors(t, ts, yz, xz, ycz):
    sky = skylum.Sky(f"preetham:T={t}", sun_zenith=ts)
    z = sky.zenith()
    assert abs(z.luminance - yz * 1000.0) < 1e-3
    assert abs(z.x - xz) < 1e-6 and abs(z.y - ycz) < 1e-6
    assert z.relative == 1.0
    # The zenith through eval is the same value.
    r = sky.eval(0.0, 0.0)
    assert r.luminance == pytest.approx(z.luminance, rel=1e-12)


def test_preetham_negative_zenith_luminance_is_reported():
    # models.md section 3 pitfalls: at theta_s = 90, Yz = 2.4192 - 0.2155 T kcd/m^2; T = 12 gives
    # -0.1668 kcd/m^2.
    with pytest.warns(skylum.SkylumWarning) as w:
        sky = skylum.Sky("preetham:T=12", sun_zenith=90)
    assert abs(sky.zenith().luminance - (-166.8)) < 1e-9
    kinds = {d.kind for d in sky.diagnostics}
    assert {"non-positive-zenith-luminance", "haze", "sun-near-horizon", "outside-fitted-range"} <= kinds
    assert len(w) == len(sky.diagnostics)


def test_cie_colour_science_vectors():
    # colour-science test_cie2003.py: sun Zs = 30, alpha_s = 0; view Z = 45, alpha = 180.
    s1 = skylum.Sky("cie:type=1", sun_zenith=30)
    s12 = skylum.Sky("cie:type=12", sun_zenith=30)
    assert abs(s1.eval(45, 180).relative - 0.83258464279644) < 1e-12
    assert abs(s12.eval(45, 180).relative - 0.45445243068520) < 1e-12
    assert abs(s1.eval(0, 0).relative - 1.0) < 1e-15
    s5 = skylum.Sky("cie:type=5", sun_zenith=30)
    assert np.all(np.abs(s5.eval([10, 80, 90], [20, 300, 90]).relative - 1.0) < 1e-15)
    # Relative only: no luminance, no colour.
    r = s12.eval(45, 180)
    assert np.isnan(r.luminance) and np.isnan(r.x) and np.isnan(r.y)


# models.md: relative luminance of all 15 Perez-type CIE skies at (sun 30, view 45/180),
# (sun 30, view 60/0), (sun 60, view 80/90), as in crates/skylum/src/models/cie.rs.
CIE_A = [0.8325846428, 0.4997014405, 0.9067017224, 0.5441850996, 1.0, 0.6001809484, 0.4485942339,
         0.3419067502, 0.7669379924, 0.5732337257, 0.4369036993, 0.4544524307, 0.3593669238,
         0.3710115815, 0.2869259884]
CIE_B = [0.6651577006, 0.6651577006, 0.8178527486, 0.8178527486, 1.0, 1.0, 1.0, 1.0, 1.5769498104,
         1.5769498104, 1.5769498104, 1.7261490371, 1.7261490371, 1.8607079764, 1.8607079764]
CIE_C = [0.3586383085, 0.2916145289, 0.6765746602, 0.5501336475, 1.0, 0.8131159499, 0.7651007297,
         0.7081078223, 1.8410832747, 1.7323656696, 1.6033204963, 2.1762316861, 1.9793545994,
         2.6745888491, 2.2241947270]


@pytest.mark.parametrize("t", range(1, 16))
def test_cie_vectors_for_all_15_types(t):
    s30 = skylum.Sky(f"cie:type={t}", sun_zenith=30)
    s60 = skylum.Sky(f"cie:type={t}", sun_zenith=60)
    r = s30.eval([45, 60], [180, 0]).relative
    assert abs(r[0] - CIE_A[t - 1]) < 1e-9
    assert abs(r[1] - CIE_B[t - 1]) < 1e-9
    assert abs(s60.eval(80, 90).relative - CIE_C[t - 1]) < 1e-9


def test_cie_type_16_is_moon_spencer():
    s = skylum.Sky("cie:type=16", sun_zenith=40)
    r = s.eval([60, 90], 10).relative
    assert abs(r[0] - (1 + 2 * 0.5) / 3) < 1e-15
    assert abs(r[1] - 1 / 3) < 1e-15


def test_cie_absolute_luminance_scales_the_relative():
    s = skylum.Sky("cie:type=12,Lz=5000", sun_zenith=40)
    r = s.eval([0, 30, 70], [0, 90, 200])
    assert np.allclose(r.luminance, 5000 * r.relative, rtol=0, atol=1e-9)
    assert s.zenith().luminance == 5000


def test_spa_reference_case():
    # NREL SPA reference (Reda & Andreas 2004, table A4.1): 2003-10-17 12:30:30 -07:00, Golden
    # CO, with their pressure, temperature, height and Delta T: zenith 50.11162, azimuth 194.34024.
    p = skylum.sun(39.742476, -105.1786, "2003-10-17T12:30:30-07:00", elevation=1830.14,
                   pressure=820, temperature=11, delta_t=67)
    assert abs(p.zenith_deg - 50.11162) < 1e-4
    assert abs(p.azimuth_deg - 194.34024) < 1e-4
    assert p.above_horizon


def test_sun_from_a_datetime_equals_the_string():
    import datetime as dt
    t = dt.datetime(2003, 10, 17, 12, 30, 30, tzinfo=dt.timezone(dt.timedelta(hours=-7)))
    a = skylum.sun(39.742476, -105.1786, t)
    b = skylum.sun(39.742476, -105.1786, "2003-10-17T12:30:30-07:00")
    assert a == b
    sky = skylum.Sky("preetham:T=3", lat=39.742476, lon=-105.1786, time=t)
    # The sky takes the sun as `--lat --lon --time` do (SPA, sea level, refraction).
    assert sky.sun_zenith == pytest.approx(a.zenith_deg, abs=1e-12)
    assert sky.sun_azimuth == pytest.approx(a.azimuth_deg, abs=1e-12)


def test_models_catalogue():
    ms = skylum.models()
    names = [m["name"] for m in ms]
    assert names[:4] == ["preetham", "preetham-cie", "cie", "perez"]
    pre = ms[0]
    assert pre["colour"] is True
    assert pre["parameters"][0]["key"] == "T"
    assert "Preetham" in pre["source"]
