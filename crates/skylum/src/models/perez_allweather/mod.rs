//! Perez, Seals & Michalsky 1993, the all-weather sky luminance distribution.
//!
//! R. Perez, R. Seals, J. Michalsky, *All-weather model for sky luminance distribution —
//! preliminary configuration and validation*, Solar Energy 50(3):235-245 (1993), with the
//! erratum in Solar Energy 51(5):423. The distribution is the Perez function in its original
//! form (Zotti et al. 2007, eq. (4); [`PerezForm::Original`]),
//!
//! `lv(zeta, gamma) = [1 + a exp(b / cos zeta)] [1 + c exp(d gamma) + e cos^2 gamma]`,
//!
//! with `a..e` from a table of eight sky-clearness bins ([`COEFFICIENTS`]), each coefficient
//! `x = x1 + x2 Z + Delta (x3 + x4 Z)` in the solar zenith angle `Z` (radians) and the sky
//! brightness `Delta`, except `c` and `d` of bin 1 (eqs. (7), (8) of the paper as carried by
//! Radiance): `c = exp[(Delta (c1 + c2 Z))^c3] - c4`, `d = -exp[Delta (d1 + d2 Z)] + d3 + Delta d4`.
//!
//! The sky's state comes either as the indices `epsilon` (clearness) and `Delta` (brightness)
//! directly, or from diffuse horizontal and direct normal irradiance (W/m^2) or illuminance (lx)
//! with the day of year ([`Conditions`]):
//!
//! - clearness `epsilon = ((Dh + I) / Dh + 1.041 Z^3) / (1 + 1.041 Z^3)` (Perez et al. 1990,
//!   eq. 1), [`sky_clearness`];
//! - brightness `Delta = Dh m / (I0 E0)` with `I0 = 1367 W/m^2` (Perez et al. 1990, eq. 2),
//!   [`sky_brightness`], the relative air mass `m` of Kasten 1966 ([`air_mass_kasten`]) and the
//!   eccentricity correction `E0` of the day of year ([`eccentricity`]).
//!
//! Absolute luminance is the distribution scaled so that the sky integrates to the diffuse
//! horizontal illuminance `Dv = int L cos zeta d omega` ([`crate::integrate`]). `Dv` is given
//! (`Dv=`, `dhv=`), or comes from `Dh` through the diffuse luminous efficacy of Perez, Ineichen,
//! Seals, Michalsky & Stewart 1990 (*Modeling daylight availability and irradiance components
//! from direct and global irradiance*, Solar Energy 44(5):271-289, eq. 7 and table 4;
//! [`diffuse_efficacy`]), which needs the atmospheric precipitable water `W` from the surface dew
//! point ([`precipitable_water`]).
//!
//! Source of the tables as transcribed here: NREL/Radiance `src/gen/gendaymtx.c` (I. Ashdown's
//! re-implementation of J.-J. Delaunay's `gendaylit.c`; `PerezCoeff`, `SkyClearCat`,
//! `DiffuseLumEff`, `DirectLumEff`) and `src/gen/gendaylit.c`, which hold identical tables
//! (`references/models.md` section 4).
//!
//! Radiance changes the model in ways the paper does not ([`Clamps::Radiance`], off by
//! default): it raises `Delta` to 0.2 for `1.065 < epsilon < 2.8` (gendaylit
//! `calc_rel_lum_perez`, gendaymtx `CalcPerezParam`) and keeps `Delta >= 0.01` (gendaylit's lower
//! limit, `skybriginf`). skylum applies them only when asked and reports each change as a
//! diagnostic.

mod info;

pub use info::INFO;

use crate::angles::{SkyDirection, Sun};
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::integrate::Quadrature;
use crate::kernel::perez::PerezLuminance;
use crate::kernel::BulkVisitor;
use crate::models::{
    Domain, FitLevel, FitParam, FitScan, FitSearch, FitSpace, ModelInfo, ModelKind, ParamInfo,
    SkyKind, Slider, ZenithLevel,
};
use crate::perez::{PerezCoefficients, PerezForm, PerezFunction};
use crate::sample::SkySample;
use crate::spec::SpecParams;

mod indices;

pub use indices::*;

const NAME: &str = "perez";

/// Lower bounds of the sky-clearness bins 2..8 (bin 1 starts at `epsilon = 1`, bin 8 is open
/// above): Perez et al. 1993 table 1; Radiance gendaymtx `SkyClearCat`.
pub const BIN_LOWER_BOUNDS: [f64; 7] = [1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200];

