//! The CIE 2003 standard general skies: ISO 15469:2004 / CIE S 011/E:2003.
//!
//! Fifteen relative luminance distributions built from six gradation groups (`a`, `b`) and six
//! indicatrix groups (`c`, `d`, `e`) in the CIE form of the Perez function (Zotti et al. 2007,
//! eq. (5)):
//!
//! `L / Lz = f(chi) phi(Z) / (f(Zs) phi(0))`, with `phi(Z) = 1 + a exp(b / cos Z)` (and
//! `phi(90 deg) = 1`) and `f(chi) = 1 + c [exp(d chi) - exp(d pi/2)] + e cos^2 chi`,
//!
//! plus type 16, the traditional overcast sky of Moon & Spencer (1942), the review's eq. (6):
//! `L / Lz = (1 + 2 cos Z) / 3`.
//!
//! The standard gives no absolute luminance. skylum takes the zenith luminance from one of
//! ([`ZenithSource`]):
//! - `Lz` given in cd/m^2;
//! - `Dv`, the diffuse horizontal illuminance (lx), through the exact hemispherical integral
//!   `Lz = Dv / int (L/Lz) cos Z d omega` (computed once per sky, by [`crate::integrate`]), or
//!   through Kittler & Darula's eq. 12 with `Ev = solar constant x sin(gamma_s)` (eq. 11);
//! - `DvEv`, the ratio `Dv / Ev`, through Kittler & Darula's eq. 12;
//! - `Tv`, the luminous turbidity, through Kittler & Darula's eq. 13 (types 11-13 only, the
//!   types whose `A1`, `A2` are published).
//!
//! Sources: groups and types from colour-science `colour/phenomena/sky/cie2003.py` and
//! Frudawski/LightingToolbox `cietable` (identical); Kittler & Darula, *CIE General Sky Standard
//! Defining Luminance Distributions*, eSim 2002, table 2 (as quoted by a public research note; the
//! status of each value is in [`KittlerDarula::status`]).

mod info;

pub use info::INFO;

use super::{
    Domain, FitLevel, FitParam, FitScan, FitSearch, FitSpace, ModelInfo, ModelKind, ParamInfo,
    SkyKind, Slider, ZenithLevel,
};
use crate::bulk::BulkSample;
use crate::kernel::perez::PerezLuminance;
use crate::kernel::{BulkVisitor, Kernel};
use crate::math::fastmath::Madd;
use crate::angles::{SkyDirection, Sun};
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::integrate::Quadrature;
use crate::perez::{PerezCoefficients, PerezForm, PerezFunction};
use crate::sample::SkySample;
use crate::spec::{spec_number, SpecParams};

/// A gradation group of ISO 15469: `(a, b)` of `phi(Z) = 1 + a exp(b / cos Z)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradationGroup {
    /// Roman numeral, I..VI.
    pub name: &'static str,
    /// `a`.
    pub a: f64,
    /// `b`.
    pub b: f64,
}

/// An indicatrix group of ISO 15469: `(c, d, e)` of
/// `f(chi) = 1 + c [exp(d chi) - exp(d pi/2)] + e cos^2 chi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndicatrixGroup {
    /// Number, 1..6.
    pub name: &'static str,
    /// `c`.
    pub c: f64,
    /// `d`.
    pub d: f64,
    /// `e`.
    pub e: f64,
}

/// The six gradation groups (ISO 15469:2004 table 1).
pub const GRADATION_GROUPS: [GradationGroup; 6] = [
    GradationGroup {
        name: "I",
        a: 4.0,
        b: -0.70,
    },
    GradationGroup {
        name: "II",
        a: 1.1,
        b: -0.80,
    },
    GradationGroup {
        name: "III",
        a: 0.0,
        b: -1.0,
    },
    GradationGroup {
        name: "IV",
        a: -1.0,
        b: -0.55,
    },
    GradationGroup {
        name: "V",
        a: -1.0,
        b: -0.32,
    },
    GradationGroup {
        name: "VI",
        a: -1.0,
        b: -0.15,
    },
];

