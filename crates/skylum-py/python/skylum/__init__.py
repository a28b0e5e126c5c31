"""skylum: analytic skylight models, and how far to trust them, with numpy arrays in and out.

The Python face of the Rust library skylum, which implements and extends G. Zotti, A. Wilkie,
W. Purgathofer, *A Critical Review of the Preetham Skylight Model*, WSCG 2007:

- Preetham, Shirley & Smits, *A Practical Analytic Model for Daylight*, SIGGRAPH 1999
  (``preetham:T=2.4``; the review's trial variant ``preetham-cie:T=2.4``, eq. (5));
- the 16 CIE 2003 standard general skies, ISO 15469:2004 / CIE S 011/E:2003 (``cie:type=12``),
  with zenith luminance from Kittler & Darula (eSim 2002) or the exact integral;
- Perez, Seals & Michalsky, all-weather sky, Solar Energy 50(3), 1993 (``perez:epsilon=3,delta=0.2``);
- Hosek & Wilkie, ACM TOG 31(4), SIGGRAPH 2012 (``hosek:T=3,albedo=0.1``).

Conventions (as everywhere in skylum): angles in degrees at this interface (names ending in
``_deg`` or ``sun_zenith``/``sun_azimuth``), the zenith angle from the zenith, the azimuth
clockwise from north, for the sun and the view alike; luminance in cd/m^2.

Honest about validity: outside a model's fitted range skylum still computes and says so, as
:class:`SkylumWarning` warnings (filter them with :mod:`warnings`) and as ``diagnostics`` lists;
input that makes no sense raises :class:`ValueError` with the message the command line prints.

Example::

    import skylum
    sky = skylum.Sky("preetham:T=2.4", sun_zenith=60, sun_azimuth=0)
    print(sky.eval([0, 30, 60], 180).luminance)
"""

from __future__ import annotations

import datetime as _dt
import json as _json
import os as _os
import warnings as _warnings
from dataclasses import dataclass as _dataclass
from typing import List, Optional, Sequence, Tuple, Union

import numpy as _np

from . import _skylum

__all__ = [
    "SkylumWarning",
    "Diagnostic",
    "Sky",
    "EvalResult",
    "Zenith",
    "Spectrum",
    "SunPosition",
    "Measured",
    "Comparison",
    "FitResult",
    "Candidate",
    "Figure",
    "models",
    "sun",
    "compare",
    "fit",
    "fittable_models",
    "read_measured",
    "envmap",
    "figures",
    "Report",
    "report",
    "Sunlight",
    "sunlight",
    "SkyMatrix",
    "daymtx",
    "RadianceScene",
    "radiance_scene",
    "physical_precompute",
    "physical_cache_dir",
    "physical_cache_clear",
]

__version__ = _skylum.__version__


class SkylumWarning(UserWarning):
    """A finding of skylum's diagnostics: a model used outside its fitted range, a sun near the
    horizon, negative or non-finite values in some directions. The values are still computed.
    Filter with ``warnings.filterwarnings("ignore", category=skylum.SkylumWarning)``."""


@_dataclass(frozen=True)
class Diagnostic:
    """One finding (``skylum::diagnostics::Diagnostic``), counted over the directions of a call.

    ``kind`` is a stable code (``outside-fitted-range``, ``haze``, ``sun-near-horizon``,
    ``non-positive-zenith-luminance``, ``negative-luminance``, ``negative-chromaticity``,
    ``negative-factor``, ``non-finite``, ``formula-outside-range``); ``zenith_deg`` and
    ``azimuth_deg`` give the first direction concerned (``None`` for findings about the sky);
    ``text`` is the line the command line prints after ``skylum: warning:``."""

    kind: str
    model: str
    message: str
    count: int
    zenith_deg: Optional[float]
    azimuth_deg: Optional[float]
    text: str

    def __str__(self) -> str:
        return self.text


def _diagnostics(raw) -> List[Diagnostic]:
    return [Diagnostic(*d) for d in raw]


def _warn(diags: Sequence[Diagnostic], stacklevel: int = 3) -> None:
    # One warning per distinct finding per call: a million bad directions are one warning with
    # a count, as `skylum eval` prints one line.
    for d in diags:
        _warnings.warn(d.text, SkylumWarning, stacklevel=stacklevel)


def _time_text(time) -> str:
    if isinstance(time, str):
        return time
    if isinstance(time, _dt.datetime):
        if time.tzinfo is None or time.utcoffset() is None:
            raise ValueError(
                f"time {time.isoformat()}: a naive datetime; give a timezone-aware one "
                "(e.g. datetime(..., tzinfo=timezone(timedelta(hours=-7)))) or an RFC 3339 "
                "string with its UTC offset, e.g. 2003-10-17T12:30:30-07:00"
            )
        return time.isoformat()
    raise ValueError(
        f"time {time!r}: expected a timezone-aware datetime or an RFC 3339 string, "
        "e.g. 2003-10-17T12:30:30-07:00"
    )


def _float_or_none(name: str, v) -> Optional[float]:
    if v is None:
        return None
    # A string or a bool is not a number of degrees, even where float() would take it: "30"
    # is most likely a value read from a file and not yet converted, True a flag in the wrong
    # place.
    if isinstance(v, (str, bytes, bool, _np.bool_)):
        raise ValueError(f"{name} = {v!r} is a {type(v).__name__}, not a number: give it as a number")
    try:
        return float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {v!r} is not a number") from None


def _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm) -> Tuple[float, float]:
    return _skylum._sun(
        _float_or_none("sun_zenith", sun_zenith),
        _float_or_none("sun_azimuth", sun_azimuth),
        _float_or_none("lat", lat),
        _float_or_none("lon", lon),
        None if time is None else _time_text(time),
        sun_algorithm,
    )


