//! The bulk path's arithmetic for a Hosek-Wilkie sky: eq. (9) of Hosek & Wilkie 2012
//! (`ArHosekSkyModel_GetRadianceInternal`) for every channel of the set, in plain arithmetic
//! with skylum's branch-free `exp` (no libm call, so that the loop over directions vectorises),
//! then the channels into CIE XYZ. The driver (`crate::field`) supplies `cos theta`, `gamma`
//! and `cos gamma`.
//!
//! The function factors into a part of the zenith angle alone and a part of the angle to the
//! sun: per channel, `s(theta) = L_M (1 + A e^(B / (cos theta + 0.01)))` and
//! `b(theta) = C + I sqrt(cos theta)` (the row), then
//! `s (b + D e^(E gamma) + F cos^2 gamma + G (1 + cos^2 gamma) / q^(3/2))`,
//! `q = 1 + H^2 - 2 H cos gamma`, with `q^(3/2)` as `q sqrt(q)`. The values equal
//! `HosekSky::sample` to rounding (the tests hold them to 1e-12 relative).

use super::formula::Channel;
use crate::math::fastmath::{self, Madd};

/// Per-channel coefficients, structure of arrays, and the matrix into XYZ.
#[derive(Debug, Clone)]
pub struct Kernel<const N: usize> {
    sun: [f64; 3],
    /// `L_M A`.
    la: [f64; N],
    b: [f64; N],
    /// `L_M`.
    l: [f64; N],
    c: [f64; N],
    d: [f64; N],
    e: [f64; N],
    f: [f64; N],
    g: [f64; N],
    i: [f64; N],
    /// `1 + H^2`.
    h2: [f64; N],
    /// `-2 H`.
    m2h: [f64; N],
    /// Channels to absolute XYZ (`Y` the luminance, cd/m^2).
    to_xyz: [[f64; N]; 3],
    /// `1 / zenith luminance`.
    inv_zenith: f64,
}

/// The zenith-angle part of the channels ([`Kernel::row`]).
#[derive(Debug, Clone, Copy)]
pub struct Row<const N: usize> {
    scale: [f64; N],
    base: [f64; N],
}

/// A sky's kernel: three channels (the XYZ or RGB set) or the eleven bands of the spectral set.
///
/// Made once per bulk call and moved into the driver's tasks, so its size does not matter.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum Kernels {
    /// The XYZ or RGB set.
    Tristimulus(Kernel<3>),
    /// The spectral set.
    Spectral(Kernel<11>),
}

impl<const N: usize> Kernel<N> {
    /// From the cooked channels, the matrix from the channels to absolute XYZ, the sun's unit
    /// vector and the zenith luminance (cd/m^2).
    pub(super) fn new(
        channels: &[Channel; N],
        to_xyz: [[f64; N]; 3],
        sun: [f64; 3],
        zenith_luminance: f64,
    ) -> Self {
        let k = |j: usize| -> [f64; N] { std::array::from_fn(|n| channels[n].config[j]) };
        let l: [f64; N] = std::array::from_fn(|n| channels[n].radiance);
        let h = k(8);
        Self {
            sun,
            la: std::array::from_fn(|n| l[n] * channels[n].config[0]),
            b: k(1),
            l,
            c: k(2),
            d: k(3),
            e: k(4),
            f: k(5),
            g: k(6),
            i: k(7),
            h2: h.map(|h| 1.0 + h * h),
            m2h: h.map(|h| -2.0 * h),
            to_xyz,
            inv_zenith: 1.0 / zenith_luminance,
        }
    }

    /// The sun's unit vector (x east, y north, z up).
    pub fn sun_vector(&self) -> [f64; 3] {
        self.sun
    }

    /// The zenith-angle part with the fast `exp` and multiply-adds of `M`: one division for all
    /// channels (`B / (cos theta + 0.01)` as `B (1 / (cos theta + 0.01))`).
    #[inline(always)]
    pub fn row_in<M: Madd>(&self, cos_theta: f64) -> Row<N> {
        let inv = 1.0 / (cos_theta + 0.01);
        // The fast cosine of pi/2 may come out a rounding below 0; the exact one is 6e-17.
        let z = cos_theta.max(0.0).sqrt();
        Row {
            scale: std::array::from_fn(|n| {
                M::madd(
                    self.la[n],
                    fastmath::exp_in::<M>(self.b[n] * inv),
                    self.l[n],
                )
            }),
            base: std::array::from_fn(|n| M::madd(self.i[n], z, self.c[n])),
        }
    }

    /// [`Kernel::row_in`] in plain arithmetic with the standard library's `exp`, once per row
    /// of a map.
    pub fn row(&self, cos_theta: f64) -> Row<N> {
        let z = cos_theta.max(0.0).sqrt();
        Row {
            scale: std::array::from_fn(|n| {
                self.la[n] * (self.b[n] / (cos_theta + 0.01)).exp() + self.l[n]
            }),
            base: std::array::from_fn(|n| self.i[n] * z + self.c[n]),
        }
    }

    /// `(relative, luminance, x, y)` for a row and `gamma`, `cos gamma`.
    #[inline(always)]
    pub fn eval<M: Madd>(&self, row: &Row<N>, gamma: f64, cos_gamma: f64) -> [f64; 4] {
        let c2 = cos_gamma * cos_gamma;
        let one_c2 = 1.0 + c2;
        let v: [f64; N] = std::array::from_fn(|n| {
            let q = M::madd(self.m2h[n], cos_gamma, self.h2[n]);
            let mie = one_c2 / (q * q.sqrt());
            let em = fastmath::exp_in::<M>(self.e[n] * gamma);
            let inner = M::madd(
                self.g[n],
                mie,
                M::madd(self.f[n], c2, M::madd(self.d[n], em, row.base[n])),
            );
            row.scale[n] * inner
        });
        let mut xyz = [0.0; 3];
        for (out, m) in xyz.iter_mut().zip(&self.to_xyz) {
            for n in 0..N {
                *out = M::madd(m[n], v[n], *out);
            }
        }
        let inv_sum = 1.0 / (xyz[0] + xyz[1] + xyz[2]);
        [
            xyz[1] * self.inv_zenith,
            xyz[1],
            xyz[0] * inv_sum,
            xyz[1] * inv_sum,
        ]
    }
}

/// The kernel in the bulk path's terms ([`crate::kernel::Kernel`]).
impl<const N: usize> crate::kernel::Kernel for Kernel<N> {
    type Row = Row<N>;

    fn sun_vector(&self) -> [f64; 3] {
        self.sun_vector()
    }

    #[inline(always)]
    fn row(&self, ct: f64) -> Self::Row {
        self.row(ct)
    }

    #[inline(always)]
    fn row_fast<M: Madd>(&self, ct: f64) -> Self::Row {
        self.row_in::<M>(ct)
    }

    #[inline(always)]
    fn eval<M: Madd>(&self, row: &Self::Row, gamma: f64, cg: f64) -> crate::bulk::BulkSample {
        let [relative, luminance, x, y] = self.eval::<M>(row, gamma, cg);
        crate::bulk::BulkSample {
            relative,
            luminance,
            x,
            y,
        }
    }
}