/// The six indicatrix groups (ISO 15469:2004 table 2).
pub const INDICATRIX_GROUPS: [IndicatrixGroup; 6] = [
    IndicatrixGroup {
        name: "1",
        c: 0.0,
        d: -1.0,
        e: 0.0,
    },
    IndicatrixGroup {
        name: "2",
        c: 2.0,
        d: -1.5,
        e: 0.15,
    },
    IndicatrixGroup {
        name: "3",
        c: 5.0,
        d: -2.5,
        e: 0.30,
    },
    IndicatrixGroup {
        name: "4",
        c: 10.0,
        d: -3.0,
        e: 0.45,
    },
    IndicatrixGroup {
        name: "5",
        c: 16.0,
        d: -3.0,
        e: 0.30,
    },
    IndicatrixGroup {
        name: "6",
        c: 24.0,
        d: -2.8,
        e: 0.15,
    },
];

/// Kittler & Darula's eq. 12 coefficients `B, C, D, E` for one type, and eq. 13's `A1, A2`
/// where published, with how each value is sourced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KittlerDarula {
    /// `B`.
    pub b: f64,
    /// `C`.
    pub c: f64,
    /// `D`.
    pub d: f64,
    /// `E`.
    pub e: f64,
    /// `(A1, A2)` of eq. 13, where published.
    pub a1_a2: Option<(f64, f64)>,
    /// How the values are sourced: `[S]` quoted from a source (Darula & Kittler, eSim 2002,
    /// table 2), `[R]` without a primary source but checked against the exact hemispherical
    /// integral of the ISO relative distribution, `Lz/Dv = 1 / int (L/Lz) cos Z d omega`.
    pub status: &'static str,
}

/// One of the 16 CIE standard general skies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CieType {
    /// 1..16.
    pub number: u8,
    /// Index into [`GRADATION_GROUPS`] and [`INDICATRIX_GROUPS`]; `None` for type 16.
    pub groups: Option<(usize, usize)>,
    /// The standard's description (Zotti et al. 2007, table 1).
    pub description: &'static str,
    /// Kittler & Darula's zenith luminance coefficients (types 1..15).
    pub kittler_darula: Option<KittlerDarula>,
}

const fn kd(b: f64, c: f64, d: f64, e: f64, status: &'static str) -> Option<KittlerDarula> {
    Some(KittlerDarula {
        b,
        c,
        d,
        e,
        a1_a2: None,
        status,
    })
}

const fn kd_tv(
    b: f64,
    c: f64,
    d: f64,
    e: f64,
    a1: f64,
    a2: f64,
    status: &'static str,
) -> Option<KittlerDarula> {
    Some(KittlerDarula {
        b,
        c,
        d,
        e,
        a1_a2: Some((a1, a2)),
        status,
    })
}

const UNSOURCED: &str = "not sourced: no primary table reachable; B..E cross-checked against \
                         the integral of the ISO distribution [R]";