def _mask_of(*values):
    """The combined mask of any numpy masked arrays among ``values``, broadcast to their common
    shape, or ``None`` when none is masked."""
    masks = [_np.ma.getmaskarray(v) for v in values if isinstance(v, _np.ma.MaskedArray)]
    if not masks:
        return None
    shape = _np.broadcast_shapes(*(_np.shape(v) for v in values))
    out = _np.zeros(shape, dtype=bool)
    for m in masks:
        out = out | _np.broadcast_to(m, shape)
    return out


def _flat_pair_masked(zenith_deg, azimuth_deg):
    """As :func:`_flat_pair`, honouring numpy masked arrays: the flat mask (``None`` when
    nothing is masked) and, in the masked places, a valid direction (the first unmasked one, or
    the zenith) so that nothing masked is evaluated or reported."""
    mask = _mask_of(zenith_deg, azimuth_deg)
    if mask is None:
        return (*_flat_pair(zenith_deg, azimuth_deg), None)
    zf, af, shape = _flat_pair(_np.ma.getdata(zenith_deg), _np.ma.getdata(azimuth_deg))
    flat = _np.ascontiguousarray(_np.broadcast_to(mask, shape)).reshape(-1)
    keep = _np.flatnonzero(~flat)
    z0, a0 = (zf[keep[0]], af[keep[0]]) if keep.size else (0.0, 0.0)
    zf = _np.where(flat, z0, zf)
    af = _np.where(flat, a0, af)
    return zf, af, shape, flat


def _masked(values, flat_mask, shape, extra=()):
    """``values`` reshaped to ``shape + extra``, as a masked array where ``flat_mask`` is set."""
    out = values.reshape(shape + extra)
    if flat_mask is None:
        return out
    m = flat_mask.reshape(shape)
    if extra:
        m = _np.broadcast_to(m.reshape(shape + (1,) * len(extra)), shape + extra)
    return _np.ma.masked_array(out, mask=m)


def _flat_pair(zenith_deg, azimuth_deg):
    """Broadcasts two inputs, returns them flat, contiguous float64, with the common shape."""
    for name, v in (("zenith_deg", zenith_deg), ("azimuth_deg", azimuth_deg)):
        if isinstance(v, _np.ma.MaskedArray):
            raise ValueError(f"{name}: a masked array is not taken here; fill or compress it first")
    z = _np.asarray(zenith_deg)
    a = _np.asarray(azimuth_deg)
    for name, v in (("zenith_deg", z), ("azimuth_deg", a)):
        if not (_np.issubdtype(v.dtype, _np.floating) or _np.issubdtype(v.dtype, _np.integer)):
            raise ValueError(f"{name}: expected numbers (degrees), got an array of {v.dtype}")
    try:
        zb, ab = _np.broadcast_arrays(z, a)
    except ValueError:
        raise ValueError(
            f"zenith_deg of shape {z.shape} and azimuth_deg of shape {a.shape} do not broadcast"
        ) from None
    shape = zb.shape
    zf = _np.ascontiguousarray(zb, dtype=_np.float64).reshape(-1)
    af = _np.ascontiguousarray(ab, dtype=_np.float64).reshape(-1)
    return zf, af, shape


def _bad_direction(err: ValueError, shape) -> ValueError:
    """The native layer's (message, flat index, input) as the message with the element's index."""
    if len(err.args) == 3 and isinstance(err.args[1], int):
        msg, flat, which = err.args
        if len(shape) == 0:
            where = which
        else:
            idx = _np.unravel_index(flat, shape)
            where = f"{which}[{', '.join(str(int(i)) for i in idx)}]"
        return ValueError(f"{where}: {msg}")
    return err


@_dataclass(frozen=True)
class EvalResult:
    """A sky in many directions: arrays of the input's (broadcast) shape.

    - ``luminance``: cd/m^2; NaN for a sky without absolute luminance (a CIE or Perez sky
      without Lz/Dv);
    - ``relative``: ``L / Lz``, always present;
    - ``x``, ``y``: CIE 1931 chromaticity; NaN for luminance-only models (CIE, Perez);
    - ``diagnostics``: the findings about these directions, each counted once per call (the
      sky's own findings are :attr:`Sky.diagnostics`).
    """

    luminance: _np.ndarray
    relative: _np.ndarray
    x: _np.ndarray
    y: _np.ndarray
    diagnostics: List[Diagnostic]


@_dataclass(frozen=True)
class Zenith:
    """The sky at the zenith: luminance (cd/m^2, NaN when relative only), relative (1), and
    chromaticity x, y (NaN for luminance-only models)."""

    luminance: float
    relative: float
    x: float
    y: float


@_dataclass(frozen=True)
class Spectrum:
    """Spectral radiance, W m^-2 sr^-1 nm^-1: ``values`` of shape ``(*directions, n)`` on
    ``wavelengths_nm`` (10 nm steps)."""

    wavelengths_nm: _np.ndarray
    values: _np.ndarray


