"""Bad input raises ValueError naming the first bad element; diagnostics come once per call."""

import datetime as dt
import warnings

import numpy as np
import pytest

import skylum

SKY = skylum.Sky("preetham:T=2.4", sun_zenith=50)


def test_nan_zenith_names_the_first_bad_index():
    z = np.full(100, 30.0)
    z[17] = np.nan
    z[50] = 200
    with pytest.raises(ValueError) as e:
        SKY.eval(z, 0)
    assert str(e.value) == "zenith_deg[17]: view zenith = NaN is not valid: expected 0..=90 deg"


def test_out_of_range_in_2d_names_the_multi_index():
    z = np.zeros((3, 4))
    z[2, 1] = -5
    z[2, 3] = 95
    with pytest.raises(ValueError, match=r"^zenith_deg\[2, 1\]: view zenith = -5 is not valid"):
        SKY.eval(z, 0)


def test_bad_azimuth_and_broadcast_scalar():
    a = np.array([0.0, np.inf, 3.0])
    with pytest.raises(ValueError) as e:
        SKY.eval(10, a)
    assert str(e.value).startswith("azimuth_deg[1]: view azimuth = inf is not valid")
    with pytest.raises(ValueError, match=r"^zenith_deg: view zenith = 91"):
        SKY.eval(91, 0)


def test_sun_errors():
    with pytest.raises(ValueError, match="sun_zenith/sun_azimuth: sun zenith = 95"):
        skylum.Sky("preetham:T=2", sun_zenith=95)
    with pytest.raises(ValueError, match="missing lon, time"):
        skylum.Sky("preetham:T=2", lat=40)
    with pytest.raises(ValueError, match="not both"):
        skylum.Sky("preetham:T=2", sun_zenith=30, lat=40, lon=0, time="2024-01-01T12:00:00Z")
    with pytest.raises(ValueError, match="naive datetime"):
        skylum.Sky("preetham:T=2", lat=40, lon=0, time=dt.datetime(2024, 6, 1, 12))
    with pytest.raises(ValueError, match="RFC 3339"):
        skylum.Sky("preetham:T=2", lat=40, lon=0, time="noon")
    with pytest.raises(ValueError, match="below the horizon"):
        skylum.Sky("preetham:T=2", lat=48, lon=16, time="2024-01-01T00:00:00+01:00")
    with pytest.raises(ValueError, match="sun's position is needed"):
        skylum.Sky("preetham:T=2")


def test_warnings_once_per_call_not_per_direction():
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        sky = skylum.Sky("preetham:T=1.1", sun_zenith=40)  # outside the fit, B > 0, F0 < 0
        made = len(w)
        assert made == len(sky.diagnostics) >= 2
        assert all(issubclass(x.category, skylum.SkylumWarning) for x in w)
        # The horizon row diverges: 1000 bad directions, one warning with a count.
        r = sky.eval(np.full(1000, 90.0), np.linspace(0, 360, 1000))
        per_call = w[made:]
    assert len(per_call) == 1 == len(r.diagnostics)
    d = r.diagnostics[0]
    # Relative luminance and luminance are both infinite in each of the 1000 directions: one
    # finding, counted 2000 times, as `skylum eval` counts it.
    assert d.kind == "non-finite" and d.count == 2000
    assert "and 1999 more" in str(per_call[0].message)
    assert per_call[0].filename == __file__  # points at the caller


def test_warnings_can_be_filtered_and_a_clean_sky_is_silent():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        clean = skylum.Sky("preetham:T=3", sun_zenith=30)
        assert clean.diagnostics == []
        clean.eval(np.linspace(0, 90, 100), 0)
        warnings.filterwarnings("ignore", category=skylum.SkylumWarning)
        skylum.Sky("preetham:T=12", sun_zenith=80).eval([0, 45], 0)


def test_negative_luminance_is_counted():
    # Preetham T = 12 at a low sun: the zenith luminance is negative, so is every direction.
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        sky = skylum.Sky("preetham:T=12", sun_zenith=90)
        n0 = len(w)
        r = sky.eval(np.linspace(0, 80, 50), 0)
        kinds = [d.kind for d in r.diagnostics]
        assert len(w) - n0 == len(r.diagnostics)
    assert "negative-luminance" in kinds
    neg = next(d for d in r.diagnostics if d.kind == "negative-luminance")
    assert neg.count == int(np.count_nonzero((r.luminance < 0) | (r.relative < 0)))