/// All 16 types (ISO 15469:2004 table 3; Kittler & Darula eSim 2002 table 2 for B..E, A1, A2).
pub const CIE_TYPES: [CieType; 16] = [
    CieType { number: 1, groups: Some((0, 0)), description: "CIE Standard Overcast Sky, steep luminance gradation towards zenith, azimuthal uniformity", kittler_darula: kd(54.63, 1.00, 0.00, 0.00, "B quoted from eSim 2002 [S]; C, D, E not sourced, exact against the integral [R]") },
    CieType { number: 2, groups: Some((0, 1)), description: "Overcast, with steep luminance gradation and slight brightening towards the sun", kittler_darula: kd(12.35, 3.68, 0.59, 50.47, UNSOURCED) },
    CieType { number: 3, groups: Some((1, 0)), description: "Overcast, moderately graded with azimuthal uniformity", kittler_darula: kd(48.30, 1.00, 0.00, 0.00, UNSOURCED) },
    CieType { number: 4, groups: Some((1, 1)), description: "Overcast, moderately graded and slight brightening towards the sun", kittler_darula: kd(12.23, 3.57, 0.57, 44.27, UNSOURCED) },
    CieType { number: 5, groups: Some((2, 0)), description: "Sky of uniform luminance", kittler_darula: kd(42.59, 1.00, 0.00, 0.00, "B = 42.6 quoted from eSim 2002 [S]; 42.59 = 133.8/pi; C, D, E exact [R]") },
    CieType { number: 6, groups: Some((2, 1)), description: "Partly cloudy sky, no gradation towards zenith, slight brightening towards the sun", kittler_darula: kd(11.84, 3.53, 0.55, 38.78, UNSOURCED) },
    CieType { number: 7, groups: Some((2, 2)), description: "Partly cloudy sky, no gradation towards zenith, brighter circumsolar region", kittler_darula: kd(21.72, 4.52, 0.64, 34.56, UNSOURCED) },
    CieType { number: 8, groups: Some((2, 3)), description: "Partly cloudy sky, no gradation towards zenith, distinct solar corona", kittler_darula: kd(29.35, 4.94, 0.70, 30.41, UNSOURCED) },
    CieType { number: 9, groups: Some((3, 1)), description: "Partly cloudy, with the obscured sun", kittler_darula: kd(10.34, 3.45, 0.50, 27.47, UNSOURCED) },
    CieType { number: 10, groups: Some((3, 2)), description: "Partly cloudy, with brighter circumsolar region", kittler_darula: kd(18.41, 4.27, 0.63, 24.04, UNSOURCED) },
    CieType { number: 11, groups: Some((3, 3)), description: "White-blue sky with distinct solar corona", kittler_darula: kd_tv(24.41, 4.60, 0.72, 20.76, 1.440, -0.750, "quoted from eSim 2002 table 2 [S]") },
    CieType { number: 12, groups: Some((4, 3)), description: "CIE Standard Clear Sky, low luminance turbidity", kittler_darula: kd_tv(23.00, 4.43, 0.74, 18.52, 1.036, 0.710, "quoted from eSim 2002 table 2 [S]") },
    CieType { number: 13, groups: Some((4, 4)), description: "CIE Standard Clear Sky, polluted atmosphere", kittler_darula: kd_tv(27.45, 4.61, 0.76, 16.59, 1.244, -0.840, "quoted from eSim 2002 table 2 [S]") },
    CieType { number: 14, groups: Some((5, 4)), description: "Cloudless turbid sky with broad solar corona", kittler_darula: kd(25.54, 4.40, 0.79, 14.56, UNSOURCED) },
    CieType { number: 15, groups: Some((5, 5)), description: "White-blue turbid sky with broad solar corona", kittler_darula: kd(28.08, 4.13, 0.79, 13.00, UNSOURCED) },
    CieType { number: 16, groups: None, description: "CIE Traditional Overcast Sky (Moon & Spencer 1942)", kittler_darula: None },
];

impl CieType {
    /// Type `n` (1..16).
    pub fn get(n: u8) -> Result<&'static CieType, Error> {
        CIE_TYPES
            .iter()
            .find(|t| t.number == n)
            .ok_or_else(|| Error::out_of_range("cie:type", n as f64, TYPE_RANGE))
    }

    /// The gradation group, if the type has one (types 1..15).
    pub fn gradation(&self) -> Option<&'static GradationGroup> {
        self.groups.map(|(g, _)| &GRADATION_GROUPS[g])
    }

    /// The indicatrix group, if the type has one (types 1..15).
    pub fn indicatrix(&self) -> Option<&'static IndicatrixGroup> {
        self.groups.map(|(_, i)| &INDICATRIX_GROUPS[i])
    }

    /// The groups as written in the standard, e.g. `V-4`; `-` for type 16.
    pub fn group_label(&self) -> String {
        match (self.gradation(), self.indicatrix()) {
            (Some(g), Some(i)) => format!("{}-{}", g.name, i.name),
            _ => "-".into(),
        }
    }

    /// The Perez coefficients `a..e` of the type (types 1..15).
    pub fn perez(&self) -> Option<PerezCoefficients> {
        let (g, i) = (self.gradation()?, self.indicatrix()?);
        Some(PerezCoefficients {
            a: g.a,
            b: g.b,
            c: i.c,
            d: i.d,
            e: i.e,
        })
    }
}

/// Valid sky types.
pub const TYPE_RANGE: Range = Range::closed(1.0, 16.0, "");

/// The luminous solar constant, klx: sources disagree.
pub mod solar_constant {
    /// 133.8 klx: used in Kittler & Darula's eSim 2002 equations, credited to CIE 85 (default).
    pub const CIE85_KLX: f64 = 133.8;
    /// 133.334 klx: Darula, Kittler & Gueymard, Solar Energy 79 (2005) 559-565.
    pub const DARULA_2005_KLX: f64 = 133.334;
    /// 127.5 klx: Radiance gendaylit (IES value).
    pub const IES_KLX: f64 = 127.5;
}