class Sky:
    """A sky model with its sun fixed, ready to evaluate in any direction.

    ``spec`` names the model as ``NAME[:key=value,...]`` (see :func:`models`), e.g.
    ``"preetham:T=2.4"``, ``"cie:type=12,Dv=20000"``, ``"perez:dni=600,dhi=150,doy=172"``.
    The sun is given as ``sun_zenith`` (degrees, 0..=90) and ``sun_azimuth`` (degrees clockwise
    from north, default 0), or computed from ``lat`` (degrees north), ``lon`` (degrees, east
    positive) and ``time`` (a timezone-aware :class:`datetime.datetime` or an RFC 3339 string
    with its UTC offset) with ``sun_algorithm`` ``"spa"`` (NREL SPA, Reda & Andreas 2004; the
    default) or ``"preetham"`` (Preetham et al. 1999, appendix A.6), exactly as the command
    line's ``--lat --lon --time`` do.

    The sky's own findings (e.g. turbidity outside Preetham's fitted 2..6) are issued once, as
    :class:`SkylumWarning`, when the sky is made, and kept in :attr:`diagnostics`.

    Raises :class:`ValueError` for an unknown model or parameter, a value outside what is valid,
    a sun below the horizon, or an incomplete place and time.
    """

    __slots__ = ("_native", "_diagnostics")

    def __init__(
        self,
        spec: str,
        sun_zenith: Optional[float] = None,
        sun_azimuth: Optional[float] = None,
        *,
        lat: Optional[float] = None,
        lon: Optional[float] = None,
        time: Union[str, _dt.datetime, None] = None,
        sun_algorithm: str = "spa",
    ) -> None:
        if not isinstance(spec, str):
            raise ValueError(f"spec {spec!r}: expected a model spec such as 'preetham:T=2.4'")
        z, a = _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm)
        self._native = _skylum.NativeSky(spec, z, a)
        self._diagnostics = _diagnostics(self._native.diagnostics())
        _warn(self._diagnostics)

    @property
    def spec(self) -> str:
        """The canonical spec, which reads back to the same model."""
        return self._native.spec

    @property
    def name(self) -> str:
        """The model's name (``preetham``, ``preetham-cie``, ``cie``, ``perez``, ``hosek``)."""
        return self._native.name

    @property
    def sun_zenith(self) -> float:
        """The sun's zenith angle, degrees."""
        return self._native.sun[0]

    @property
    def sun_azimuth(self) -> float:
        """The sun's azimuth, degrees clockwise from north, in 0..360."""
        return self._native.sun[1]

    @property
    def diagnostics(self) -> List[Diagnostic]:
        """The sky's own findings: parameters, sun, zenith values (see :class:`Diagnostic`)."""
        return list(self._diagnostics)

    def __repr__(self) -> str:
        return f"Sky({self.spec!r}, sun_zenith={self.sun_zenith!r}, sun_azimuth={self.sun_azimuth!r})"

    def eval(self, zenith_deg, azimuth_deg) -> EvalResult:
        """The sky in the directions ``(zenith_deg, azimuth_deg)``: anything numpy broadcasts
        (scalars, lists, arrays of any shape, any strides, float32 or integer), evaluated
        through skylum's bulk path (the GIL released, every core) -- the path ``skylum eval``
        takes, with the same bits for the same float64 directions.

        Zenith angles must lie in 0..=90 degrees and azimuths be finite; otherwise
        :class:`ValueError` names the first bad element by its index. Numpy masked arrays are
        honoured: masked directions are not evaluated and come back masked. Findings about the
        directions (negative luminance, ...) come as one :class:`SkylumWarning` per kind, with
        the number of directions, and in :attr:`EvalResult.diagnostics`.
        """
        zf, af, shape, mask = _flat_pair_masked(zenith_deg, azimuth_deg)
        try:
            lum, rel, x, y, raw = self._native.eval(zf, af)
        except ValueError as e:
            raise _bad_direction(e, shape) from None
        diags = _diagnostics(raw)
        _warn(diags)
        return EvalResult(*(_masked(v, mask, shape) for v in (lum, rel, x, y)), diags)

    def zenith(self) -> Zenith:
        """The sky at the zenith (for Preetham the zenith luminance of Preetham et al. 1999, A.2,
        the review's eqs. (1)-(2), in cd/m^2)."""
        return Zenith(*self._native.zenith())

    def spectrum(self, zenith_deg, azimuth_deg, white: str = "D65", band: str = "visible") -> Spectrum:
        """Spectral radiance (W m^-2 sr^-1 nm^-1) in each direction, in 10 nm steps.

        Models with spectra of their own (``spectra`` in :func:`models`: the physical sky's
        bands, Hosek-Wilkie's spectral set, Preetham's daylight-basis spectrum) give exactly what
        ``skylum eval --spectral`` gives; ``band="visible"`` is then 380..=780 nm within the
        model's range (Hosek-Wilkie 380..=720 nm), ``band="full"`` the model's whole range
        (physical 360..=830 nm, Hosek-Wilkie 320..=720 nm, Preetham 300..=830 nm), and ``white``
        is not used. The other models (CIE, Perez: luminance only) get a spectrum through the
        CIE daylight basis ``S0 + M1 S1 + M2 S2`` (CIE 15:2004 eqs. 3.5-3.7; Preetham et al.
        1999, section 3) of the chromaticity of ``white`` (``"D65"`` or a daylight CCT such as
        ``"5500"``), scaled so that ``683 lm/W * int ybar L dlambda`` is the model's luminance.
        ``band``: ``"visible"`` (380..=780 nm) or ``"full"`` (300..=830 nm).

        Needs a sky with absolute luminance (:class:`ValueError` otherwise).
        """
        zf, af, shape, mask = _flat_pair_masked(zenith_deg, azimuth_deg)
        try:
            wl, values = self._native.spectrum(zf, af, str(white), band)
        except ValueError as e:
            raise _bad_direction(e, shape) from None
        return Spectrum(wl, _masked(values, mask, shape, (wl.shape[0],)))


def models() -> List[dict]:
    """Every model with its parameters, units, defaults, valid ranges and sources, as
    ``skylum models --format json`` prints it: a list of dicts with ``name``, ``summary``,
    ``source``, ``colour``, ``example``, ``parameters`` (dicts with ``key``, ``unit``,
    ``default``, ``valid``, ``description``, and typed: ``domain``, a dict with ``kind``
    ``"number"`` (``min``, ``min_open``, ``max``, ``max_open``, ``integer``) or ``"choice"``
    (``choices``); ``slider``, the range a form's slider should span, or ``None``; ``required``),
    ``notes``, ``spectra`` (``None``, or a dict
    with ``first_nm``, ``last_nm`` and ``source`` for models with spectra of their own) and
    ``fit`` (``None`` for a model :func:`fit` does not take, else what it varies: ``params``,
    dicts with ``key``, ``min``, ``max``, ``scan``, ``tolerance``, ``note``, ``free``; ``level``,
    ``{"kind": "own"}`` or ``{"kind": "solved", "key": ...}``; ``search``; ``base``, the spec whose
    other parameters are held)."""
    return _json.loads(_skylum._models())


