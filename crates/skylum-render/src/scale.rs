//! False-colour scales.
//!
//! [`DecadeScale`] is the review's logarithmic scale (Zotti et al. 2007, Figs. 4-7): one hue per
//! decade of magnitude, with brightness running from dark to full within each decade, so that
//! both the order of magnitude (hue) and the position inside it (brightness) can be read.
//! Negative and invalid values get a colour of their own, red, as in the review's Fig. 1; red is
//! not one of the decade hues.
//!
//! [`DivergingScale`] shows ratios on a logarithmic axis: blue below 1, white at 1, orange above.

/// The colour of negative, zero or non-finite values: red (the review's Fig. 1).
pub const INVALID: [u8; 3] = [230, 0, 0];
/// The colour of values below the lowest decade of a scale.
pub const BELOW: [u8; 3] = [0, 0, 0];

/// Decade hues at full brightness, lowest decade first; none of them is red.
const HUES: [[f32; 3]; 7] = [
    [0.60, 0.30, 1.00], // violet
    [0.15, 0.40, 1.00], // blue
    [0.00, 0.85, 0.90], // cyan
    [0.20, 0.85, 0.20], // green
    [1.00, 0.90, 0.10], // yellow
    [0.95, 0.55, 0.85], // pink
    [1.00, 1.00, 1.00], // white
];

/// Brightness at the bottom of each decade (it runs linearly to 1 at the top).
const DECADE_FLOOR: f32 = 0.28;

/// How a value falls on a scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Classified {
    /// Inside the scale.
    Inside([u8; 3]),
    /// Positive but below the lowest decade.
    Below,
    /// Above the highest decade: drawn at the top colour and counted.
    Above([u8; 3]),
    /// Negative, zero or not finite.
    Invalid,
}

impl Classified {
    /// The colour to draw.
    pub fn rgb(&self) -> [u8; 3] {
        match *self {
            Classified::Inside(c) | Classified::Above(c) => c,
            Classified::Below => BELOW,
            Classified::Invalid => INVALID,
        }
    }
}

/// The review's logarithmic scale: decades `10^lo .. 10^hi`, one hue each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecadeScale {
    /// Exponent of the lowest decade's lower bound.
    pub lo: i32,
    /// Exponent of the highest decade's upper bound (`hi > lo`).
    pub hi: i32,
}

impl DecadeScale {
    /// Most decades a scale holds (one hue each).
    pub const MAX_DECADES: i32 = HUES.len() as i32;

    /// Decades `10^lo .. 10^hi`, at most [`Self::MAX_DECADES`] of them (the lowest are dropped).
    pub fn new(lo: i32, hi: i32) -> Self {
        let hi = hi.max(lo + 1);
        Self {
            lo: lo.max(hi - Self::MAX_DECADES),
            hi,
        }
    }

    /// The smallest scale of whole decades that holds every positive finite value of `values`;
    /// `default` when there is none.
    pub fn fitting(values: impl IntoIterator<Item = f64>, default: (i32, i32)) -> Self {
        let (mut mn, mut mx) = (f64::INFINITY, 0.0f64);
        for v in values {
            if v > 0.0 && v.is_finite() {
                mn = mn.min(v);
                mx = mx.max(v);
            }
        }
        if mx == 0.0 {
            return Self::new(default.0, default.1);
        }
        let lo = mn.log10().floor() as i32;
        let mut hi = mx.log10().ceil() as i32;
        if hi == lo {
            hi += 1;
        }
        Self::new(lo, hi)
    }

    /// Number of decades.
    pub fn decades(&self) -> i32 {
        self.hi - self.lo
    }

    /// Where `v` falls, and its colour. A decade `[10^k, 10^(k+1))` starts at its darkest.
    pub fn classify(&self, v: f64) -> Classified {
        if !(v > 0.0 && v.is_finite()) {
            return Classified::Invalid;
        }
        let e = v.log10();
        if e < self.lo as f64 {
            return Classified::Below;
        }
        if e >= self.hi as f64 {
            return if e == self.hi as f64 {
                Classified::Inside(self.colour_at(self.hi - 1, 1.0))
            } else {
                Classified::Above(self.colour_at(self.hi - 1, 1.0))
            };
        }
        let k = e.floor() as i32;
        // Guard against log10 rounding just below an exact power of ten.
        let (k, f) = if 10f64.powi(k + 1) <= v {
            (k + 1, 0.0)
        } else {
            (k, e - k as f64)
        };
        Classified::Inside(self.colour_at(k, f as f32))
    }