/// Kittler & Darula's zenith formulas are stated for sun zenith angles `10 deg <~ theta_s < 90 deg`
/// (Zotti et al. 2007, section 4, after Darula & Kittler eSim 2002). For a sun nearer the zenith
/// they are extrapolated (and `cos^D` of the solar altitude makes them grow without bound), which
/// skylum reports as a diagnostic.
pub const KD_MIN_SUN_ZENITH_DEG: f64 = 10.0;

/// The upper end of the same stated range, excluded: `theta_s < 90 deg` (Zotti et al. 2007,
/// section 4, after Darula & Kittler eSim 2002). With the sun on the horizon (`gamma_s = 0`) every
/// solar term of eq. 13 vanishes and only its offset `0.04 Tv` kcd/m^2 is left (120 cd/m^2 at
/// `Tv = 3`, whatever the sky type), and eq. 11 gives `Ev = 0`, so `Dv / Ev` of eq. 12 is
/// undefined: the sky's absolute scale is not valid there (see [`CieSky::absolute_scale_problem`]).
pub const KD_MAX_SUN_ZENITH_DEG: f64 = 90.0;

/// Where the absolute zenith luminance comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ZenithSource {
    /// None: the sky is relative only.
    Relative,
    /// Given, cd/m^2.
    Luminance(f64),
    /// Diffuse horizontal illuminance (lx) through the exact hemispherical integral.
    DiffuseIntegral(f64),
    /// Diffuse horizontal illuminance (lx) through Kittler & Darula eq. 12, with
    /// `Ev = solar constant x sin(gamma_s)` (eq. 11).
    DiffuseKittlerDarula(f64),
    /// `Dv / Ev` through Kittler & Darula eq. 12.
    DiffuseRatio(f64),
    /// Luminous turbidity through Kittler & Darula eq. 13.
    Turbidity(f64),
}

/// A CIE standard general sky with its zenith luminance source.
#[derive(Debug, Clone, PartialEq)]
pub struct Cie {
    sky_type: &'static CieType,
    zenith: ZenithSource,
    solar_constant_klx: f64,
}

impl Cie {
    /// Type `number` (1..16) with a zenith source, and the luminous solar constant in klx used by
    /// eq. 11 ([`solar_constant::CIE85_KLX`] by default).
    ///
    /// ```
    /// use skylum::models::cie::{Cie, ZenithSource};
    /// let c = Cie::new(12, ZenithSource::Relative, 133.8).unwrap();
    /// assert_eq!(c.spec(), "cie:type=12");
    /// assert!(Cie::new(17, ZenithSource::Relative, 133.8).is_err());
    /// assert!(Cie::new(1, ZenithSource::Turbidity(3.0), 133.8).is_err()); // no A1, A2 for type 1
    /// ```
    pub fn new(number: u8, zenith: ZenithSource, solar_constant_klx: f64) -> Result<Self, Error> {
        let sky_type = CieType::get(number)?;
        let positive = |name: &str, v: f64| {
            if Range::above(0.0, "").contains(v) {
                Ok(())
            } else {
                Err(Error::out_of_range(
                    format!("cie:{name}"),
                    v,
                    Range::above(0.0, ""),
                ))
            }
        };
        match zenith {
            ZenithSource::Relative => {}
            ZenithSource::Luminance(v) => positive("Lz", v)?,
            ZenithSource::DiffuseIntegral(v) | ZenithSource::DiffuseKittlerDarula(v) => {
                positive("Dv", v)?
            }
            ZenithSource::DiffuseRatio(v) => positive("DvEv", v)?,
            ZenithSource::Turbidity(v) => positive("Tv", v)?,
        }
        positive("solar_constant", solar_constant_klx)?;
        let kd_needed = matches!(
            zenith,
            ZenithSource::DiffuseKittlerDarula(_)
                | ZenithSource::DiffuseRatio(_)
                | ZenithSource::Turbidity(_)
        );
        if kd_needed && sky_type.kittler_darula.is_none() {
            return Err(Error::Conflict {
                model: "cie",
                message: "type 16 has no Kittler-Darula zenith formula: give Lz= or Dv= \
                          (through the integral)"
                    .into(),
            });
        }
        if matches!(zenith, ZenithSource::Turbidity(_))
            && sky_type.kittler_darula.and_then(|k| k.a1_a2).is_none()
        {
            return Err(Error::Conflict {
                model: "cie",
                message: format!(
                    "Tv= (Kittler & Darula eq. 13) needs A1, A2, published only for types 11, 12 \
                     and 13, not type {number}: give Lz=, Dv= or DvEv= instead"
                ),
            });
        }
        Ok(Self {
            sky_type,
            zenith,
            solar_constant_klx,
        })
    }

