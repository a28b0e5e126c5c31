//! The CIE 2003 skies in the catalogue: parameters with their units, defaults, typed domains and
//! slider ranges, the notes, the source.

use super::*;

const CIE_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "type",
        unit: "",
        default: None,
        valid: "integer 1..=16",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(16.0),
            max_open: false,
            integer: true,
        },
        slider: None,
        required: true,
        description: "ISO 15469:2004 / CIE S 011/E:2003 sky type (see `skylum cie-types`); \
                      16 is the traditional overcast sky of Moon & Spencer, eq. (6)",
    },
    ParamInfo {
        key: "Lz",
        unit: "cd/m^2",
        default: None,
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 100.0,
            max: 50000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "zenith luminance, given directly",
    },
    ParamInfo {
        key: "Dv",
        unit: "lx",
        default: None,
        valid: "> 0",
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
        description: "diffuse horizontal illuminance; Lz = Dv / int (L/Lz) cos Z dw (exact \
                      integral, default) or by Kittler-Darula eq. 12 with zenith=kd",
    },
    ParamInfo {
        key: "zenith",
        unit: "",
        default: Some("integral"),
        valid: "integral | kd (only with Dv)",
        domain: Domain::Choice(&["integral", "kd"]),
        slider: None,
        required: false,
        description: "how Dv becomes Lz: the exact integral of the ISO distribution, or \
                      Kittler & Darula eq. 12 with Ev = solar_constant sin(altitude) (eq. 11)",
    },
    ParamInfo {
        key: "DvEv",
        unit: "",
        default: None,
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.01,
            max: 1.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "ratio Dv/Ev of diffuse to extraterrestrial horizontal illuminance; \
                      Lz by Kittler & Darula eq. 12 (types 1..15)",
    },
    ParamInfo {
        key: "Tv",
        unit: "",
        default: None,
        valid: "> 0; types 11, 12, 13 only",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1.5,
            max: 10.0,
            step: Some(0.05),
            log: false,
        }),
        required: false,
        description: "luminous turbidity; Lz by Kittler & Darula eq. 13 (A1, A2 published for \
                      types 11-13 only)",
    },
    ParamInfo {
        key: "solar_constant",
        unit: "klx",
        default: Some("133.8"),
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 120.0,
            max: 140.0,
            step: Some(0.1),
            log: false,
        }),
        required: false,
        description: "luminous solar constant of eq. 11: 133.8 (CIE 85, used by Kittler & \
                      Darula; default), 133.334 (Darula, Kittler & Gueymard 2005), 127.5 (IES, \
                      Radiance gendaylit)",
    },
];

const CIE_NOTES: &[&str] = &[
    "relative only (luminance empty in eval) unless one of Lz, Dv, DvEv, Tv is given; at most one",
    "Kittler-Darula B, C, D, E per type: types 11-13 quoted from eSim 2002 table 2, B of types 1 \
     and 5 quoted; the other values are NOT SOURCED from a reachable primary table, only \
     cross-checked against the exact integral (within 0-4 %); see `skylum cie-types`",
    "diagnostics: Kittler-Darula formulas at sun zenith below 10 deg (extrapolated) and at 90 deg \
     (outside the stated range theta_s < 90 deg: eq. 13 keeps only 0.04 Tv kcd/m^2, eq. 12 from \
     Dv has Ev = 0; the absolute scale is then not valid, and from Dv with zenith=kd not \
     available); non-positive zenith luminance",
    "horizon: the gradation at Z = 90 deg is its limit 1, as the standard prescribes",
];

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: ModelInfo = ModelInfo {
    name: "cie",
    summary: "the 16 CIE 2003 standard general skies, with absolute zenith luminance \
              from Lz, Dv, or Kittler & Darula",
    source: "ISO 15469:2004 / CIE S 011/E:2003; R. Kittler, S. Darula, eSim 2002 (zenith \
             luminance); Zotti et al. 2007 eqs. (5), (6)",
    colour: false,
    example: "cie:type=12,Dv=20000",
    params: CIE_PARAMS,
    notes: CIE_NOTES,
    spectra: None,
    fit: Some(CIE_FIT),
};

/// The 16 types, each one level; for each the zenith luminance `Lz` by least squares in `ln L`
/// (the relative error's scale `k`, module documentation of [`crate::fit`]).
const CIE_FIT: FitSpace = FitSpace {
    params: &[FitParam {
        key: "type",
        min: 1.0,
        max: 16.0,
        scan: FitScan::Levels(&[
            1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0,
        ]),
        tolerance: 0.0,
        note: "the 16 standard general skies",
    }],
    default_free: 1,
    level: FitLevel::Solved { key: "Lz" },
    search: FitSearch::Scan,
    base: "cie:type=1",
};