def fittable_models() -> List[str]:
    """The names of the models :func:`fit` takes (those of :func:`models` with a ``fit``), in
    catalogue order: what ``fit(model="all")`` fits."""
    return [m["name"] for m in models() if m.get("fit")]


@_dataclass(frozen=True)
class SunPosition:
    """The sun's position: zenith angle and azimuth (clockwise from north), degrees.
    ``above_horizon`` is False when the zenith angle exceeds 90 degrees."""

    zenith_deg: float
    azimuth_deg: float

    @property
    def above_horizon(self) -> bool:
        return self.zenith_deg <= 90.0


def sun(
    lat: float,
    lon: float,
    time: Union[str, _dt.datetime],
    algorithm: str = "spa",
    *,
    elevation: float = 0.0,
    pressure: float = 1013.25,
    temperature: float = 15.0,
    delta_t: Optional[float] = None,
    refraction: bool = True,
) -> SunPosition:
    """The sun's position at a place and time, as ``skylum sun`` computes it.

    ``lat`` degrees north, ``lon`` degrees **east** positive, ``time`` a timezone-aware datetime
    or an RFC 3339 string. ``algorithm``: ``"spa"`` -- NREL's Solar Position Algorithm, I. Reda
    and A. Andreas, Solar Energy 76(5), 2004, 577-589, through the ``solar-positioning`` crate,
    with ``elevation`` (m), ``pressure`` (mbar) and ``temperature`` (deg C) for refraction and
    ``delta_t`` (s; estimated for the date when None) -- or ``"preetham"``, Preetham et al.
    1999, appendix A.6 (no refraction).
    """
    z, a = _skylum._solar_position(
        float(lat),
        float(lon),
        _time_text(time),
        algorithm,
        float(elevation),
        float(pressure),
        float(temperature),
        _float_or_none("delta_t", delta_t),
        bool(refraction),
    )
    return SunPosition(z, a)


@_dataclass(frozen=True)
class Comparison:
    """Statistics of the ratio a/b of two skies over the hemisphere (``skylum compare``), on an
    equal-area grid of ``cells`` cells, weighted by solid angle: ``stats`` holds ``mean``,
    ``median``, ``p05``, ``p95``, ``min``, ``max``, ``rms_log`` (RMS of ``ln(a/b)``), ``count``,
    ``excluded`` and ``solid_angle``, or is None when no direction has both values positive.
    ``quantity`` is ``absolute`` (cd/m^2) or ``relative`` (``L/Lz``, when either sky is
    relative only)."""

    a: str
    b: str
    sun_zenith: float
    sun_azimuth: float
    quantity: str
    cells: int
    stats: Optional[dict]
    diagnostics: List[Diagnostic]


def compare(
    a: str,
    b: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Union[str, _dt.datetime, None] = None,
    sun_algorithm: str = "spa",
    grid: int = 90,
) -> Comparison:
    """Two skies held against each other over the hemisphere (Zotti et al. 2007, section 6, as
    ``skylum compare``): statistics of a/b on an equal-area grid of ``grid`` bands in cos Z times
    ``4 grid`` azimuths. The sun as for :class:`Sky`. The skies' findings are issued as
    :class:`SkylumWarning`."""
    z, az = _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm)
    d = _skylum._compare(a, b, z, az, int(grid))
    diags = _diagnostics(d["diagnostics"])
    _warn(diags)
    return Comparison(d["a"], d["b"], z, az, d["quantity"], d["cells"], d["stats"], diags)


class Measured:
    """A measured sky scan (:func:`read_measured`): per-sample arrays ``zenith_deg``,
    ``azimuth_deg``, ``luminance`` (cd/m^2), ``x``, ``y`` (NaN where not measured),
    ``solid_angle`` (sr, the sample's nearest-sample (spherical Voronoi) cell; 0 for flagged
    samples; they add up to 2 pi) and ``bad`` (bool), with ``name``, ``sun_zenith``,
    ``sun_azimuth`` (None when unknown), ``time`` (RFC 3339 or None), ``site`` and ``notes``
    (what the reader did, e.g. an estimated azimuth offset)."""

    __slots__ = (
        "_native",
        "zenith_deg",
        "azimuth_deg",
        "luminance",
        "x",
        "y",
        "solid_angle",
        "bad",
    )

    def __init__(self, native) -> None:
        self._native = native
        (
            self.zenith_deg,
            self.azimuth_deg,
            self.luminance,
            self.x,
            self.y,
            self.solid_angle,
            self.bad,
        ) = native.arrays()

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def sun_zenith(self) -> Optional[float]:
        s = self._native.sun
        return None if s is None else s[0]

    @property
    def sun_azimuth(self) -> Optional[float]:
        s = self._native.sun
        return None if s is None else s[1]

    @property
    def time(self) -> Optional[str]:
        return self._native.time

    @property
    def site(self) -> Optional[Tuple[float, float, float]]:
        """``(latitude_deg, longitude_deg, elevation_m)`` if known."""
        return self._native.site

    @property
    def notes(self) -> List[str]:
        return self._native.notes

    @property
    def illuminance(self) -> float:
        """Horizontal illuminance ``sum L cos Z w`` over the usable samples, lx."""
        return self._native.illuminance

    @property
    def bad_reasons(self) -> List[Optional[str]]:
        """Why each flagged sample is bad (None for usable ones)."""
        return self._native.bad_reasons()

    def __len__(self) -> int:
        return len(self.luminance)

    def __repr__(self) -> str:
        return f"<skylum.Measured {self.name!r}: {len(self)} samples, sun {self._native.sun}>"