    /// Reads `type`, one zenith source and the options from a spec.
    pub(crate) fn from_params(p: &mut SpecParams) -> Result<Self, Error> {
        let t = p.required_number("type", &TYPE_RANGE)?;
        if t.fract() != 0.0 {
            return Err(Error::Invalid {
                parameter: "cie:type".into(),
                value: t.to_string(),
                expected: "an integer 1..=16".into(),
            });
        }
        let sources: Vec<&str> = ["Lz", "Dv", "DvEv", "Tv"]
            .into_iter()
            .filter(|k| p.has(k))
            .collect();
        if sources.len() > 1 {
            return Err(Error::Conflict {
                model: "cie",
                message: format!(
                    "{} each set the zenith luminance: give at most one of Lz, Dv, DvEv, Tv",
                    sources.join(" and ")
                ),
            });
        }
        let lz = p.number("Lz", &Range::above(0.0, "cd/m^2"))?;
        let dv = p.number("Dv", &Range::above(0.0, "lx"))?;
        let ratio = p.number("DvEv", &Range::above(0.0, ""))?;
        let tv = p.number("Tv", &Range::above(0.0, ""))?;
        let method = p.choice("zenith", &["integral", "kd"])?;
        let sc = p
            .number("solar_constant", &Range::above(0.0, "klx"))?
            .unwrap_or(solar_constant::CIE85_KLX);
        if method.is_some() && dv.is_none() {
            return Err(Error::Conflict {
                model: "cie",
                message: "zenith= chooses how Dv= becomes a zenith luminance: give Dv= with it"
                    .into(),
            });
        }
        let zenith = match (lz, dv, ratio, tv) {
            (Some(v), ..) => ZenithSource::Luminance(v),
            (_, Some(v), ..) if method == Some("kd") => ZenithSource::DiffuseKittlerDarula(v),
            (_, Some(v), ..) => ZenithSource::DiffuseIntegral(v),
            (_, _, Some(v), _) => ZenithSource::DiffuseRatio(v),
            (_, _, _, Some(v)) => ZenithSource::Turbidity(v),
            _ => ZenithSource::Relative,
        };
        Self::new(t as u8, zenith, sc)
    }