    /// The colour of `v` (see [`Self::classify`]).
    pub fn rgb(&self, v: f64) -> [u8; 3] {
        self.classify(v).rgb()
    }

    /// Colour at fraction `f` (0..=1) of decade `k` (`lo <= k < hi`).
    pub fn colour_at(&self, k: i32, f: f32) -> [u8; 3] {
        let hue = HUES[((k - self.lo).clamp(0, HUES.len() as i32 - 1)) as usize];
        let b = DECADE_FLOOR + (1.0 - DECADE_FLOOR) * f.clamp(0.0, 1.0);
        [
            (hue[0] * b * 255.0).round() as u8,
            (hue[1] * b * 255.0).round() as u8,
            (hue[2] * b * 255.0).round() as u8,
        ]
    }
}

/// A diverging scale for ratios: `log10(ratio)` over `-span..span` from blue through white (1) to
/// orange; invalid ratios (negative, zero, not finite) are black.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivergingScale {
    /// Half-width in decades (e.g. 1 shows 0.1 .. 10).
    pub span: f64,
}

impl DivergingScale {
    /// The colour of a ratio.
    pub fn rgb(&self, ratio: f64) -> [u8; 3] {
        if !(ratio > 0.0 && ratio.is_finite()) {
            return [0, 0, 0];
        }
        let t = (ratio.log10() / self.span).clamp(-1.0, 1.0);
        let (end, t) = if t < 0.0 {
            ([0.13, 0.30, 0.80], -t)
        } else {
            ([0.90, 0.45, 0.05], t)
        };
        let mix = |e: f64| ((1.0 - t) * 1.0 + t * e) * 255.0;
        [
            mix(end[0]).round() as u8,
            mix(end[1]).round() as u8,
            mix(end[2]).round() as u8,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decade_boundaries_land_where_they_should() {
        let s = DecadeScale::new(0, 4);
        for k in 0..4 {
            let at = 10f64.powi(k);
            // Exactly 10^k: the darkest colour of decade k.
            assert_eq!(s.rgb(at), s.colour_at(k, 0.0), "10^{k}");
            if k > 0 {
                // Just below: the brightest of the decade before, a different hue.
                let below = s.rgb(at * (1.0 - 1e-12));
                assert_eq!(below, s.colour_at(k - 1, 1.0));
                assert_ne!(below, s.rgb(at));
            }
        }
        // Half-way in log within a decade: half brightness of that hue.
        assert_eq!(s.rgb(10f64.powf(2.5)), s.colour_at(2, 0.5));
        assert_eq!(s.rgb(1e4), s.colour_at(3, 1.0));
        assert!(matches!(s.classify(2e4), Classified::Above(_)));
        assert!(matches!(s.classify(0.5), Classified::Below));
    }

    #[test]
    fn invalid_values_are_red_and_red_is_no_decade_hue() {
        let s = DecadeScale::new(-2, 5);
        for v in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
            assert_eq!(s.rgb(v), INVALID);
        }
        for k in s.lo..s.hi {
            for f in [0.0, 0.5, 1.0] {
                let c = s.colour_at(k, f);
                assert!(
                    !(c[0] > 150 && c[1] < 60 && c[2] < 60),
                    "decade {k} looks red: {c:?}"
                );
            }
        }
    }

    #[test]
    fn fitting_covers_the_data() {
        let s = DecadeScale::fitting([3.0, 450.0, -2.0, f64::NAN], (0, 1));
        assert_eq!((s.lo, s.hi), (0, 3));
        let s = DecadeScale::fitting([1e-9, 1e9], (0, 1));
        assert_eq!(s.decades(), DecadeScale::MAX_DECADES);
        assert_eq!(s.hi, 9);
        assert_eq!(DecadeScale::fitting([], (1, 3)), DecadeScale::new(1, 3));
    }

    #[test]
    fn diverging_is_white_at_one() {
        let d = DivergingScale { span: 1.0 };
        assert_eq!(d.rgb(1.0), [255, 255, 255]);
        assert!(d.rgb(0.1)[2] > d.rgb(0.1)[0]);
        assert!(d.rgb(10.0)[0] > d.rgb(10.0)[2]);
        assert_eq!(d.rgb(-1.0), [0, 0, 0]);
    }
}