def read_measured(
    path: Union[str, "_os.PathLike[str]"],
    *,
    kider_azimuth: str = "ccw",
    kider_azimuth_offset: Optional[float] = None,
    bad: Union[Sequence[int], str, None] = None,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    sun_algorithm: str = "spa",
) -> Measured:
    """Reads a measured sky scan, as the command line's ``--measured``/``--to PATH`` do.

    ``path`` is a CSV file (header ``altitude_deg`` or ``zenith_deg``, ``azimuth_deg``,
    ``luminance``, optionally ``x``, ``y``, ``bad``; place, time or sun in ``# latitude: ...``
    comment lines) or a capture directory of Kider et al. 2014, *A framework for the
    experimental comparison of solar and skydome illumination*, Cornell (spectral radiance per
    direction; luminance by the CIE 1931 ybar function). Kider data: the file azimuth runs
    ``kider_azimuth`` ``"ccw"`` (counter-clockwise, the published data) or ``"cw"``, offset by
    ``kider_azimuth_offset`` degrees (None: estimated so that the circumsolar peak sits at the
    sun's azimuth); ``bad`` lists sample indices to flag besides sample 0 of every Kider capture
    (north, near the horizon, systematically wrong), which is left out by default (as
    ``skylum --bad``); ``bad="none"`` keeps every sample, sample 0 included. CSV files have no
    known defects. ``sun_zenith``/``sun_azimuth`` replace the scan's own sun.

    Raises :class:`OSError` for a missing path, :class:`ValueError` (naming file and line) for a
    bad file.
    """
    keep = False
    if bad is None:
        bad = ()
    elif isinstance(bad, str):
        if bad.lower() != "none":
            raise ValueError(f"bad {bad!r}: expected sample indices or 'none'")
        bad, keep = (), True
    native = _skylum._read_measured(
        _os.fspath(path),
        kider_azimuth,
        _float_or_none("kider_azimuth_offset", kider_azimuth_offset),
        [int(b) for b in bad],
        _float_or_none("sun_zenith", sun_zenith),
        _float_or_none("sun_azimuth", sun_azimuth),
        sun_algorithm,
        keep,
    )
    return Measured(native)


@_dataclass(frozen=True)
class Candidate:
    """A fitted model: its ``spec`` (any skylum function accepts it), its error ``E`` and the
    luminance scale ``k`` used (1 for the absolute error)."""

    spec: str
    error: float
    scale: float


@_dataclass(frozen=True)
class FitResult:
    """The result of :func:`fit`: the ``best`` and ``runner_up`` candidates, the ``measure``
    minimised, the ``curve`` of ``(parameter, error)`` scored on the way (T, the CIE type, the
    Perez clearness level with its best error, Hosek-Wilkie's T with the best error over albedo),
    the target's ``samples`` and ``excluded`` counts, and the best model's findings."""

    model: str
    target: str
    measure: str
    best: Candidate
    runner_up: Optional[Candidate]
    curve: List[Tuple[float, float]]
    samples: int
    excluded: int
    sun_zenith: float
    sun_azimuth: float
    diagnostics: List[Diagnostic]

    @property
    def spec(self) -> str:
        """The best model's spec."""
        return self.best.spec