    /// The sky type.
    pub fn sky_type(&self) -> &'static CieType {
        self.sky_type
    }

    /// The zenith luminance source.
    pub fn zenith_source(&self) -> ZenithSource {
        self.zenith
    }

    /// The canonical spec, e.g. `cie:type=12,Dv=20000`.
    pub fn spec(&self) -> String {
        let mut s = format!("cie:type={}", self.sky_type.number);
        match self.zenith {
            ZenithSource::Relative => {}
            ZenithSource::Luminance(v) => s.push_str(&format!(",Lz={}", spec_number(v))),
            ZenithSource::DiffuseIntegral(v) => s.push_str(&format!(",Dv={}", spec_number(v))),
            ZenithSource::DiffuseKittlerDarula(v) => {
                s.push_str(&format!(",Dv={},zenith=kd", spec_number(v)))
            }
            ZenithSource::DiffuseRatio(v) => s.push_str(&format!(",DvEv={}", spec_number(v))),
            ZenithSource::Turbidity(v) => s.push_str(&format!(",Tv={}", spec_number(v))),
        }
        if self.solar_constant_klx != solar_constant::CIE85_KLX {
            s.push_str(&format!(
                ",solar_constant={}",
                spec_number(self.solar_constant_klx)
            ));
        }
        s
    }

    /// The sky for one sun.
    pub fn at(&self, sun: Sun) -> CieSky {
        let perez = self
            .sky_type
            .perez()
            .map(|k| PerezFunction::new(k, PerezForm::Cie2003));
        let norm = perez.map(|f| f.at_zenith(sun.zenith())).unwrap_or(1.0);
        let mut sky = CieSky {
            model: self.clone(),
            sun,
            perez,
            norm,
            zenith_luminance: None,
            relative_integral: None,
        };
        let integral = || sky.relative_illuminance_integral(&Quadrature::default());
        let lz = match self.zenith {
            ZenithSource::Relative => None,
            ZenithSource::Luminance(v) => Some(v),
            ZenithSource::DiffuseIntegral(dv) => {
                let i = integral();
                sky.relative_integral = Some(i);
                Some(dv / i)
            }
            // Eq. 11 gives Ev = 0 for a sun on the horizon: Dv / Ev is undefined there, and so
            // is the zenith luminance (not a number, not a fallback).
            ZenithSource::DiffuseKittlerDarula(_) if kd_sun_on_horizon(sun) => None,
            ZenithSource::DiffuseKittlerDarula(dv) => {
                let ev = self.solar_constant_klx * 1000.0 * sun.altitude().sin();
                self.kd_eq12(sun, dv / ev)
            }
            ZenithSource::DiffuseRatio(r) => self.kd_eq12(sun, r),
            ZenithSource::Turbidity(tv) => self.kd_eq13(sun, tv),
        };
        sky.zenith_luminance = lz;
        sky
    }

    /// Kittler & Darula eq. 12: `Lvz = (Dv/Ev) [B sin^C gs / cos^D gs + E sin gs]` kcd/m^2, in
    /// cd/m^2 (`gs` the solar altitude).
    fn kd_eq12(&self, sun: Sun, ratio: f64) -> Option<f64> {
        let k = self.sky_type.kittler_darula?;
        let (s, c) = sun.altitude().sin_cos();
        Some(ratio * (k.b * s.powf(k.c) / c.powf(k.d) + k.e * s) * 1000.0)
    }

    /// Kittler & Darula eq. 13: `Lvz = (A1 Tv + A2) sin gs + 0.7 (Tv + 1) sin^C gs / cos^D gs
    /// + 0.04 Tv` kcd/m^2, in cd/m^2.
    fn kd_eq13(&self, sun: Sun, tv: f64) -> Option<f64> {
        let k = self.sky_type.kittler_darula?;
        let (a1, a2) = k.a1_a2?;
        let (s, c) = sun.altitude().sin_cos();
        Some(
            ((a1 * tv + a2) * s + 0.7 * (tv + 1.0) * s.powf(k.c) / c.powf(k.d) + 0.04 * tv)
                * 1000.0,
        )
    }

    /// `Lvz / Dv` of eq. 12 with `Ev = solar constant x sin gamma_s`, sr^-1, for a sun: what the
    /// Kittler-Darula fit says the exact integral is.
    pub fn kittler_darula_lz_per_dv(&self, sun: Sun) -> Option<f64> {
        let ev = self.solar_constant_klx * 1000.0 * sun.altitude().sin();
        self.kd_eq12(sun, 1.0 / ev)
    }
}

/// Whether the sun is at (or, by rounding, past) the upper end of the Kittler-Darula range,
/// [`KD_MAX_SUN_ZENITH_DEG`] (excluded).
fn kd_sun_on_horizon(sun: Sun) -> bool {
    sun.zenith().to_degrees() >= KD_MAX_SUN_ZENITH_DEG - 1e-9
}

/// A CIE sky for one sun.
#[derive(Debug, Clone, PartialEq)]
pub struct CieSky {
    model: Cie,
    sun: Sun,
    perez: Option<PerezFunction>,
    norm: f64,
    zenith_luminance: Option<f64>,
    relative_integral: Option<f64>,
}

impl CieSky {
    /// The model.
    pub fn model(&self) -> &Cie {
        &self.model
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        self.sun
    }

    /// The zenith luminance in cd/m^2, if the sky is absolute.
    pub fn zenith_luminance(&self) -> Option<f64> {
        self.zenith_luminance
    }

    /// `L / Lz` from the view zenith angle `Z`, the angle to the sun `chi` and `cos chi`.
    #[inline]
    pub fn relative_angles(&self, zenith: f64, chi: f64, cos_chi: f64) -> f64 {
        match &self.perez {
            Some(f) => f.gradation(zenith.cos()) * f.indicatrix(chi, cos_chi) / self.norm,
            // Type 16, eq. (6): (1 + 2 cos Z) / 3 = (1 + 2 sin(elevation)) / 3.
            None => (1.0 + 2.0 * zenith.cos()) / 3.0,
        }
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        let (chi, cos_chi) = self.sun.gamma_to(dir);
        let rel = self.relative_angles(dir.zenith(), chi, cos_chi);
        SkySample {
            luminance: self.zenith_luminance.map(|l| l * rel),
            relative: rel,
            chromaticity: None,
        }
    }

