//! Integrals over the sky hemisphere.
//!
//! The one shared quadrature of skylum: the cosine-weighted integral that turns a luminance
//! distribution into horizontal illuminance, `E = int L(omega) cos Z d omega` (the standard
//! definition; e.g. CIE S 011/E:2003, where `Dv = Lz int (L/Lz) cos Z d omega`).
//!
//! With `d omega = sin Z dZ d alpha`, `int f cos Z d omega = int_0^pi/2 int_0^2pi f cos Z sin Z
//! d alpha dZ`. skylum integrates `Z` by composite Gauss-Legendre and the azimuth by the
//! trapezoidal rule (spectrally accurate for periodic integrands), with the azimuth grid aligned
//! on a given meridian (the sun's) so that the circumsolar peak sits on a grid line. `Z` rather
//! than `cos Z` is the variable because the indicatrix `exp(d chi)` of a sun at the zenith is smooth
//! in `Z` but has a square-root singularity in `cos Z`.

use std::f64::consts::TAU;

/// Nodes and weights of 8-point Gauss-Legendre on `[-1, 1]` (Abramowitz & Stegun, table 25.4).
#[allow(clippy::excessive_precision)] // the table's digits, as published
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Resolution of a hemispherical quadrature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quadrature {
    /// Panels in the zenith angle `Z`, each with 8 Gauss-Legendre nodes.
    pub zenith_panels: usize,
    /// Trapezoid steps in azimuth over the full circle.
    pub azimuth_steps: usize,
}

impl Default for Quadrature {
    /// 24 x 8 nodes in `Z`, 360 steps in azimuth: the CIE skies to better than 1e-5 relative.
    fn default() -> Self {
        Self {
            zenith_panels: 24,
            azimuth_steps: 360,
        }
    }
}

impl Quadrature {
    /// `int f(Z, alpha) cos Z d omega` over the upper hemisphere; `f` takes the zenith angle and
    /// the azimuth in radians. The azimuth grid starts at `azimuth0` (put the sun there).
    pub fn cos_weighted(&self, azimuth0: f64, mut f: impl FnMut(f64, f64) -> f64) -> f64 {
        let n = self.zenith_panels.max(1);
        let m = self.azimuth_steps.max(4);
        let h = std::f64::consts::FRAC_PI_2 / n as f64;
        let da = TAU / m as f64;
        let mut total = 0.0;
        for p in 0..n {
            let mid = (p as f64 + 0.5) * h;
            for &(x, w) in &GL8 {
                for s in [-x, x] {
                    let z = mid + 0.5 * h * s;
                    let (sz, cz) = z.sin_cos();
                    let mut ring = 0.0;
                    for k in 0..m {
                        ring += f(z, azimuth0 + k as f64 * da);
                    }
                    total += 0.5 * h * w * cz * sz * ring * da;
                }
            }
        }
        total
    }
}

impl Quadrature {
    /// `int f(Z, gamma, cos gamma) cos Z d omega` over the upper hemisphere, with `gamma` the
    /// angle from each node to `sun` (computed as in [`crate::angles::angle_between`]) and the
    /// azimuth grid aligned on the sun: the illuminance integral of a sun-relative distribution.
    pub fn cos_weighted_around(
        &self,
        sun: &crate::angles::Sun,
        mut f: impl FnMut(f64, f64, f64) -> f64,
    ) -> f64 {
        let (zs, az) = (sun.zenith(), sun.azimuth());
        self.cos_weighted(az, |z, a| {
            let gamma = crate::angles::angle_between(z, a, zs, az);
            f(z, gamma, gamma.cos())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn uniform_sky_gives_pi() {
        let v = Quadrature::default().cos_weighted(0.0, |_, _| 1.0);
        assert!((v - PI).abs() < 1e-13, "{v}");
    }

    #[test]
    fn moon_spencer_gives_seven_pi_over_nine() {
        // (1 + 2 cos Z) / 3 integrates to 7 pi / 9 (CIE traditional overcast sky).
        let v = Quadrature::default().cos_weighted(0.3, |z, _| (1.0 + 2.0 * z.cos()) / 3.0);
        assert!((v - 7.0 * PI / 9.0).abs() < 1e-13, "{v}");
    }

    #[test]
    fn azimuthal_dependence_integrates_exactly() {
        // int (1 + sin Z cos a) cos Z dw = pi (the cos a term vanishes).
        let v = Quadrature::default().cos_weighted(0.0, |z, a| 1.0 + z.sin() * a.cos());
        assert!((v - PI).abs() < 1e-12, "{v}");
    }
}
