//! The Perez all-weather sky in the catalogue: parameters with their units, defaults, typed domains and
//! slider ranges, the notes, the source.

use super::*;

const PEREZ_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "epsilon",
        unit: "",
        default: None,
        valid: ">= 1 (with delta; diagnostics above 12.01)",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1.0,
            max: 12.0,
            step: Some(0.01),
            log: false,
        }),
        required: false,
        description: "sky clearness (Perez et al. 1990 eq. 1); its bin (1.065, 1.23, 1.5, 1.95, \
                      2.8, 4.5, 6.2) selects the coefficient row of Perez et al. 1993 table 1",
    },
    ParamInfo {
        key: "delta",
        unit: "",
        default: None,
        valid: "> 0 (with epsilon; diagnostics outside 0.01..0.6)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.01,
            max: 0.6,
            step: Some(0.005),
            log: false,
        }),
        required: false,
        description: "sky brightness Delta = Dh m / (1367 W/m^2 E0) (Perez et al. 1990 eq. 2)",
    },
    ParamInfo {
        key: "Dv",
        unit: "lx",
        default: None,
        valid: "> 0 (only with epsilon, delta)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1000.0,
            max: 120000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "diffuse horizontal illuminance the sky integrates to; without it the sky \
                      is relative only",
    },
    ParamInfo {
        key: "dni",
        unit: "W/m^2",
        default: None,
        valid: "0..=1367 E0 (with dhi, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.0,
            max: 1100.0,
            step: Some(1.0),
            log: false,
        }),
        required: false,
        description: "direct normal irradiance; epsilon and Delta follow for the sun's zenith \
                      angle, Dv = dhi x the diffuse luminous efficacy of Perez et al. 1990 \
                      (eq. 7, table 4; as in Radiance gendaymtx.c DiffuseLumEff)",
    },
    ParamInfo {
        key: "dhi",
        unit: "W/m^2",
        default: None,
        valid: "> 0, <= 1367 E0 (with dni, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1.0,
            max: 700.0,
            step: Some(1.0),
            log: false,
        }),
        required: false,
        description: "diffuse horizontal irradiance",
    },
    ParamInfo {
        key: "dnv",
        unit: "lx",
        default: None,
        valid: "0..=133800 E0 (with dhv, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.0,
            max: 120000.0,
            step: Some(100.0),
            log: false,
        }),
        required: false,
        description: "direct normal illuminance; converted to irradiance by inverting the Perez \
                      et al. 1990 efficacies (eqs. 7, 8) by iteration, as Radiance does",
    },
    ParamInfo {
        key: "dhv",
        unit: "lx",
        default: None,
        valid: "> 0, <= 133800 E0 (with dnv, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 100.0,
            max: 80000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "diffuse horizontal illuminance (= Dv)",
    },
    ParamInfo {
        key: "doy",
        unit: "",
        default: None,
        valid: "integer 1..=366 (with dni/dhi or dnv/dhv)",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(366.0),
            max_open: false,
            integer: true,
        },
        slider: None,
        required: false,
        description: "day of the year, for the eccentricity correction E0 = 1.00011 + 0.034221 \
                      cos G + ... (Spencer 1971, as in Radiance) of Delta and of the bounds",
    },
    ParamInfo {
        key: "Td",
        unit: "deg C",
        default: Some("11"),
        valid: "-90..=40 (with dni/dhi or dnv/dhv)",
        domain: Domain::Number {
            min: Some(-90.0),
            min_open: false,
            max: Some(40.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: false,
        description: "surface dew point; precipitable water W = exp(0.07 Td - 0.075) cm \
                      (Perez et al. 1990 eq. 3) for the efficacies; 11 deg C (Radiance \
                      gendaymtx's default) gives W = 2.0 cm, gendaylit's fixed value",
    },
    ParamInfo {
        key: "clamps",
        unit: "",
        default: Some("none"),
        valid: "none | radiance",
        domain: Domain::Choice(&["none", "radiance"]),
        slider: None,
        required: false,
        description: "radiance: Radiance's changes, not part of the paper: Delta raised to 0.2 \
                      for 1.065 < epsilon < 2.8 (gendaylit, gendaymtx) and to at least 0.01, in \
                      the distribution only; each change is reported as a diagnostic",
    },
];

const PEREZ_NOTES: &[&str] = &[
    "give one set: epsilon= and delta= [Dv=]; or dni=, dhi=, doy= [Td=]; or dnv=, dhv=, doy= [Td=]",
    "the coefficients jump at the clearness bin bounds: the distribution is discontinuous in \
     epsilon (and so in dni, dhi and the sun's zenith angle when computed from irradiances)",
    "absolute luminance: the distribution scaled so that int L cos zeta d omega = Dv \
     (hemispherical quadrature, not Radiance's 145 Tregenza or Reinhart patches)",
    "diagnostics: epsilon above 12.01 or Delta outside 0.01..0.6 (the ranges Radiance gendaylit \
     accepts), a non-positive efficacy, negative luminance in a direction, and gradation b > 0: \
     1 + a e^(b/cos zeta) then diverges at the horizon (to -inf, as a < 0), so the integral for \
     Dv diverges too. b > 0 happens for small Delta in bins 3-6 (below 0.06-0.13; Radiance's \
     Delta >= 0.2 clamp avoids it in bins 2-5) and in bin 8 for Delta above 0.18 (sun at the \
     horizon) to 0.42 (sun at the zenith); Radiance's sky patches stop short of the horizon and \
     do not see it",
    "not applied even with clamps=radiance: gendaymtx's cap of the sun altitude at 87 deg",
];

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: ModelInfo = ModelInfo {
    name: "perez",
    summary: "Perez, Seals & Michalsky all-weather sky luminance distribution, from sky \
              clearness and brightness, irradiances or illuminances",
    source: "R. Perez, R. Seals, J. Michalsky, All-weather model for sky luminance \
             distribution, Solar Energy 50(3):235-245 (1993), erratum 51(5):423; \
             efficacies: Perez, Ineichen, Seals, Michalsky, Stewart, Solar Energy \
             44(5):271-289 (1990)",
    colour: false,
    example: "perez:dni=600,dhi=150,doy=172",
    params: PEREZ_PARAMS,
    notes: PEREZ_NOTES,
    spectra: None,
    fit: Some(PEREZ_FIT),
};

/// What `fit` varies: the clearness bin and the brightness, with the level `Dv` by least
/// squares. The coefficients depend on `epsilon` only through its bin (Perez et al. 1993
/// table 1; [`coefficients`]), so `epsilon` is discrete: one level per bin, named by the bin's
/// lower bound. `Delta` is searched over 0.01..0.6, the range Radiance gendaylit accepts
/// ([`TYPICAL_DELTA`]), on a log scan (the coefficients are linear in `Delta` but bin 1's `c`,
/// `d` are exponential in it, and the gradation turns invalid at small `Delta` in bins 3-6).
const PEREZ_FIT: FitSpace = FitSpace {
    params: &[
        FitParam {
            key: "epsilon",
            min: 1.0,
            max: 6.2,
            scan: FitScan::Levels(&[1.0, 1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200]),
            tolerance: 0.0,
            note: "sky clearness: one level per bin of Perez et al. 1993 table 1, named by its \
                   lower bound (within a bin the distribution does not depend on epsilon)",
        },
        FitParam {
            key: "delta",
            min: TYPICAL_DELTA.0,
            max: TYPICAL_DELTA.1,
            scan: FitScan::Step {
                step: 0.05,
                log: true,
            },
            tolerance: 1e-4,
            note: "sky brightness over the range Radiance gendaylit accepts",
        },
    ],
    default_free: 2,
    level: FitLevel::Solved { key: "Dv" },
    search: FitSearch::Scan,
    base: "perez:epsilon=1,delta=0.1",
};