    /// `int (L/Lz) cos Z d omega` over the hemisphere, sr: the ratio `Dv / Lz`.
    ///
    /// Cached when the sky was built from `Dv`; otherwise computed with `q`.
    pub fn relative_illuminance_integral(&self, q: &Quadrature) -> f64 {
        if let Some(i) = self.relative_integral {
            return i;
        }
        q.cos_weighted_around(&self.sun, |z, g, c| self.relative_angles(z, g, c))
    }

    fn kd_used(&self) -> bool {
        matches!(
            self.model.zenith,
            ZenithSource::DiffuseKittlerDarula(_)
                | ZenithSource::DiffuseRatio(_)
                | ZenithSource::Turbidity(_)
        )
    }

    /// Why this sky's absolute scale (its zenith luminance) is not valid, if it is not: a
    /// Kittler-Darula formula used with the sun on the horizon, outside the stated range
    /// `theta_s <` [`KD_MAX_SUN_ZENITH_DEG`] (Zotti et al. 2007, section 4, after Darula &
    /// Kittler eSim 2002). `None` for a relative-only sky and for a valid scale.
    ///
    /// ```
    /// use skylum::{angles::Sun, models::Model};
    /// let m = Model::parse("cie:type=12,Tv=3").unwrap();
    /// let horizon = m.sky(Sun::from_degrees(90.0, 0.0).unwrap()).unwrap();
    /// let skylum::models::Sky::Cie(s) = &horizon else { unreachable!() };
    /// assert!(s.absolute_scale_problem().unwrap().contains("120 cd/m^2"));
    /// let high = m.sky(Sun::from_degrees(40.0, 0.0).unwrap()).unwrap();
    /// let skylum::models::Sky::Cie(s) = &high else { unreachable!() };
    /// assert!(s.absolute_scale_problem().is_none());
    /// ```
    pub fn absolute_scale_problem(&self) -> Option<String> {
        if !(self.kd_used() && kd_sun_on_horizon(self.sun)) {
            return None;
        }
        let sz = self.sun.zenith().to_degrees();
        let what = match (self.model.zenith, self.zenith_luminance) {
            (ZenithSource::Turbidity(tv), Some(lz)) => format!(
                "eq. 13 keeps only its offset 0.04 Tv kcd/m^2 = {lz} cd/m^2 at Tv = {}, the same \
                 for every sky type",
                spec_number(tv)
            ),
            (ZenithSource::DiffuseKittlerDarula(_), _) => {
                "eq. 11 gives Ev = 0, so Dv/Ev in eq. 12 is undefined: no zenith luminance".into()
            }
            (_, lz) => format!(
                "eq. 12 gives Lz = {} cd/m^2",
                lz.map(spec_number).unwrap_or_else(|| "nothing".into())
            ),
        };
        Some(format!(
            "Kittler-Darula zenith luminance at sun zenith {sz:.3} deg: the formulas are stated \
             for sun zenith angles below {KD_MAX_SUN_ZENITH_DEG} deg (Darula & Kittler, eSim \
             2002, as quoted by Zotti et al. 2007, section 4); with the sun on the horizon {what}. \
             The absolute scale is not valid: use the relative luminance, or give Lz= or Dv= \
             (exact integral)"
        ))
    }

    /// Where this sky leaves the stated domain of its zenith formula, or has a non-positive
    /// zenith luminance.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        let kd_used = self.kd_used();
        let sz = self.sun.zenith().to_degrees();
        if let Some(message) = self.absolute_scale_problem() {
            out.push(Diagnostic {
                kind: DiagnosticKind::FormulaOutsideRange,
                model: "cie",
                message,
                direction: None,
            });
        }
        if kd_used && sz < KD_MIN_SUN_ZENITH_DEG {
            out.push(Diagnostic {
                kind: DiagnosticKind::FormulaOutsideRange,
                model: "cie",
                message: format!(
                    "Kittler-Darula zenith luminance at sun zenith {sz:.3} deg: the formulas are \
                     stated for sun zenith angles from about {KD_MIN_SUN_ZENITH_DEG} deg to 90 deg \
                     (Darula & Kittler, eSim 2002); cos^D of the sun altitude makes them grow \
                     without bound towards a zenith sun"
                ),
                direction: None,
            });
        }
        if let Some(lz) = self.zenith_luminance {
            if !(lz > 0.0 && lz.is_finite()) {
                out.push(Diagnostic {
                    kind: DiagnosticKind::NonPositiveZenithLuminance,
                    model: "cie",
                    message: format!(
                        "zenith luminance Lz = {lz} cd/m^2 at sun zenith {sz:.3} deg from {}",
                        self.model.spec()
                    ),
                    direction: None,
                });
            }
        }
        out
    }
}