/// The coefficient table of Perez et al. 1993 (table 1, with the 1993 erratum): one row per
/// clearness bin, for each of `a, b, c, d, e` the four values `x1, x2, x3, x4` of
/// `x = x1 + x2 Z + Delta (x3 + x4 Z)` (bin 1's `c` and `d`: see [`coefficients`]).
///
/// Transcribed from NREL/Radiance `src/gen/gendaymtx.c` `PerezCoeff` (identical in
/// `gendaylit.c`, `coeff_perez`); `references/models.md` section 4. (openalea's
/// `sky_luminance.py` prints bin 3's `a2` as -0.2215, a typo.)
#[rustfmt::skip]
pub const COEFFICIENTS: [[[f64; 4]; 5]; 8] = [
    [[1.3525, -0.2576, -0.2690, -1.4366], [-0.7670, 0.0007, 1.2734, -0.1233], [2.8000, 0.6004, 1.2375, 1.0000], [1.8734, 0.6297, 0.9738, 0.2809], [0.0356, -0.1246, -0.5718, 0.9938]],
    [[-1.2219, -0.7730, 1.4148, 1.1016], [-0.2054, 0.0367, -3.9128, 0.9156], [6.9750, 0.1774, 6.4477, -0.1239], [-1.5798, -0.5081, -1.7812, 0.1080], [0.2624, 0.0672, -0.2190, -0.4285]],
    [[-1.1000, -0.2515, 0.8952, 0.0156], [0.2782, -0.1812, -4.5000, 1.1766], [24.7219, -13.0812, -37.7000, 34.8438], [-5.0000, 1.5218, 3.9229, -2.6204], [-0.0156, 0.1597, 0.4199, -0.5562]],
    [[-0.5484, -0.6654, -0.2672, 0.7117], [0.7234, -0.6219, -5.6812, 2.6297], [33.3389, -18.3000, -62.2500, 52.0781], [-3.5000, 0.0016, 1.1477, 0.1062], [0.4659, -0.3296, -0.0876, -0.0329]],
    [[-0.6000, -0.3566, -2.5000, 2.3250], [0.2937, 0.0496, -5.6812, 1.8415], [21.0000, -4.7656, -21.5906, 7.2492], [-3.5000, -0.1554, 1.4062, 0.3988], [0.0032, 0.0766, -0.0656, -0.1294]],
    [[-1.0156, -0.3670, 1.0078, 1.4051], [0.2875, -0.5328, -3.8500, 3.3750], [14.0000, -0.9999, -7.1406, 7.5469], [-3.4000, -0.1078, -1.0750, 1.5702], [-0.0672, 0.4016, 0.3017, -0.4844]],
    [[-1.0000, 0.0211, 0.5025, -0.5119], [-0.3000, 0.1922, 0.7023, -1.6317], [19.0000, -5.0000, 1.2438, -1.9094], [-4.0000, 0.0250, 0.3844, 0.2656], [1.0468, -0.3788, -2.4517, 1.4656]],
    [[-1.0500, 0.0289, 0.4260, 0.3590], [-0.3250, 0.1156, 0.7781, 0.0025], [31.0625, -14.5000, -46.1148, 55.3750], [-7.2312, 0.4050, 13.3500, 0.6234], [1.5000, -0.6426, 1.8564, 0.5636]],
];

/// The default surface dew point temperature, deg C: 11 deg C, Radiance gendaymtx's default,
/// which gives `W = exp(0.07 x 11 - 0.075) = 2.004 cm`, the `W = 2 cm` that gendaylit assumes.
pub const DEFAULT_DEW_POINT_C: f64 = 11.0;

/// Valid dew point temperatures, deg C: what occurs at the earth's surface.
pub const DEW_POINT_RANGE: Range = Range::closed(-90.0, 40.0, "deg C");

/// Valid day of the year.
pub const DOY_RANGE: Range = Range::closed(1.0, 366.0, "");

/// Valid sky clearness.
pub const EPSILON_RANGE: Range = Range::at_least(1.0, "");

/// The clearness and brightness ranges Radiance gendaylit accepts (`skyclearinf..skyclearsup`,
/// `skybriginf..skybrigsup`): outside them skylum computes and reports a diagnostic.
pub const TYPICAL_EPSILON: (f64, f64) = (1.0, 12.01);
/// See [`TYPICAL_EPSILON`].
pub const TYPICAL_DELTA: (f64, f64) = (0.01, 0.6);

