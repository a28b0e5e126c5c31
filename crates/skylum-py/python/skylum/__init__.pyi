"""Type stubs of skylum (see __init__.py for the documentation and sources)."""

import datetime
import os
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Time = Union[str, datetime.datetime]
_Path = Union[str, "os.PathLike[str]"]
_F64 = npt.NDArray[np.float64]

class SkylumWarning(UserWarning): ...

class Diagnostic:
    kind: str
    model: str
    message: str
    count: int
    zenith_deg: Optional[float]
    azimuth_deg: Optional[float]
    text: str

class EvalResult:
    luminance: _F64
    relative: _F64
    x: _F64
    y: _F64
    diagnostics: List[Diagnostic]

class Zenith:
    luminance: float
    relative: float
    x: float
    y: float

class Spectrum:
    wavelengths_nm: _F64
    values: _F64

class Sky:
    def __init__(
        self,
        spec: str,
        sun_zenith: Optional[float] = None,
        sun_azimuth: Optional[float] = None,
        *,
        lat: Optional[float] = None,
        lon: Optional[float] = None,
        time: Optional[_Time] = None,
        sun_algorithm: Literal["spa", "preetham"] = "spa",
    ) -> None: ...
    @property
    def spec(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def sun_zenith(self) -> float: ...
    @property
    def sun_azimuth(self) -> float: ...
    @property
    def diagnostics(self) -> List[Diagnostic]: ...
    def eval(self, zenith_deg: npt.ArrayLike, azimuth_deg: npt.ArrayLike) -> EvalResult: ...
    def zenith(self) -> Zenith: ...
    def spectrum(
        self,
        zenith_deg: npt.ArrayLike,
        azimuth_deg: npt.ArrayLike,
        white: str = "D65",
        band: Literal["visible", "full"] = "visible",
    ) -> Spectrum: ...

def models() -> List[dict]: ...

class SunPosition:
    zenith_deg: float
    azimuth_deg: float
    @property
    def above_horizon(self) -> bool: ...

def sun(
    lat: float,
    lon: float,
    time: _Time,
    algorithm: Literal["spa", "preetham"] = "spa",
    *,
    elevation: float = 0.0,
    pressure: float = 1013.25,
    temperature: float = 15.0,
    delta_t: Optional[float] = None,
    refraction: bool = True,
) -> SunPosition: ...

class Comparison:
    a: str
    b: str
    sun_zenith: float
    sun_azimuth: float
    quantity: str
    cells: int
    stats: Optional[Dict[str, float]]
    diagnostics: List[Diagnostic]

def compare(
    a: str,
    b: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    grid: int = 90,
) -> Comparison: ...

class Measured:
    zenith_deg: _F64
    azimuth_deg: _F64
    luminance: _F64
    x: _F64
    y: _F64
    solid_angle: _F64
    bad: npt.NDArray[np.bool_]
    @property
    def name(self) -> str: ...
    @property
    def sun_zenith(self) -> Optional[float]: ...
    @property
    def sun_azimuth(self) -> Optional[float]: ...
    @property
    def time(self) -> Optional[str]: ...
    @property
    def site(self) -> Optional[Tuple[float, float, float]]: ...
    @property
    def notes(self) -> List[str]: ...
    @property
    def illuminance(self) -> float: ...
    @property
    def bad_reasons(self) -> List[Optional[str]]: ...
    def __len__(self) -> int: ...

def read_measured(
    path: _Path,
    *,
    kider_azimuth: Literal["ccw", "cw"] = "ccw",
    kider_azimuth_offset: Optional[float] = None,
    bad: Union[Sequence[int], Literal["none"], None] = None,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
) -> Measured: ...

class Candidate:
    spec: str
    error: float
    scale: float

class FitResult:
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
    def spec(self) -> str: ...

@overload
def fit(
    model: Literal["preetham", "preetham-cie", "cie", "perez", "hosek", "physical", "physical-fast"],
    to: Union[str, "os.PathLike[str]", Measured, None] = None,
    *,
    zenith_deg: Optional[npt.ArrayLike] = None,
    azimuth_deg: Optional[npt.ArrayLike] = None,
    luminance: Optional[npt.ArrayLike] = None,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    error: Literal["relative", "absolute", "zenith"] = "relative",
    grid: int = 90,
    allow_invalid: bool = False,
    **measured_options: object,
) -> FitResult: ...
@overload
def fit(
    model: Literal["all"],
    to: Union[str, "os.PathLike[str]", Measured, None] = None,
    *,
    zenith_deg: Optional[npt.ArrayLike] = None,
    azimuth_deg: Optional[npt.ArrayLike] = None,
    luminance: Optional[npt.ArrayLike] = None,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    error: Literal["relative", "absolute", "zenith"] = "relative",
    grid: int = 90,
    allow_invalid: bool = False,
    **measured_options: object,
) -> List[FitResult]: ...
def fittable_models() -> List[str]: ...

@overload
def envmap(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    sun: Union[bool, Literal["disc"]] = False,
    sky: bool = True,
    sun_turbidity: Optional[float] = None,
    layout: Literal["equirect", "fisheye", "equal-area"] = "equirect",
    size: Optional[Tuple[int, int]] = None,
    ground: str = "black",
    white: str = "D65",
    units: Literal["radiance", "luminance"] = "radiance",
    encoding: Literal["srgb", "aces", "grey"] = "srgb",
    metadata: Literal[False] = False,
) -> npt.NDArray[np.float32]: ...
@overload
def envmap(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    sun: Union[bool, Literal["disc"]] = False,
    sky: bool = True,
    sun_turbidity: Optional[float] = None,
    layout: Literal["equirect", "fisheye", "equal-area"] = "equirect",
    size: Optional[Tuple[int, int]] = None,
    ground: str = "black",
    white: str = "D65",
    units: Literal["radiance", "luminance"] = "radiance",
    encoding: Literal["srgb", "aces", "grey"] = "srgb",
    metadata: Literal[True] = ...,
) -> Tuple[npt.NDArray[np.float32], Dict[str, str]]: ...
@overload
def envmap(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    sun: Literal["light"],
    sky: bool = True,
    sun_turbidity: Optional[float] = None,
    layout: Literal["equirect", "fisheye", "equal-area"] = "equirect",
    size: Optional[Tuple[int, int]] = None,
    ground: str = "black",
    white: str = "D65",
    units: Literal["radiance", "luminance"] = "radiance",
    encoding: Literal["srgb", "aces", "grey"] = "srgb",
    metadata: bool = False,
) -> Tuple[Any, ...]: ...

class Figure:
    id: str
    title: str
    image: str
    files: List[str]
    diagnostics: List[str]

def figures(out_dir: _Path, measured: Sequence[_Path] = ()) -> List[Figure]: ...

class Report:
    files: List[str]
    medians: str

def report(out_dir: _Path, measured: _Path, models: Optional[Sequence[str]] = None, *, error: str = "relative", spectral: Union[str, Sequence[float], None] = "bruneton", map_size: int = 260) -> Report: ...

class Sunlight:
    spec: str
    wavelengths_nm: npt.NDArray[np.float64]
    direct_normal: Dict[str, Any]
    diffuse_horizontal: Dict[str, Any]
    global_horizontal: Dict[str, Any]

def sunlight(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
) -> Sunlight: ...

class SkyMatrix:
    values: npt.NDArray[np.float32]
    columns: List[Dict[str, Any]]

def daymtx(
    weather: Union[str, "os.PathLike[str]"],
    *,
    patches: str = "tregenza",
    model: str = "perez",
    units: Literal["radiance", "luminance", "solar"] = "radiance",
    clamps: Literal["radiance", "none"] = "radiance",
    solar_position: Literal["radiance", "spa"] = "radiance",
    ground_reflectance: Union[float, Sequence[float]] = 0.2,
    sky_colour: Sequence[float] = (1.0, 1.0, 1.0),
    sky_only: bool = False,
    sun_only: bool = False,
    hours: Optional[str] = None,
) -> SkyMatrix: ...

class RadianceScene:
    rad: str
    dat: str
    cal: str
    sky_illuminance: float
    sun_dnv: Optional[float]
    def write(self, path: Union[str, "os.PathLike[str]"]) -> None: ...

def radiance_scene(
    spec: str,
    sun_zenith: Optional[float] = None,
    sun_azimuth: Optional[float] = None,
    *,
    lat: Optional[float] = None,
    lon: Optional[float] = None,
    time: Optional[_Time] = None,
    sun_algorithm: Literal["spa", "preetham"] = "spa",
    sun_dnv: Optional[float] = None,
    ground_reflectance: Optional[float] = None,
    resolution: float = 1.0,
    stem: str = "sky",
) -> RadianceScene: ...
def physical_precompute(spec: str = "physical", cache_dir: Union[str, "os.PathLike[str]", None] = None) -> Dict[str, Any]: ...
def physical_cache_dir(cache_dir: Union[str, "os.PathLike[str]", None] = None) -> Optional[str]: ...
def physical_cache_clear(cache_dir: Union[str, "os.PathLike[str]", None] = None) -> int: ...
