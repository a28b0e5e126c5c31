//! The fitted datasets of Hosek & Wilkie's reference implementation, `ArHosekSkyModel.c` v1.4a,
//! built into the library: bare little-endian binary64 arrays in the layout of the reference's
//! C headers (`ArHosekSkyModelData_Spectral.h`, `_CIEXYZ.h`, `_RGB.h`), described, with their
//! provenance and the BSD licence, in `crates/skylum/data/hosek/README.md`.

const SPECTRAL: &[u8] = include_bytes!("../../../data/hosek/spectral.bin");
const XYZ: &[u8] = include_bytes!("../../../data/hosek/xyz.bin");
const RGB: &[u8] = include_bytes!("../../../data/hosek/rgb.bin");
const SOLAR: &[u8] = include_bytes!("../../../data/hosek/solar.bin");

/// Coefficients per channel: `[albedo 2][turbidity 10][control point 6][9]`.
const COEFFICIENTS: usize = 2 * 10 * 6 * 9;
/// Radiances per channel: `[albedo 2][turbidity 10][control point 6]`.
const RADIANCES: usize = 2 * 10 * 6;
/// Solar radiance coefficients per band: `[turbidity 10][piece 45][4]` (`solarDatasets`).
const SOLAR_PER_BAND: usize = 10 * PIECES * 4;

/// Spectral bands of the spectral set: 320, 360, ..., 720 nm.
pub const BANDS: usize = 11;
/// Pieces of the solar radiance function over the elevation (`pieces` in the reference).
pub const PIECES: usize = 45;

const _: () = assert!(SPECTRAL.len() == 8 * BANDS * (COEFFICIENTS + RADIANCES));
const _: () = assert!(XYZ.len() == 8 * 3 * (COEFFICIENTS + RADIANCES));
const _: () = assert!(RGB.len() == 8 * 3 * (COEFFICIENTS + RADIANCES));
const _: () = assert!(SOLAR.len() == 8 * BANDS * (SOLAR_PER_BAND + 6));

/// Number `i` of a binary64 array.
#[inline]
fn value(bytes: &[u8], i: usize) -> f64 {
    let b: [u8; 8] = bytes[8 * i..8 * i + 8]
        .try_into()
        .expect("eight bytes per number");
    f64::from_le_bytes(b)
}

/// One of the reference's sky datasets: `channels` channels, each with its coefficients and
/// its radiances (`datasets` / `datasetsRad`, `datasetsXYZ` / `datasetsXYZRad`, `datasetsRGB` /
/// `datasetsRGBRad`).
#[derive(Debug, Clone, Copy)]
pub struct SkySet {
    bytes: &'static [u8],
    channels: usize,
}

impl SkySet {
    /// Number of channels.
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// Coefficient `k` (0..9, stored order `A B C D E F G I H`) of channel `c` at albedo dataset
    /// `a` (0 or 1), turbidity `t + 1` (`t` 0..10) and control point `p` (0..6).
    #[inline]
    pub fn coefficient(&self, c: usize, a: usize, t: usize, p: usize, k: usize) -> f64 {
        value(self.bytes, c * COEFFICIENTS + a * 540 + t * 54 + p * 9 + k)
    }

    /// The radiance `L_M` of channel `c` at albedo dataset `a`, turbidity `t + 1`, control
    /// point `p`.
    #[inline]
    pub fn radiance(&self, c: usize, a: usize, t: usize, p: usize) -> f64 {
        value(
            self.bytes,
            self.channels * COEFFICIENTS + c * RADIANCES + a * 60 + t * 6 + p,
        )
    }
}

/// The spectral set: 11 bands, 320..=720 nm in 40 nm, W m^-2 sr^-1 nm^-1.
pub const SPECTRAL_SET: SkySet = SkySet {
    bytes: SPECTRAL,
    channels: BANDS,
};
/// The CIE XYZ set (`683 lm/W x Y` is the luminance).
pub const XYZ_SET: SkySet = SkySet {
    bytes: XYZ,
    channels: 3,
};
/// The RGB set (linear sRGB primaries, the scale of the XYZ set).
pub const RGB_SET: SkySet = SkySet {
    bytes: RGB,
    channels: 3,
};

/// Coefficient `k` (0..4, the highest power first) of the solar radiance polynomial of band
/// `band`, turbidity `t + 1`, piece `piece` (`solarDatasets[band][180 t + 4 piece + k]`).
#[inline]
pub fn solar(band: usize, t: usize, piece: usize, k: usize) -> f64 {
    value(
        SOLAR,
        band * SOLAR_PER_BAND + t * PIECES * 4 + piece * 4 + k,
    )
}

/// Limb darkening coefficient `i` (0..6, the constant first) of band `band`
/// (`limbDarkeningDatasets[band][i]`).
#[inline]
pub fn limb_darkening(band: usize, i: usize) -> f64 {
    value(SOLAR, BANDS * SOLAR_PER_BAND + band * 6 + i)
}
