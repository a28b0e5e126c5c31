"""Shapes: scalars, 0-d, 2-D, broadcast, empty, non-contiguous, float32 and integer input."""

import numpy as np
import pytest

import skylum

SKY = skylum.Sky("preetham:T=2.4", sun_zenith=50, sun_azimuth=135)


def flat(z, a):
    z, a = np.broadcast_arrays(np.asarray(z, dtype=np.float64), np.asarray(a, dtype=np.float64))
    return SKY.eval(z.ravel().copy(), a.ravel().copy())


def same(r, ref, shape):
    for k in ("luminance", "relative", "x", "y"):
        v = getattr(r, k)
        assert isinstance(v, np.ndarray) and v.dtype == np.float64
        assert v.shape == shape, (k, v.shape, shape)
        assert np.array_equal(v.ravel(), getattr(ref, k)), k


def test_scalars_give_0d_arrays():
    r = SKY.eval(30, 180)
    same(r, flat([30], [180]), ())
    r0 = SKY.eval(np.array(30.0), np.array(180.0))
    same(r0, flat([30], [180]), ())
    assert float(r.luminance) > 0


def test_2d_arrays_keep_their_shape():
    z = np.linspace(0, 90, 12).reshape(3, 4)
    a = np.linspace(0, 330, 12).reshape(3, 4)
    same(SKY.eval(z, a), flat(z, a), (3, 4))


def test_broadcasting_like_numpy():
    z = np.linspace(0, 90, 7)[:, None]
    a = np.linspace(0, 360, 5)[None, :]
    r = SKY.eval(z, a)
    same(r, flat(z, a), (7, 5))
    # A row of azimuths at one zenith angle, and a scalar azimuth for many zeniths.
    same(SKY.eval(45, np.arange(0, 360, 30)), flat(45, np.arange(0, 360, 30)), (12,))
    same(SKY.eval([0, 10, 20], 90), flat([0, 10, 20], 90), (3,))
    with pytest.raises(ValueError, match="do not broadcast"):
        SKY.eval(np.zeros(3), np.zeros(4))


def test_empty_input():
    r = SKY.eval([], [])
    assert r.luminance.shape == (0,) and r.diagnostics == []
    r2 = SKY.eval(np.zeros((0, 3)), 0)
    assert r2.relative.shape == (0, 3)


def test_non_contiguous_input():
    base = np.linspace(0, 90, 40).reshape(5, 8)
    z = base[:, ::2]  # strided
    a = np.linspace(0, 350, 20).reshape(4, 5).T  # transposed (Fortran order)
    assert not z.flags.c_contiguous and not a.flags.c_contiguous
    same(SKY.eval(z, a), flat(z, a), (5, 4))
    rev = np.linspace(0, 90, 9)[::-1]  # negative strides
    same(SKY.eval(rev, 10), flat(rev, 10), (9,))


def test_float32_and_integer_input():
    z32 = np.linspace(0, 90, 10, dtype=np.float32)
    a32 = np.linspace(0, 300, 10, dtype=np.float32)
    # float32 values are widened exactly to float64.
    same(SKY.eval(z32, a32), flat(z32.astype(np.float64), a32.astype(np.float64)), (10,))
    zi = np.arange(0, 91, 10, dtype=np.int32)
    same(SKY.eval(zi, 0), flat(zi.astype(np.float64), 0), (10,))
    with pytest.raises(ValueError, match="expected numbers"):
        SKY.eval(np.array(["a"]), 0)


def test_spectrum_shapes_and_units():
    s = skylum.Sky("cie:type=12,Lz=6000", sun_zenith=40)
    sp = s.spectrum(np.array([[0, 30], [60, 80]]), 90)
    assert sp.values.shape == (2, 2, 41)
    assert sp.wavelengths_nm[0] == 380 and sp.wavelengths_nm[-1] == 780
    # One white for a luminance-only sky: spectra in proportion to the luminance.
    lum = s.eval([[0, 30], [60, 80]], 90).luminance
    ratio = sp.values / lum[..., None]
    assert np.allclose(ratio, ratio[0, 0], rtol=1e-12)
    full = skylum.Sky("preetham:T=3", sun_zenith=30).spectrum(45, 180, band="full")
    assert full.values.shape == (54,) and full.wavelengths_nm[0] == 300
    with pytest.raises(ValueError, match="relative only"):
        skylum.Sky("cie:type=12", sun_zenith=40).spectrum(0, 0)
    with pytest.raises(ValueError, match="band"):
        s.spectrum(0, 0, band="uv")


def test_result_buffers_are_recycled_without_sharing_values():
    # Large result columns live in buffers that go back to a bounded pool when dropped
    # (src/pool.rs); a result still alive is never reused, a view keeps its buffer alive, and a
    # recycled buffer gives the same values as a fresh one.
    from skylum import _skylum

    n = 50_000  # 400 kB a column: pooled
    z = np.linspace(0, 90, n)
    a = np.linspace(0, 360, n)
    first = SKY.eval(z, a)
    keep = first.luminance.copy()
    owner = first.luminance
    while isinstance(owner, np.ndarray):
        owner = owner.base
    assert type(owner).__name__ == "Buffer"
    del owner
    assert first.luminance.flags.writeable and first.luminance.flags.c_contiguous
    view = first.relative[::2]
    rel = view.copy()
    del first
    before = _skylum._pooled_bytes()
    assert before >= 3 * n * 8  # three columns back in the pool; `view` holds the fourth
    second = SKY.eval(z[::-1].copy(), a[::-1].copy())
    assert _skylum._pooled_bytes() < before  # reused
    assert np.array_equal(view, rel)  # the view's buffer was not handed out
    third = SKY.eval(z, a)
    assert np.array_equal(third.luminance, keep)
    assert not np.shares_memory(second.luminance, third.luminance)
    second.luminance[:] = -1.0  # writing one result leaves the others alone
    assert np.array_equal(third.luminance, keep)