/// The sky-clearness bin (1..=8) of `epsilon` (Perez et al. 1993 table 1): bin `k` is
/// `[lower_k, lower_k+1)`, bin 1 starts at 1 and bin 8 (`epsilon >= 6.2`) is open above.
///
/// ```
/// use skylum::models::perez_allweather::clearness_bin;
/// assert_eq!(clearness_bin(1.0), 1);
/// assert_eq!(clearness_bin(1.065), 2);
/// assert_eq!(clearness_bin(3.0), 6);
/// assert_eq!(clearness_bin(20.0), 8);
/// ```
pub fn clearness_bin(epsilon: f64) -> usize {
    1 + BIN_LOWER_BOUNDS.iter().filter(|&&b| epsilon >= b).count()
}

/// The Perez coefficients `a..e` and the bin for a sun zenith angle `Z` (radians), clearness
/// `epsilon` and brightness `Delta`, exactly as the paper defines them (no clamps):
/// `x = x1 + x2 Z + Delta (x3 + x4 Z)`, and in bin 1 `c = exp[(Delta (c1 + c2 Z))^c3] - c4`,
/// `d = -exp[Delta (d1 + d2 Z)] + d3 + Delta d4` (Perez et al. 1993 eqs. (6)-(8); Radiance
/// gendaymtx `CalcPerezParam`).
pub fn coefficients(sun_zenith: f64, epsilon: f64, delta: f64) -> (usize, PerezCoefficients) {
    let bin = clearness_bin(epsilon);
    let t = &COEFFICIENTS[bin - 1];
    let z = sun_zenith;
    let lin = |x: &[f64; 4]| x[0] + x[1] * z + delta * (x[2] + x[3] * z);
    let (c, d) = if bin == 1 {
        let (c, d) = (&t[2], &t[3]);
        (
            (delta * (c[0] + c[1] * z)).powf(c[2]).exp() - c[3],
            -(delta * (d[0] + d[1] * z)).exp() + d[2] + delta * d[3],
        )
    } else {
        (lin(&t[2]), lin(&t[3]))
    };
    (
        bin,
        PerezCoefficients {
            a: lin(&t[0]),
            b: lin(&t[1]),
            c,
            d,
            e: lin(&t[4]),
        },
    )
}

/// What describes the sky's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Conditions {
    /// Clearness `epsilon` and brightness `Delta` given; `Dv` (lx) optional, without it the sky is
    /// relative only.
    Indices {
        /// Sky clearness, `>= 1`.
        epsilon: f64,
        /// Sky brightness, `> 0`.
        delta: f64,
        /// Diffuse horizontal illuminance, lx.
        dv: Option<f64>,
    },
    /// Direct normal and diffuse horizontal irradiance, W/m^2; `Dv` by the diffuse efficacy.
    Irradiance {
        /// Direct normal irradiance.
        dni: f64,
        /// Diffuse horizontal irradiance.
        dhi: f64,
        /// Day of the year, 1..=366.
        day_of_year: u16,
        /// Surface dew point, deg C.
        dew_point_c: f64,
    },
    /// Direct normal and diffuse horizontal illuminance, lx; converted to irradiance by the
    /// inverse of the efficacy models (iterated, as Radiance does) to find `epsilon` and `Delta`.
    Illuminance {
        /// Direct normal illuminance.
        dnv: f64,
        /// Diffuse horizontal illuminance.
        dhv: f64,
        /// Day of the year, 1..=366.
        day_of_year: u16,
        /// Surface dew point, deg C.
        dew_point_c: f64,
    },
}

/// Whether to apply Radiance's changes to the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Clamps {
    /// The model as published (default).
    None,
    /// Radiance's: `Delta >= 0.2` for `1.065 < epsilon < 2.8`, and `Delta >= 0.01`, in the
    /// distribution (not in the efficacy).
    Radiance,
}

/// The Perez all-weather model with validated conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct PerezAllWeather {
    conditions: Conditions,
    clamps: Clamps,
}

fn check(parameter: &str, v: f64, valid: Range) -> Result<(), Error> {
    if valid.contains(v) {
        Ok(())
    } else {
        Err(Error::out_of_range(format!("{NAME}:{parameter}"), v, valid))
    }
}

