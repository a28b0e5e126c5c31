//! What a model gives for one sky direction.

/// The value of a sky model in one direction.
///
/// `relative` is always present (luminance divided by the zenith luminance). `luminance` is absent
/// for distributions that are defined only relative to the zenith (e.g. a CIE sky without a
/// zenith luminance); `chromaticity` is absent for luminance-only models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkySample {
    /// Luminance in cd/m^2, if the model is absolute.
    pub luminance: Option<f64>,
    /// Luminance relative to the zenith luminance, `L / Lz`.
    pub relative: f64,
    /// CIE 1931 chromaticity `[x, y]`, if the model has colour.
    pub chromaticity: Option<[f64; 2]>,
}

impl SkySample {
    /// CIE 1931 XYZ tristimulus values, with `Y` the luminance in cd/m^2:
    /// `X = x Y / y`, `Z = (1 - x - y) Y / y` (CIE 15:2004, eq. 7.3). Needs both luminance and
    /// chromaticity.
    pub fn xyz(&self) -> Option<[f64; 3]> {
        let y_lum = self.luminance?;
        let [x, y] = self.chromaticity?;
        Some(xyy_to_xyz(x, y, y_lum))
    }
}

/// `xyY -> XYZ` (CIE 15:2004, eq. 7.3): `X = x Y / y`, `Z = (1 - x - y) Y / y`.
pub fn xyy_to_xyz(x: f64, y: f64, lum: f64) -> [f64; 3] {
    [x * lum / y, lum, (1.0 - x - y) * lum / y]
}