def fit(
    model: str,
    to=None,
    *,
    zenith_deg=None,
    azimuth_deg=None,
    luminance=None,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Union[str, _dt.datetime, None] = None,
    sun_algorithm: str = "spa",
    error: str = "relative",
    grid: int = 90,
    allow_invalid: bool = False,
    **measured_options,
) -> FitResult:
    """The parameters of ``model`` that fit a sky best, as ``skylum fit``.

    ``model``: any of :func:`fittable_models`, each searched over what its catalogue entry
    declares (``models()[i]["fit"]``), as ``skylum fit --model MODEL``: ``"preetham"``
    (turbidity T over 1..20 by a coarse scan and golden-section search), ``"preetham-cie"`` (the
    same in the CIE 2003 Perez form), ``"cie"`` (the best of the 16 CIE 2003 types, Lz by least
    squares in ln L), ``"perez"`` (the Perez et al. 1993 sky: its clearness bin, ``epsilon``
    named by the bin's lower bound, and brightness ``delta`` over 0.01..0.6, Dv by least squares
    in ln L), ``"hosek"`` (Hosek-Wilkie T over 1..10 and albedo over 0..1, by a grid scan and
    Nelder-Mead), ``"physical"`` (the aerosol optical depth of the default atmosphere; each
    candidate solves the atmosphere, tens of seconds), ``"physical-fast"`` (the same search of
    the model fitted to the physical sky, well under a second); or ``"all"``: each of them, returned as a
    list of :class:`FitResult` ranked by the error (best first), as ``skylum fit --model all``.

    The target ``to``: a model spec (evaluated on the equal-area grid of ``grid`` bands at the
    given sun), a path (a measured scan, read by :func:`read_measured` with
    ``measured_options``), or a :class:`Measured`; or, with ``to=None``, the arrays
    ``zenith_deg``, ``azimuth_deg``, ``luminance`` (cd/m^2) at the given sun, weighted by
    nearest-sample solid angles like a scan.

    The error is ``E = sqrt(sum w ln^2(L / (k M)) / sum w)`` with ``w`` the solid angle of each
    sample (or grid cell); ``error="absolute"``: ``k = 1``; ``"relative"`` (default): ``k`` free;
    ``"zenith"``: luminances relative to each sky's own zenith, ``k = 1``. ``allow_invalid``
    also searches parameters whose sky is invalid (a negative factor, a diverging gradation), as
    ``skylum fit --allow-invalid``.
    """
    sun_given = any(v is not None for v in (sun_zenith, sun_azimuth, lat, lon, time))
    sun = _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm) if sun_given else None
    if to is None:
        if zenith_deg is None or azimuth_deg is None or luminance is None:
            raise ValueError(
                "fit: give to= (a model spec, a path or a Measured) or the arrays zenith_deg, "
                "azimuth_deg and luminance"
            )
        if sun is None:
            raise ValueError(
                "fit to arrays: the sun's position is needed: give sun_zenith=DEG "
                "[sun_azimuth=DEG], or lat=, lon=, time="
            )
        # Masked samples (in any of the three arrays) are left out of the fit.
        mask = _mask_of(zenith_deg, azimuth_deg, luminance)
        zenith_deg, azimuth_deg, luminance = (_np.ma.getdata(v) for v in (zenith_deg, azimuth_deg, luminance))
        zf, af, shape = _flat_pair(zenith_deg, azimuth_deg)
        lf = _np.ascontiguousarray(_np.broadcast_to(_np.asarray(luminance, dtype=_np.float64), shape)).reshape(-1)
        if mask is not None:
            keep = ~_np.ascontiguousarray(_np.broadcast_to(mask, shape)).reshape(-1)
            zf, af, lf = zf[keep], af[keep], lf[keep]
            shape = (int(keep.sum()),)
        try:
            target = _skylum.NativeTarget.from_arrays(zf, af, lf, sun[0], sun[1])
        except ValueError as e:
            raise _bad_direction(e, shape) from None
    elif isinstance(to, Measured):
        if sun is not None:
            raise ValueError(
                f"fit to {to.name}: a Measured keeps the sun it was read with; give "
                "sun_zenith/sun_azimuth to read_measured instead"
            )
        target = _skylum.NativeTarget.from_measured(to._native)
    elif isinstance(to, (str, _os.PathLike)) and _os.path.exists(_os.fspath(to)):
        opts = dict(measured_options)
        if sun is not None:
            opts["sun_zenith"], opts["sun_azimuth"] = sun
        target = _skylum.NativeTarget.from_measured(read_measured(to, **opts)._native)
    elif isinstance(to, str):
        if sun is None:
            raise ValueError(
                "the sun's position is needed: give sun_zenith=DEG [sun_azimuth=DEG], or "
                "lat=, lon=, time="
            )
        target = _skylum.NativeTarget.from_spec(to, sun[0], sun[1], int(grid))
    else:
        raise ValueError(f"to {to!r}: expected a model spec, a path, a Measured or None")
    if measured_options and not (
        isinstance(to, (str, _os.PathLike)) and _os.path.exists(_os.fspath(to))
    ):
        raise ValueError(
            f"fit: {', '.join(sorted(measured_options))} apply to a measured scan read from a path"
        )
    if model == "all":
        results = [_fit_one(m, target, error, allow_invalid) for m in fittable_models()]
        return sorted(results, key=lambda r: r.best.error)
    return _fit_one(model, target, error, allow_invalid)


def _fit_one(model: str, target, error: str, allow_invalid: bool) -> FitResult:
    d = _skylum._fit(model, target, error, bool(allow_invalid))
    diags = _diagnostics(d["diagnostics"])
    _warn(diags)
    cand = lambda c: None if c is None else Candidate(c["spec"], c["error"], c["scale"])  # noqa: E731
    sz, sa = target.sun
    return FitResult(
        model,
        target.name,
        d["measure"],
        cand(d["best"]),
        cand(d["runner_up"]),
        [tuple(p) for p in d["curve"]],
        target.samples,
        target.excluded,
        sz,
        sa,
        diags,
    )


def envmap(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Union[str, _dt.datetime, None] = None,
    sun_algorithm: str = "spa",
    sun: Union[bool, str] = False,
    sky: bool = True,
    sun_turbidity: Optional[float] = None,
    layout: str = "equirect",
    size: Optional[Tuple[int, int]] = None,
    ground: str = "black",
    white: str = "D65",
    units: str = "radiance",
    encoding: str = "srgb",
    metadata: bool = False,
):
    """The sky (and with ``sun=True`` the sky's own sun, a 0.533 deg disc: Preetham's spectrally
    attenuated sun, or the physical sky's direct beam through its own atmosphere) as
    a linear HDR environment map, as ``skylum envmap`` writes it: a float32 array of shape
    ``(H, W, 3)``, rows from the top.

    ``layout``: ``"equirect"`` (whole sphere, 2:1, default 2048x1024), ``"fisheye"``
    (equidistant upper hemisphere, square, default 1024x1024) or ``"equal-area"`` (pbrt-v4's
    square equal-area octahedral map of the whole sphere, default 1024x1024); ``size=(W, H)``. ``ground``:
    ``"black"`` or ``"constant:ALBEDO"`` (a Lambertian ground lit by the sky). ``white`` for
    luminance-only models: ``"D65"`` or a daylight CCT in K. ``units``: ``"radiance"``
    (W m^-2 sr^-1, XYZ / 683 lm/W) or ``"luminance"`` (cd/m^2). ``encoding``: ``"srgb"`` (linear
    Rec. 709), ``"aces"`` (ACES2065-1) or ``"grey"``. ``sky=False`` draws the sun alone;
    ``sun_turbidity`` gives a Preetham sun of that turbidity to models without a sun of their own
    (CIE, Perez, Hosek-Wilkie) and is refused for the physical sky, as ``skylum envmap`` does.
    With ``metadata=True`` returns ``(array, dict)`` with the metadata the files carry.

    ``sun="light"`` (as ``skylum envmap --sun light``): the map without the sun, and the sun as
    a light of its own, returned beside the map as a dict, what ``FILE.sun.json`` holds (its
    direction in skylum's, Mitsuba's, pbrt-v4's and Blender's frames, solid angle, radiance,
    irradiance, spectrum, and the Mitsuba ``directional`` emitter as XML and as a
    ``mitsuba.load_dict`` dict, a pbrt-v4 ``distant`` light, Blender's Sun strength):
    ``(array, light)``, or ``(array, metadata, light)`` with ``metadata=True``. ``sun=True`` is
    ``sun="disc"``.
    """
    z, a = _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm)
    if size is None:
        w = h = None
    else:
        try:
            w, h = (int(v) for v in size)
        except (TypeError, ValueError):
            raise ValueError(f"size {size!r}: expected (width, height) in pixels") from None
        if w < 1 or h < 1:
            raise ValueError(f"size {size!r}: expected (width, height) with each side 1..=32768 pixels")
    if isinstance(sun, str):
        mode = sun
    elif isinstance(sun, (bool, _np.bool_)):
        mode = "disc" if sun else "none"
    else:
        raise ValueError(f"sun {sun!r}: expected True, False, \"disc\" or \"light\"")
    flat, height, width, meta, raw, light = _skylum._envmap(
        spec, z, a, mode, bool(sky), _float_or_none("sun_turbidity", sun_turbidity),
        layout, w, h, ground, str(white), units, encoding,
    )
    _warn(_diagnostics(raw))
    img = flat.reshape(height, width, 3)
    out = (img,)
    if metadata:
        out += (dict(meta),)
    if light is not None:
        doc = _json.loads(light)
        doc.pop("map", None)
        out += (doc,)
    return out[0] if len(out) == 1 else out