impl PerezAllWeather {
    /// The model for the given conditions. Refused: `epsilon < 1`, `Delta <= 0`, `Dv <= 0`, a
    /// day outside 1..=366, a dew point outside -90..=40 deg C, negative direct or non-positive
    /// diffuse irradiance (illuminance), and direct or diffuse values above the extraterrestrial
    /// value of the day (1367 W/m^2 x `E0`, or 133.8 klx x `E0`).
    ///
    /// ```
    /// use skylum::models::perez_allweather::{Clamps, Conditions, PerezAllWeather};
    /// let m = PerezAllWeather::new(
    ///     Conditions::Indices { epsilon: 3.0, delta: 0.2, dv: None }, Clamps::None).unwrap();
    /// assert_eq!(m.spec(), "perez:epsilon=3,delta=0.2");
    /// let bad = Conditions::Indices { epsilon: 0.9, delta: 0.2, dv: None };
    /// assert!(PerezAllWeather::new(bad, Clamps::None).is_err());
    /// ```
    pub fn new(conditions: Conditions, clamps: Clamps) -> Result<Self, Error> {
        let doy_ok = |doy: u16| check("doy", f64::from(doy), DOY_RANGE);
        match conditions {
            Conditions::Indices { epsilon, delta, dv } => {
                check("epsilon", epsilon, EPSILON_RANGE)?;
                check("delta", delta, Range::above(0.0, ""))?;
                if let Some(dv) = dv {
                    check("Dv", dv, Range::above(0.0, "lx"))?;
                }
            }
            Conditions::Irradiance {
                dni,
                dhi,
                day_of_year,
                dew_point_c,
            } => {
                doy_ok(day_of_year)?;
                check("Td", dew_point_c, DEW_POINT_RANGE)?;
                let top = extraterrestrial_irradiance(day_of_year);
                check("dni", dni, Range::closed(0.0, top, "W/m^2"))?;
                check("dhi", dhi, Range::above(0.0, "W/m^2"))?;
                check("dhi", dhi, Range::closed(0.0, top, "W/m^2"))?;
            }
            Conditions::Illuminance {
                dnv,
                dhv,
                day_of_year,
                dew_point_c,
            } => {
                doy_ok(day_of_year)?;
                check("Td", dew_point_c, DEW_POINT_RANGE)?;
                let top = extraterrestrial_illuminance(day_of_year);
                check("dnv", dnv, Range::closed(0.0, top, "lx"))?;
                check("dhv", dhv, Range::above(0.0, "lx"))?;
                check("dhv", dhv, Range::closed(0.0, top, "lx"))?;
            }
        }
        Ok(Self { conditions, clamps })
    }

    /// Reads one of the three parameter sets and the options from a spec.
    pub(crate) fn from_params(p: &mut SpecParams) -> Result<Self, Error> {
        let sets: [(&str, &[&str]); 3] = [
            ("sky indices", &["epsilon", "delta", "Dv"]),
            ("irradiances in W/m^2", &["dni", "dhi"]),
            ("illuminances in lx", &["dnv", "dhv"]),
        ];
        let given: Vec<(&str, Vec<&str>)> = sets
            .iter()
            .map(|(n, keys)| (*n, keys.iter().copied().filter(|k| p.has(k)).collect()))
            .filter(|(_, keys): &(&str, Vec<&str>)| !keys.is_empty())
            .collect();
        if given.len() > 1 {
            let what: Vec<String> = given
                .iter()
                .map(|(n, keys)| format!("{} ({n})", keys.join(", ")))
                .collect();
            return Err(Error::Conflict {
                model: NAME,
                message: format!(
                    "{} describe the sky twice: give one set, epsilon= and delta= [Dv=], or \
                     dni=, dhi= and doy= [Td=], or dnv=, dhv= and doy= [Td=]",
                    what.join(" and ")
                ),
            });
        }
        let positive = |unit| Range::above(0.0, unit);
        let clamps = match p.choice("clamps", &["none", "radiance"])? {
            Some("radiance") => Clamps::Radiance,
            _ => Clamps::None,
        };
        let set = given.first().map(|(n, _)| *n);
        let conditions = match set {
            None => {
                return Err(Error::MissingParameter {
                    model: NAME,
                    key: "epsilon",
                    help: "give epsilon= (>= 1) and delta= (> 0), optionally Dv= in lx; or \
                           dni=, dhi= (W/m^2) and doy=; or dnv=, dhv= (lx) and doy="
                        .into(),
                })
            }
            Some("sky indices") => {
                if let Some(k) = ["doy", "Td"].into_iter().find(|k| p.has(k)) {
                    return Err(Error::Conflict {
                        model: NAME,
                        message: format!(
                            "{k}= is used only with irradiances (dni=, dhi=) or illuminances \
                             (dnv=, dhv=), not with epsilon= and delta="
                        ),
                    });
                }
                Conditions::Indices {
                    epsilon: p.required_number("epsilon", &EPSILON_RANGE)?,
                    delta: p.required_number("delta", &positive(""))?,
                    dv: p.number("Dv", &positive("lx"))?,
                }
            }
            Some(kind) => {
                let doy = p.required_number("doy", &Range::finite(""))?;
                if !DOY_RANGE.contains(doy) || doy.fract() != 0.0 {
                    return Err(Error::Invalid {
                        parameter: format!("{NAME}:doy"),
                        value: doy.to_string(),
                        expected: format!("an integer day of the year, {DOY_RANGE}"),
                    });
                }
                let doy = doy as u16;
                let dew_point_c = p
                    .number("Td", &DEW_POINT_RANGE)?
                    .unwrap_or(DEFAULT_DEW_POINT_C);
                // The direct values are bounded by the day's extraterrestrial value; `new` checks
                // the same bound for the diffuse ones.
                let (top_w, top_lx) = (
                    extraterrestrial_irradiance(doy),
                    extraterrestrial_illuminance(doy),
                );
                if kind == "irradiances in W/m^2" {
                    Conditions::Irradiance {
                        dni: p.required_number("dni", &Range::closed(0.0, top_w, "W/m^2"))?,
                        dhi: p.required_number("dhi", &positive("W/m^2"))?,
                        day_of_year: doy,
                        dew_point_c,
                    }
                } else {
                    Conditions::Illuminance {
                        dnv: p.required_number("dnv", &Range::closed(0.0, top_lx, "lx"))?,
                        dhv: p.required_number("dhv", &positive("lx"))?,
                        day_of_year: doy,
                        dew_point_c,
                    }
                }
            }
        };
        Self::new(conditions, clamps)
    }