impl ModelKind for Cie {
    type Sky = CieSky;
    const INFOS: &'static [ModelInfo] = &[INFO];

    fn from_params(_name: &'static str, p: &mut SpecParams) -> Result<Self, Error> {
        Cie::from_params(p)
    }

    fn name(&self) -> &'static str {
        INFO.name
    }

    fn spec(&self) -> String {
        Cie::spec(self)
    }

    fn at(&self, sun: Sun) -> Result<CieSky, Error> {
        Ok(Cie::at(self, sun))
    }

    /// The type replaced; the zenith luminance `level` (to 6 significant digits, so that the
    /// spec reads back the same) or relative only; the solar constant kept.
    fn fitted(&self, values: &[f64], level: Option<ZenithLevel>) -> Result<Self, Error> {
        let n = values[0];
        if !(1.0..=16.0).contains(&n) || n.fract() != 0.0 {
            return Err(Error::Invalid {
                parameter: "cie:type".into(),
                value: spec_number(n),
                expected: "an integer 1..=16".into(),
            });
        }
        let zenith = match level {
            Some(l) => ZenithSource::Luminance(crate::spec::round_sig(l.luminance, 6)),
            None => ZenithSource::Relative,
        };
        Cie::new(n as u8, zenith, self.solar_constant_klx)
    }
}

impl SkyKind for CieSky {
    /// A function of the view zenith angle and the angle to the sun only.
    fn mirror_symmetric(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        INFO.name
    }

    fn sun(&self) -> Sun {
        CieSky::sun(self)
    }

    #[inline]
    fn sample(&self, dir: &SkyDirection) -> SkySample {
        CieSky::sample(self, dir)
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        CieSky::diagnostics(self)
    }

    fn absolute_scale_problem(&self) -> Option<String> {
        CieSky::absolute_scale_problem(self)
    }

    /// Types 1..15: one Perez channel in the CIE form ([`PerezLuminance`]); type 16: the
    /// overcast sky's function of the zenith angle alone ([`CieOvercast`]).
    fn bulk<'a, V: BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        match self.model().sky_type().perez() {
            Some(k) => {
                let f = PerezFunction::new(k, PerezForm::Cie2003);
                v.perez(PerezLuminance::new(
                    f,
                    f.at_zenith(self.sun().zenith()),
                    self.sun().direction().unit_vector(),
                    self.zenith_luminance().unwrap_or(f64::NAN),
                ))
            }
            None => v.perez(CieOvercast::new(self)),
        }
    }
}

/// CIE type 16, the traditional overcast sky: `(1 + 2 cos Z) / 3`, a function of the row only.
pub(crate) struct CieOvercast {
    sun: [f64; 3],
    zenith_luminance: f64,
}

impl CieOvercast {
    fn new(s: &CieSky) -> Self {
        Self {
            sun: s.sun().direction().unit_vector(),
            zenith_luminance: s.zenith_luminance().unwrap_or(f64::NAN),
        }
    }
}

impl Kernel for CieOvercast {
    type Row = f64;

    fn sun_vector(&self) -> [f64; 3] {
        self.sun
    }

    #[inline(always)]
    fn row(&self, ct: f64) -> f64 {
        (1.0 + 2.0 * ct) / 3.0
    }

    #[inline(always)]
    fn row_fast<M: Madd>(&self, ct: f64) -> f64 {
        self.row(ct)
    }

    #[inline(always)]
    fn eval<M: Madd>(&self, row: &f64, _gamma: f64, _cg: f64) -> BulkSample {
        BulkSample {
            relative: *row,
            luminance: self.zenith_luminance * row,
            x: f64::NAN,
            y: f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests;