@_dataclass(frozen=True)
class Figure:
    """One figure written by :func:`figures`: its id (e.g. ``fig4``), title, PNG, further files
    (SVG, CSV) and the models' findings while making it."""

    id: str
    title: str
    image: str
    files: List[str]
    diagnostics: List[str]


def figures(out_dir: Union[str, "_os.PathLike[str]"], measured: Sequence[Union[str, "_os.PathLike[str]"]] = ()) -> List[Figure]:
    """Every figure of Zotti et al. 2007 (and the model sheets beyond it) into ``out_dir``, as
    ``skylum figures --out DIR`` with its defaults: PNG (plots also SVG), the CSV of the numbers
    behind each, and an ``index.html`` whose captions say how each was made. ``measured``: paths
    of scans (CSV files, Kider capture directories or folders of them) for Fig. 2 and the
    measured line of Fig. 3."""
    figs = _skylum._figures(_os.fspath(out_dir), [_os.fspath(m) for m in measured])
    return [Figure(*f) for f in figs]


@_dataclass(frozen=True)
class Sunlight:
    """The sunlight of a physical sky at the ground, as ``skylum sunlight`` reports it: for
    each of ``direct_normal``, ``diffuse_horizontal`` and ``global_horizontal`` a dict with
    ``irradiance`` (W/m^2 over 360-830 nm), ``illuminance`` (lx) and ``spectral`` (W m^-2 nm^-1
    per band, on ``wavelengths_nm``)."""

    spec: str
    wavelengths_nm: _np.ndarray
    direct_normal: dict
    diffuse_horizontal: dict
    global_horizontal: dict


def sunlight(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Union[str, _dt.datetime, None] = None,
    sun_algorithm: str = "spa",
) -> Sunlight:
    """The direct normal, diffuse horizontal and global horizontal light of a physical sky
    (``physical:...``): the direct beam along the sun's spherical path through the model's own
    atmosphere, and the sky's radiance integrated over the upper hemisphere, cosine weighted
    (``skylum sunlight``, by the same functions; its numbers bit for bit)."""
    z, a = _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm)
    canon, wl, rows = _skylum._sunlight(spec, z, a)
    parts = {
        name: {"irradiance": irr, "illuminance": lum, "spectral": _np.asarray(e)}
        for name, irr, lum, e in rows
    }
    return Sunlight(canon, _np.asarray(wl), **parts)


@_dataclass(frozen=True)
class SkyMatrix:
    """A sky matrix (``skylum daymtx``): ``values`` of shape ``(patches, time steps, 3)``,
    float32, row 0 the ground, in the units asked for; ``columns`` one dict per time step
    (``line`` of the weather file, ``month``, ``day``, ``hour``, ``status``: ``sky``,
    ``night``, ``missing`` or ``irreproducible``, ``dv_lx`` the sky's diffuse horizontal
    illuminance, ``nv_lx`` the sun's direct normal illuminance)."""

    values: _np.ndarray
    columns: List[dict]


def daymtx(
    weather: Union[str, "_os.PathLike[str]"],
    *,
    patches: str = "tregenza",
    model: str = "perez",
    units: str = "radiance",
    clamps: str = "radiance",
    solar_position: str = "radiance",
    ground_reflectance: Union[float, Sequence[float]] = 0.2,
    sky_colour: Sequence[float] = (1.0, 1.0, 1.0),
    sky_only: bool = False,
    sun_only: bool = False,
    hours: Optional[str] = None,
) -> SkyMatrix:
    """The sky matrix of a weather file (EnergyPlus ``.epw``, TMY3 ``.csv`` or Radiance
    ``.wea``), as ``skylum daymtx`` computes it (Radiance ``gendaymtx``'s patches and Perez
    sky, each option with the command line's meaning and default): a numpy array of patches x
    hours x 3, for Python daylighting workflows (multiply by a daylight-coefficient matrix to
    get a year of illuminance). ``hours``: ``"N"`` or ``"FROM..TO"``, 1-based."""
    if sky_only and sun_only:
        raise ValueError("sky_only and sun_only: give one of them")
    g = ground_reflectance
    g = str(float(g)) if isinstance(g, (int, float)) else ",".join(str(float(v)) for v in g)
    c = ",".join(str(float(v)) for v in sky_colour)
    flat, rows, cols, columns, raw = _skylum._daymtx(
        _os.fspath(weather), patches, model, units, clamps, solar_position, g, c,
        bool(sky_only), bool(sun_only), hours,
    )
    _warn(_diagnostics(raw))
    keys = ("line", "month", "day", "hour", "status", "dv_lx", "nv_lx")
    return SkyMatrix(flat.reshape(rows, cols, 3), [dict(zip(keys, c)) for c in columns])