    /// The conditions.
    pub fn conditions(&self) -> Conditions {
        self.conditions
    }

    /// The clamps option.
    pub fn clamps(&self) -> Clamps {
        self.clamps
    }

    /// The canonical spec, e.g. `perez:dni=600,dhi=150,doy=172`.
    pub fn spec(&self) -> String {
        let mut s = match self.conditions {
            Conditions::Indices { epsilon, delta, dv } => {
                let mut s = format!("{NAME}:epsilon={epsilon},delta={delta}");
                if let Some(dv) = dv {
                    s.push_str(&format!(",Dv={dv}"));
                }
                s
            }
            Conditions::Irradiance {
                dni,
                dhi,
                day_of_year,
                dew_point_c,
            } => with_td(
                format!("{NAME}:dni={dni},dhi={dhi},doy={day_of_year}"),
                dew_point_c,
            ),
            Conditions::Illuminance {
                dnv,
                dhv,
                day_of_year,
                dew_point_c,
            } => with_td(
                format!("{NAME}:dnv={dnv},dhv={dhv},doy={day_of_year}"),
                dew_point_c,
            ),
        };
        if self.clamps == Clamps::Radiance {
            s.push_str(",clamps=radiance");
        }
        s
    }

    /// The sky for one sun: the indices, the coefficients, and the normalisation to `Dv`.
    pub fn at(&self, sun: Sun) -> PerezAllWeatherSky {
        let z = sun.zenith();
        let mut notes = Vec::new();
        let mut note = |kind, message: String| {
            notes.push(Diagnostic {
                kind,
                model: NAME,
                message,
                direction: None,
            })
        };
        // epsilon, Delta and Dv from the conditions.
        let (epsilon, delta, dv) = match self.conditions {
            Conditions::Indices { epsilon, delta, dv } => (epsilon, delta, dv),
            Conditions::Irradiance {
                dni,
                dhi,
                day_of_year,
                dew_point_c,
            } => {
                let eps = sky_clearness(dhi, dni, z);
                let del = sky_brightness(dhi, z, day_of_year);
                let w = precipitable_water(dew_point_c);
                let eff = diffuse_efficacy(clearness_bin(eps), w, z, del);
                if eff <= 0.0 {
                    note(
                        DiagnosticKind::NegativeFactor,
                        format!(
                            "the diffuse luminous efficacy of Perez et al. 1990 (eq. 7) is \
                             {eff:.3} lm/W at epsilon {eps:.4}, Delta {del:.4}: Dv = dhi x \
                             efficacy is not positive"
                        ),
                    );
                }
                (eps, del, Some(dhi * eff))
            }
            Conditions::Illuminance {
                dnv,
                dhv,
                day_of_year,
                dew_point_c,
            } => {
                let w = precipitable_water(dew_point_c);
                let (eps, del, trouble) = indices_from_illuminance(dnv, dhv, z, day_of_year, w);
                if let Some(m) = trouble {
                    note(DiagnosticKind::FormulaOutsideRange, m);
                }
                (eps, del, Some(dhv))
            }
        };
        // Radiance's clamps, when asked for, each reported.
        let mut delta_used = delta;
        if self.clamps == Clamps::Radiance {
            if epsilon > 1.065 && epsilon < 2.8 && delta_used < 0.2 {
                note(
                    DiagnosticKind::OutsideFittedRange,
                    format!(
                        "clamps=radiance: Delta raised from {delta_used:.5} to 0.2 for \
                         1.065 < epsilon = {epsilon:.4} < 2.8 (Radiance gendaylit/gendaymtx; \
                         not part of Perez et al. 1993)"
                    ),
                );
                delta_used = 0.2;
            }
            if delta_used < TYPICAL_DELTA.0 {
                note(
                    DiagnosticKind::OutsideFittedRange,
                    format!(
                        "clamps=radiance: Delta raised from {delta_used:.5} to {} (Radiance \
                         gendaylit's lower limit)",
                        TYPICAL_DELTA.0
                    ),
                );
                delta_used = TYPICAL_DELTA.0;
            }
        }
        let (bin, k) = coefficients(z, epsilon, delta_used);
        let perez = PerezFunction::new(k, PerezForm::Original);
        let norm = perez.at_zenith(z);
        let mut sky = PerezAllWeatherSky {
            model: self.clone(),
            sun,
            epsilon,
            delta,
            delta_used,
            bin,
            perez,
            norm,
            dv,
            zenith_luminance: None,
            relative_integral: None,
            notes,
        };
        if let Some(dv) = dv {
            let i = sky.relative_illuminance_integral(&Quadrature::default());
            sky.relative_integral = Some(i);
            sky.zenith_luminance = Some(dv / i);
        }
        sky
    }
}

