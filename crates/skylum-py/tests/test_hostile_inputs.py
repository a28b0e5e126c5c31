"""Input a user may give by mistake: numbers as strings or bools are refused with the
parameter's name; numpy masked arrays are honoured (masked directions are not evaluated and
come back masked; masked samples are left out of a fit)."""

import numpy as np
import pytest

import skylum


@pytest.mark.parametrize("bad", ["30", b"30", True, np.bool_(True)])
def test_a_sun_angle_that_is_not_a_number_is_refused(bad):
    with pytest.raises(ValueError, match="sun_zenith .* not a number"):
        skylum.Sky("preetham:T=3", sun_zenith=bad)
    with pytest.raises(ValueError, match="sun_azimuth .* not a number"):
        skylum.Sky("preetham:T=3", sun_zenith=30, sun_azimuth=bad)
    # Numbers of every numpy kind still pass.
    for ok in (30, 30.0, np.float32(30), np.int64(30)):
        assert skylum.Sky("preetham:T=3", sun_zenith=ok).zenith().luminance > 0


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_masked_directions_are_not_evaluated_and_come_back_masked():
    sky = skylum.Sky("preetham:T=3", sun_zenith=40)
    # A masked 1e9 (not a zenith angle) would be refused if it were evaluated.
    z = np.ma.array([0.0, 30.0, 1e9, 60.0], mask=[False, False, True, False])
    r = sky.eval(z, 180.0)
    assert isinstance(r.luminance, np.ma.MaskedArray)
    assert r.luminance.mask.tolist() == [False, False, True, False]
    plain = sky.eval(np.array([0.0, 30.0, 60.0]), 180.0)
    assert np.array_equal(r.luminance.compressed(), plain.luminance)
    assert np.array_equal(r.x.compressed(), plain.x)
    # A mask on the azimuths, broadcast against the zeniths.
    a = np.ma.array([[0.0], [np.nan]], mask=[[False], [True]])
    r2 = sky.eval(np.array([10.0, 20.0]), a)
    assert r2.relative.shape == (2, 2) and r2.relative.mask.tolist() == [[False, False], [True, True]]
    # Everything masked: nothing evaluated, all masked.
    r3 = sky.eval(np.ma.array([1e9], mask=[True]), 0.0)
    assert r3.luminance.mask.all()
    # Spectra too, the mask over the wavelength axis.
    sp = sky.spectrum(z, 180.0)
    assert sp.values.shape == (4, len(sp.wavelengths_nm))
    assert sp.values.mask[2].all() and not sp.values.mask[0].any()
    # Without a mask the results stay plain arrays.
    assert not isinstance(sky.eval([0.0, 30.0], 180.0).luminance, np.ma.MaskedArray)


@pytest.mark.filterwarnings("ignore::skylum.SkylumWarning")
def test_masked_samples_are_left_out_of_a_fit():
    truth = skylum.Sky("cie:type=12,Lz=5000", sun_zenith=40)
    rng = np.random.default_rng(3)
    z = rng.uniform(0, 85, 300)
    a = rng.uniform(0, 360, 300)
    lum = np.asarray(truth.eval(z, a).luminance)
    bad = np.zeros(300, dtype=bool)
    bad[::7] = True
    spoilt = lum.copy()
    spoilt[bad] = 1e6  # garbage where masked
    masked = skylum.fit("cie", zenith_deg=z, azimuth_deg=a, luminance=np.ma.array(spoilt, mask=bad), sun_zenith=40)
    kept = skylum.fit("cie", zenith_deg=z[~bad], azimuth_deg=a[~bad], luminance=lum[~bad], sun_zenith=40)
    assert repr(masked) == repr(kept)
