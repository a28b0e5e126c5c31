//! The nodes `physical-fast` is fitted on: the sun zenith angles of the sweep's blocks, the
//! atmosphere nodes (per-band aerosol optical depth, single-scattering albedo, ozone column)
//! and the view grid of the sky's tables.

/// View zenith nodes of the tables, 0..=90 deg (1 deg apart, the physical sky's own nodes).
pub const NV: usize = 91;
/// Azimuth-from-the-sun nodes of the tables, 0..=180 deg (6 deg apart).
pub const NA: usize = 31;

/// The power of the aerosol nodes' spacing: `tau_i = 3 (i / 11)^TAU_POWER`.
pub const TAU_POWER: f64 = 2.5;

/// The view zenith nodes that bound the groups of cells with an aerosol air mass of their own
/// ([`super::make::best_airmass`]): one group, the whole sky. (Groups of their own near the
/// horizon, tried, let the air mass's factor grow across a row by up to `e^130` at the deepest
/// node, which spoils the low-rank fit; the denser thin-aerosol nodes serve the horizon
/// instead.)
pub const VIEW_GROUPS: [usize; 2] = [0, NV];
/// Groups of [`VIEW_GROUPS`].
pub const GROUPS: usize = VIEW_GROUPS.len() - 1;

/// The cells of group `g` (a range of the cell index `v * NA + a`).
pub fn group_cells(g: usize) -> std::ops::Range<usize> {
    VIEW_GROUPS[g] * NA..VIEW_GROUPS[g + 1] * NA
}

/// The grid of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Sun zenith angles of the blocks, degrees: 5 deg apart to 70, then closer toward the
    /// horizon, where the sky changes fastest with the sun.
    pub sun_zeniths_deg: Vec<f64>,
    /// Aerosol optical depths of one band, `3 (i / 11)^2.5` ([`TAU_POWER`]): uniform in
    /// `tau^(1/2.5)`, which puts nodes where the sky changes fastest (thin aerosol: near the
    /// horizon the view path holds tens of vertical columns of it, and the first node, 0.0076,
    /// keeps `exp(-tau m)` within a factor of two there) and reaches `3`, above the largest band
    /// depth of the domain (aod 1, alpha 2.5 at 360 nm: 2.88).
    pub taus: Vec<f64>,
    /// Single-scattering albedos, uniform over the domain 0.75..=1.
    pub ssas: Vec<f64>,
    /// Ozone columns, DU.
    pub ozones: Vec<f64>,
}

impl Grid {
    /// The grid of this version.
    pub fn get() -> Self {
        let mut suns: Vec<f64> = (0..=14).map(|i| 5.0 * i as f64).collect();
        suns.extend([74.0, 78.0, 81.0, 84.0, 86.0, 88.0, 89.0, 90.0]);
        Self {
            sun_zeniths_deg: suns,
            taus: (0..12).map(|i| 3.0 * (i as f64 / 11.0).powf(TAU_POWER)).collect(),
            ssas: vec![0.75, 0.75 + 0.25 / 3.0, 0.75 + 0.5 / 3.0, 1.0],
            ozones: vec![200.0, 300.0, 450.0],
        }
    }

    /// The grid as text (for files' headers).
    pub fn describe(&self) -> String {
        format!(
            "grid suns {:?} taus {:?} ssas {:?} ozones {:?} view {NV}x{NA}",
            self.sun_zeniths_deg, self.taus, self.ssas, self.ozones
        )
    }
}