fn with_td(mut s: String, td: f64) -> String {
    if td != DEFAULT_DEW_POINT_C {
        s.push_str(&format!(",Td={td}"));
    }
    s
}

/// Clearness and brightness from direct normal and diffuse horizontal illuminance (lx), by the
/// fixed-point iteration Radiance uses (gendaylit `illu_to_irra_index`, gendaymtx
/// `CalcSkyParamFromIllum`): start from irradiances = illuminances / [`START_EFFICACY_LM_W`], then
/// repeat `Dh = Dv / diffuse efficacy`, `I = Nv / direct efficacy` with the bin and `Delta` of the
/// previous step, until both change by less than 1e-9 relative (Radiance stops at 10 W/m^2 or 5
/// steps; skylum iterates up to 50 steps). Returns `(epsilon, Delta, trouble)`, where `trouble`
/// says why the iteration did not converge (a non-positive efficacy, or a cycle between bins).
fn indices_from_illuminance(
    dnv: f64,
    dhv: f64,
    z: f64,
    doy: u16,
    w: f64,
) -> (f64, f64, Option<String>) {
    let mut dh = dhv / START_EFFICACY_LM_W;
    let mut i = dnv / START_EFFICACY_LM_W;
    for _ in 0..50 {
        let eps = sky_clearness(dh, i, z);
        let del = sky_brightness(dh, z, doy);
        let bin = clearness_bin(eps);
        let (ed, eb) = (
            diffuse_efficacy(bin, w, z, del),
            direct_efficacy(bin, w, z, del),
        );
        if ed <= 0.0 || (dnv > 0.0 && eb <= 0.0) {
            return (
                eps,
                del,
                Some(format!(
                    "illuminance to irradiance: the luminous efficacy of Perez et al. 1990 is not \
                     positive (diffuse {ed:.3}, direct {eb:.3} lm/W in bin {bin}); epsilon \
                     {eps:.4} and Delta {del:.4} are from the last step that had one"
                )),
            );
        }
        let (ndh, ni) = (dhv / ed, if dnv > 0.0 { dnv / eb } else { 0.0 });
        let done = (ndh - dh).abs() <= 1e-9 * ndh && (ni - i).abs() <= 1e-9 * ni.max(1e-300);
        dh = ndh;
        i = ni;
        if done {
            return (sky_clearness(dh, i, z), sky_brightness(dh, z, doy), None);
        }
    }
    let (eps, del) = (sky_clearness(dh, i, z), sky_brightness(dh, z, doy));
    (
        eps,
        del,
        Some(format!(
            "illuminance to irradiance did not converge in 50 steps (it alternates between \
             clearness bins near epsilon {eps:.4}): epsilon and Delta are from the last step"
        )),
    )
}