@_dataclass(frozen=True)
class RadianceScene:
    """A sky as a Radiance scene (``skylum radiance``): the scene description ``rad`` (a
    ``brightdata`` glow sky, the sun as a ``source``, a glowing ground), the data file ``dat``
    and the function file ``cal`` it names (``STEM.dat``, ``STEM.cal``), the sky's horizontal
    illuminance (lx) and the sun's direct normal illuminance (lx, ``None`` for no sun)."""

    rad: str
    dat: str
    cal: str
    sky_illuminance: float
    sun_dnv: Optional[float]

    def write(self, path: Union[str, "_os.PathLike[str]"]) -> None:
        """Writes ``PATH`` (the ``.rad``) with its ``.dat`` and ``.cal`` beside it."""
        base, _ = _os.path.splitext(_os.fspath(path))
        for ext, text in (("dat", self.dat), ("cal", self.cal), ("rad", self.rad)):
            with open(f"{base}.{ext}", "w", encoding="utf-8") as f:
                f.write(text)


def radiance_scene(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Union[str, _dt.datetime, None] = None,
    sun_algorithm: str = "spa",
    sun_dnv: Optional[float] = None,
    ground_reflectance: Optional[float] = None,
    resolution: float = 1.0,
    stem: str = "sky",
) -> RadianceScene:
    """A sky with an absolute level as a Radiance scene, as ``skylum radiance`` writes it: the
    sun's direct normal illuminance ``sun_dnv`` (lx) and the ground's reflectance default to
    the model's own (Preetham's attenuated sun, the physical sky's direct beam and albedo, the
    Perez efficacy of ``perez:dni=...``; else no sun and 0.2); ``resolution`` the data grid's
    step in degrees; ``stem`` the name of the ``.dat``/``.cal`` files the scene refers to."""
    z, a = _sun_degrees(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm)
    rad, dat, cal, e, dnv = _skylum._radiance_scene(
        spec, z, a, _float_or_none("sun_dnv", sun_dnv),
        _float_or_none("ground_reflectance", ground_reflectance), float(resolution), str(stem),
    )
    return RadianceScene(rad, dat, cal, e, dnv)


def physical_precompute(spec: str = "physical", cache_dir: Union[str, "_os.PathLike[str]", None] = None) -> dict:
    """Precomputes the physical sky's tables of ``spec`` (every sun angle) into the cache
    (``skylum physical precompute``): later skies of that atmosphere, in Python, the command
    line and the viewer alike, take them from there. Returns ``path``, ``seconds``, ``bytes``."""
    path, secs, n = _skylum._physical_precompute(spec, None if cache_dir is None else _os.fspath(cache_dir))
    return {"path": path, "seconds": secs, "bytes": n}


def physical_cache_dir(cache_dir: Union[str, "_os.PathLike[str]", None] = None) -> Optional[str]:
    """The physical-table cache directory: ``cache_dir``, else ``$SKYLUM_CACHE_DIR``, else the
    platform's cache folder (``~/.cache/skylum`` on Linux); ``None`` when none is known."""
    return _skylum._physical_cache_dir(None if cache_dir is None else _os.fspath(cache_dir))


def physical_cache_clear(cache_dir: Union[str, "_os.PathLike[str]", None] = None) -> int:
    """Removes the physical sky's table files from the cache (``skylum physical cache clear``);
    returns how many."""
    return _skylum._physical_cache_clear(None if cache_dir is None else _os.fspath(cache_dir))


@_dataclass(frozen=True)
class Report:
    """What ``report`` wrote: every file (``index.html`` last) and the medians per model as a
    Markdown table (``medians.md``)."""

    files: List[str]
    medians: str


def report(
    out_dir: Union[str, "_os.PathLike[str]"],
    measured: Union[str, "_os.PathLike[str]"],
    models: Optional[Sequence[str]] = None,
    *,
    error: str = "relative",
    spectral: Union[str, Sequence[float], None] = "bruneton",
    map_size: int = 260,
) -> Report:
    """``skylum report --measured MEASURED --out OUT_DIR``: every model of ``models`` (the
    fittable ones, ``fittable_models()``; ``None``: all) fitted to every capture under
    ``measured`` (a Kider et al. 2014 capture, a folder of captures, or a CSV scan with its sun)
    by the relative, zenith-normalised and absolute errors, ranked by ``error``, spectra compared
    at ``spectral`` (``"bruneton"``: Bruneton's 31 wavelengths 360-712.5 nm; a sequence of nm;
    ``None``: no spectra). The same files, byte for byte, as the command line writes (HTML, CSV,
    JSON, residual maps, cuts, spectra), all at once."""
    if isinstance(spectral, str):
        if spectral != "bruneton":
            raise ValueError(f"spectral {spectral}: expected 'bruneton', a sequence of nm or None")
        nms, bruneton = None, True
    elif spectral is None:
        nms, bruneton = None, False
    else:
        nms, bruneton = [float(x) for x in spectral], False
    files, medians = _skylum._report(
        _os.fspath(out_dir),
        _os.fspath(measured),
        None if models is None else [str(m) for m in models],
        error,
        nms,
        bruneton,
        int(map_size),
    )
    return Report(files, medians)
