//! `physical-fast` in the catalogue: its parameters with their domain, its spectra, its fit
//! space and notes.

use crate::models::{Domain, FitParam, FitScan, FitSpace, ModelInfo, ParamInfo, Slider};

const fn number(min: f64, max: f64) -> Domain {
    Domain::Number {
        min: Some(min),
        min_open: false,
        max: Some(max),
        max_open: false,
        integer: false,
    }
}

/// The parameters of `skylum models`: the physical sky's, within the domain fitted.
pub const PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "aod",
        unit: "",
        default: Some("0.1"),
        valid: "0..=1 (the domain fitted; physical: takes 0..=5); or T= instead",
        domain: number(0.0, 1.0),
        slider: Some(Slider {
            min: 0.0,
            max: 1.0,
            step: Some(0.005),
            log: false,
        }),
        required: false,
        description: "aerosol optical depth at 550 nm, tau(l) = aod (l / 550 nm)^-alpha \
                      (Angstrom 1929), as physical:",
    },
    ParamInfo {
        key: "T",
        unit: "",
        default: None,
        valid: "1..=11.3 (aod 0..=1); instead of aod",
        domain: number(1.0, 11.3),
        slider: None,
        required: false,
        description: "Preetham's turbidity: aod = (T - 1) tau_Rayleigh(550 nm), as physical:",
    },
    ParamInfo {
        key: "alpha",
        unit: "",
        default: Some("1.3"),
        valid: "0..=2.5",
        domain: number(0.0, 2.5),
        slider: Some(Slider {
            min: 0.0,
            max: 2.5,
            step: Some(0.05),
            log: false,
        }),
        required: false,
        description: "Angstrom exponent of the aerosol optical depth",
    },
    ParamInfo {
        key: "ssa",
        unit: "",
        default: Some("0.95"),
        valid: "0.75..=1",
        domain: number(0.75, 1.0),
        slider: Some(Slider {
            min: 0.75,
            max: 1.0,
            step: Some(0.005),
            log: false,
        }),
        required: false,
        description: "aerosol single-scattering albedo (all wavelengths)",
    },
    ParamInfo {
        key: "ozone",
        unit: "DU",
        default: Some("300"),
        valid: "200..=450",
        domain: number(200.0, 450.0),
        slider: Some(Slider {
            min: 200.0,
            max: 450.0,
            step: Some(5.0),
            log: false,
        }),
        required: false,
        description: "ozone column (the physical sky's cross-sections and profile)",
    },
    ParamInfo {
        key: "albedo",
        unit: "",
        default: Some("0.1"),
        valid: "0..=1",
        domain: number(0.0, 1.0),
        slider: Some(Slider {
            min: 0.0,
            max: 1.0,
            step: Some(0.01),
            log: false,
        }),
        required: false,
        description: "Lambertian ground albedo (all wavelengths), through the albedo law \
                      rho E r / (1 - rho S)",
    },
    ParamInfo {
        key: "g",
        unit: "",
        default: Some("0.7"),
        valid: "0.7 only (physical: takes 0..=0.9)",
        domain: number(0.7, 0.7),
        slider: None,
        required: false,
        description: "aerosol Henyey-Greenstein asymmetry, fixed at the physical sky's default",
    },
    ParamInfo {
        key: "altitude",
        unit: "m",
        default: Some("0"),
        valid: "0 only (physical: takes 0..=5000)",
        domain: number(0.0, 0.0),
        slider: None,
        required: false,
        description: "site altitude, fixed at sea level",
    },
    ParamInfo {
        key: "aerosol_height",
        unit: "m",
        default: Some("1200"),
        valid: "1200 only (physical: takes 100..=10000)",
        domain: number(1200.0, 1200.0),
        slider: None,
        required: false,
        description: "aerosol scale height, fixed at the physical sky's default",
    },
];

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: ModelInfo = ModelInfo {
    name: "physical-fast",
    summary: "the physical sky fitted: its parameters, 48 bands and sun at the analytic skies' \
              speed; domain sun zenith 0-90 deg, aod 0-1, alpha 0-2.5, ssa 0.75-1, ozone \
              200-450 DU, albedo 0-1",
    source: "fitted to skylum's physical sky (`skylum physical sweep --fast`, then `skylum \
             physical fast-data`); see models::physical_fast",
    colour: true,
    example: "physical-fast:aod=0.1,alpha=1.3,ssa=0.95,ozone=300,albedo=0.1",
    params: PARAMS,
    notes: NOTES,
    spectra: Some(crate::models::physical::SPECTRA),
    fit: Some(FIT),
};

/// What `fit` may vary: as the physical sky's ([`crate::models::physical::FIT`]), within the
/// domain, searched as the physical sky's ([`crate::fit::physical::AodSearch`]: aod by scan and
/// golden section, more parameters by coordinate descent), each point a new sky in well under a
/// millisecond instead of a solve.
pub const FIT: FitSpace = FitSpace {
    params: &[
        FitParam {
            key: "aod",
            min: 0.0,
            max: 1.0,
            scan: FitScan::Points(&[0.0, 0.02, 0.05, 0.08, 0.12, 0.17, 0.25, 0.35, 0.5, 0.75, 1.0]),
            tolerance: 1e-3,
            note: "aerosol optical depth at 550 nm",
        },
        FitParam {
            key: "alpha",
            min: 0.0,
            max: 2.5,
            scan: FitScan::Points(&[0.0, 0.5, 1.0, 1.5, 2.0, 2.5]),
            tolerance: 5e-3,
            note: "Angstrom exponent",
        },
        FitParam {
            key: "ssa",
            min: 0.75,
            max: 1.0,
            scan: FitScan::Points(&[0.75, 0.8, 0.85, 0.9, 0.95, 1.0]),
            tolerance: 2e-3,
            note: "aerosol single-scattering albedo",
        },
        FitParam {
            key: "albedo",
            min: 0.0,
            max: 0.5,
            scan: FitScan::Points(&[0.0, 0.05, 0.1, 0.2, 0.35, 0.5]),
            tolerance: 2e-3,
            note: "ground albedo",
        },
    ],
    default_free: 1,
    level: crate::models::FitLevel::Own,
    search: crate::models::FitSearch::Atmosphere,
    base: "physical-fast",
};

/// Notes of `skylum models`.
pub const NOTES: &[&str] = &[
    "fitted to the physical sky: single scattering by air and by aerosol per unit phase function \
     and multiple scattering, per sun node (23, 0..90 deg) a rank-12..16 fit over every \
     atmosphere node (aerosol depth per band, ssa, ozone) and band on the view grid (1 deg x 6 \
     deg), the phase functions exact per direction; the ground through the albedo law",
    "outside the domain a spec is refused, with the domain; physical: computes any atmosphere",
    "the sun's direct beam is the physical sky's own through the same atmosphere (not fitted)",
    "diagnostics: sun within 5 deg of the horizon (where the physical sky it is fitted to is \
     least accurate)",
];