/// The all-weather sky for one sun.
#[derive(Debug, Clone, PartialEq)]
pub struct PerezAllWeatherSky {
    model: PerezAllWeather,
    sun: Sun,
    epsilon: f64,
    delta: f64,
    delta_used: f64,
    bin: usize,
    perez: PerezFunction,
    norm: f64,
    dv: Option<f64>,
    zenith_luminance: Option<f64>,
    relative_integral: Option<f64>,
    notes: Vec<Diagnostic>,
}

impl PerezAllWeatherSky {
    /// The model.
    pub fn model(&self) -> &PerezAllWeather {
        &self.model
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        self.sun
    }

    /// Sky clearness `epsilon` (given, or computed for this sun).
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Sky brightness `Delta` (given, or computed for this sun), before any clamp.
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// `Delta` as used in the coefficients (after Radiance's clamps, if asked for).
    pub fn delta_used(&self) -> f64 {
        self.delta_used
    }

    /// The clearness bin, 1..=8.
    pub fn bin(&self) -> usize {
        self.bin
    }

    /// The Perez coefficients `a..e` of this sky.
    pub fn coefficients(&self) -> PerezCoefficients {
        self.perez.coefficients
    }

    /// The Perez function of this sky (eq. (4), the original form), for the bulk path.
    pub(crate) fn perez_function(&self) -> &PerezFunction {
        &self.perez
    }

    /// `F(0, theta_s)`, the denominator of [`PerezAllWeatherSky::relative_angles`].
    pub(crate) fn norm(&self) -> f64 {
        self.norm
    }

    /// Diffuse horizontal illuminance the sky is normalised to, lx, if absolute.
    pub fn diffuse_illuminance(&self) -> Option<f64> {
        self.dv
    }

    /// The sun's direct normal illuminance, lx, that the sky's inputs give: `dnv` as given, or
    /// `dni` times the direct luminous efficacy of Perez et al. 1990 (eq. 8, table 4; a negative
    /// efficacy, an overcast bin with a low sun, taken as 0 as Radiance's gendaymtx does).
    /// `None` for a sky given by its indices (epsilon, Delta) alone.
    pub fn direct_normal_illuminance(&self) -> Option<f64> {
        match self.model.conditions() {
            Conditions::Irradiance {
                dni, dew_point_c, ..
            } => {
                let w = precipitable_water(dew_point_c);
                let eff = direct_efficacy(self.bin, w, self.sun.zenith(), self.delta);
                Some(dni * eff.max(0.0))
            }
            Conditions::Illuminance { dnv, .. } => Some(dnv),
            Conditions::Indices { .. } => None,
        }
    }

    /// Zenith luminance, cd/m^2, if absolute: `Dv / int (lv / lv_zenith) cos zeta d omega`.
    pub fn zenith_luminance(&self) -> Option<f64> {
        self.zenith_luminance
    }

    /// `lv / lv_zenith` from the view zenith angle, the angle to the sun and its cosine.
    #[inline]
    pub fn relative_angles(&self, zeta: f64, gamma: f64, cos_gamma: f64) -> f64 {
        self.perez.gradation(zeta.cos()) * self.perez.indicatrix(gamma, cos_gamma) / self.norm
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        let (gamma, cos_gamma) = self.sun.gamma_to(dir);
        let rel = self.relative_angles(dir.zenith(), gamma, cos_gamma);
        SkySample {
            luminance: self.zenith_luminance.map(|l| l * rel),
            relative: rel,
            chromaticity: None,
        }
    }

    /// `int (lv / lv_zenith) cos zeta d omega` over the hemisphere, sr: `Dv / Lz`. Cached when
    /// the sky is absolute; otherwise computed with `q`.
    pub fn relative_illuminance_integral(&self, q: &Quadrature) -> f64 {
        if let Some(i) = self.relative_integral {
            return i;
        }
        q.cos_weighted_around(&self.sun, |z, g, c| self.relative_angles(z, g, c))
    }

    /// Where this sky leaves the ranges the model is known for, independent of the direction.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut out = self.notes.clone();
        let mut push = |kind, message: String| {
            out.push(Diagnostic {
                kind,
                model: NAME,
                message,
                direction: None,
            })
        };
        let (eps, del) = (self.epsilon, self.delta);
        if eps > TYPICAL_EPSILON.1 {
            push(
                DiagnosticKind::OutsideFittedRange,
                format!(
                    "sky clearness epsilon = {eps:.4} is above {}, the largest Radiance gendaylit \
                     accepts; bin 8 (epsilon >= 6.2) is extrapolated",
                    TYPICAL_EPSILON.1
                ),
            );
        }
        if !(TYPICAL_DELTA.0..=TYPICAL_DELTA.1).contains(&del) {
            push(
                DiagnosticKind::OutsideFittedRange,
                format!(
                    "sky brightness Delta = {del:.5} is outside {}..{}, the range Radiance \
                     gendaylit accepts",
                    TYPICAL_DELTA.0, TYPICAL_DELTA.1
                ),
            );
        }
        let PerezCoefficients { a, b, .. } = self.perez.coefficients;
        if b > 0.0 {
            push(
                DiagnosticKind::NonFinite,
                format!(
                    "gradation b = {b:.5} > 0 (bin {}, epsilon {eps:.4}, Delta {:.4}): \
                     1 + a e^(b/cos zeta) with a = {a:.5} diverges towards the horizon{}",
                    self.bin,
                    self.delta_used,
                    if self.dv.is_some() {
                        ", so the hemispherical integral diverges and the normalisation to Dv \
                         depends on the quadrature"
                    } else {
                        ""
                    }
                ),
            );
        }
        if self.norm <= 0.0 || !self.norm.is_finite() {
            push(
                DiagnosticKind::NegativeFactor,
                format!(
                    "the Perez function at the zenith lv(0, Z) = {:.5} is not positive: relative \
                     luminance is a ratio of negative numbers",
                    self.norm
                ),
            );
        }
        if let Some(lz) = self.zenith_luminance {
            if !(lz > 0.0 && lz.is_finite()) {
                push(
                    DiagnosticKind::NonPositiveZenithLuminance,
                    format!(
                        "zenith luminance {lz} cd/m^2 from Dv = {:.3} lx at sun zenith {:.3} deg",
                        self.dv.unwrap_or(f64::NAN),
                        self.sun.zenith().to_degrees()
                    ),
                );
            }
        }
        out
    }
}


impl ModelKind for PerezAllWeather {
    type Sky = PerezAllWeatherSky;
    const INFOS: &'static [ModelInfo] = &[INFO];

    fn from_params(_name: &'static str, p: &mut SpecParams) -> Result<Self, Error> {
        PerezAllWeather::from_params(p)
    }

    fn name(&self) -> &'static str {
        NAME
    }

    fn spec(&self) -> String {
        PerezAllWeather::spec(self)
    }

    fn at(&self, sun: Sun) -> Result<PerezAllWeatherSky, Error> {
        Ok(PerezAllWeather::at(self, sun))
    }

    /// The sky indices `epsilon`, `Delta` (whatever conditions the base had); the clamps kept;
    /// with a level, `Dv` = the zenith luminance times the distribution's integral
    /// `int (L / Lz) cos zeta d omega` at the level's sun, to 6 significant digits.
    fn fitted(&self, values: &[f64], level: Option<ZenithLevel>) -> Result<Self, Error> {
        let (epsilon, delta) = (values[0], values[1]);
        let relative = PerezAllWeather::new(
            Conditions::Indices {
                epsilon,
                delta,
                dv: None,
            },
            self.clamps,
        )?;
        let Some(l) = level else {
            return Ok(relative);
        };
        let integral = relative
            .at(l.sun)
            .relative_illuminance_integral(&Quadrature::default());
        let dv = crate::spec::round_sig(l.luminance * integral, 6);
        PerezAllWeather::new(
            Conditions::Indices {
                epsilon,
                delta,
                dv: Some(dv),
            },
            self.clamps,
        )
    }
}

impl SkyKind for PerezAllWeatherSky {
    /// A function of the view zenith angle and the angle to the sun only.
    fn mirror_symmetric(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        NAME
    }

    fn sun(&self) -> Sun {
        PerezAllWeatherSky::sun(self)
    }

    #[inline]
    fn sample(&self, dir: &SkyDirection) -> SkySample {
        PerezAllWeatherSky::sample(self, dir)
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        PerezAllWeatherSky::diagnostics(self)
    }

    /// From the irradiances the spec gives
    /// ([`PerezAllWeatherSky::direct_normal_illuminance`]).
    fn direct_normal_illuminance(&self) -> Option<Result<f64, Error>> {
        PerezAllWeatherSky::direct_normal_illuminance(self).map(Ok)
    }

    /// One Perez channel over the sky's own normalisation
    /// ([`PerezAllWeatherSky::relative_angles`]).
    fn bulk<'a, V: BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        v.perez(PerezLuminance::new(
            *self.perez_function(),
            self.norm(),
            self.sun().direction().unit_vector(),
            self.zenith_luminance().unwrap_or(f64::NAN),
        ))
    }
}

#[cfg(test)]
mod tests;
