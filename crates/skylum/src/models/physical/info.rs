//! The physical sky in the catalogue: its parameters with their ranges and typed domains, its
//! spectra and notes.

use super::*;

/// The parameters of `skylum models`.
pub const PARAMS: &[crate::models::ParamInfo] = &[
    crate::models::ParamInfo {
        key: "aod",
        unit: "",
        default: Some("0.1"),
        valid: "0..=5 (diagnostic above 1); or T= instead",
        domain: crate::models::Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(5.0),
            max_open: false,
            integer: false,
        },
        slider: Some(crate::models::Slider {
            min: 0.0,
            max: 2.0,
            step: Some(0.005),
            log: false,
        }),
        required: false,
        description: "aerosol optical depth at 550 nm above the site, tau(l) = aod (l / 550 \
                      nm)^-alpha (Angstrom 1929)",
    },
    crate::models::ParamInfo {
        key: "T",
        unit: "",
        default: None,
        valid: "1..=20; instead of aod",
        domain: crate::models::Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(20.0),
            max_open: false,
            integer: false,
        },
        slider: Some(crate::models::Slider {
            min: 1.0,
            max: 20.0,
            step: Some(0.05),
            log: false,
        }),
        required: false,
        description: "Preetham's turbidity: aod = (T - 1) tau_Rayleigh(550 nm) at the site, so \
                      that Preetham, Hosek-Wilkie and physical compare at the same T",
    },
    crate::models::ParamInfo {
        key: "alpha",
        unit: "",
        default: Some("1.3"),
        valid: "-1..=4",
        domain: crate::models::Domain::Number {
            min: Some(-1.0),
            min_open: false,
            max: Some(4.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: false,
        description: "Angstrom exponent of the aerosol optical depth",
    },
    crate::models::ParamInfo {
        key: "ssa",
        unit: "",
        default: Some("0.95"),
        valid: "0..=1",
        domain: crate::models::Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(1.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: false,
        description: "aerosol single-scattering albedo (all wavelengths)",
    },
    crate::models::ParamInfo {
        key: "g",
        unit: "",
        default: Some("0.7"),
        valid: "0..=0.9",
        domain: crate::models::Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(0.9),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: false,
        description: "asymmetry of the aerosol's Henyey-Greenstein phase function",
    },
    crate::models::ParamInfo {
        key: "ozone",
        unit: "DU",
        default: Some("300"),
        valid: "0..=1000",
        domain: crate::models::Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(1000.0),
            max_open: false,
            integer: false,
        },
        slider: Some(crate::models::Slider {
            min: 0.0,
            max: 600.0,
            step: Some(5.0),
            log: false,
        }),
        required: false,
        description: "ozone column; cross-sections of Serdyuchenko et al. 2014 / Gorshelev et \
                      al. 2014 at 233 K as tabulated in Bruneton 2017's demo; profile 0 below \
                      10 km and above 40 km, peak at 25 km",
    },
    crate::models::ParamInfo {
        key: "albedo",
        unit: "",
        default: Some("0.1"),
        valid: "0..=1",
        domain: crate::models::Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(1.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: false,
        description: "Lambertian ground albedo (all wavelengths)",
    },
    crate::models::ParamInfo {
        key: "altitude",
        unit: "m",
        default: Some("0"),
        valid: "0..=5000",
        domain: crate::models::Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(5000.0),
            max_open: false,
            integer: false,
        },
        slider: Some(crate::models::Slider {
            min: 0.0,
            max: 5000.0,
            step: Some(10.0),
            log: false,
        }),
        required: false,
        description: "site altitude above sea level: the atmosphere below is removed (the \
                      Rayleigh column falls with it, the aerosol column is aod above the site)",
    },
    crate::models::ParamInfo {
        key: "aerosol_height",
        unit: "m",
        default: Some("1200"),
        valid: "100..=10000",
        domain: crate::models::Domain::Number {
            min: Some(100.0),
            min_open: false,
            max: Some(10000.0),
            max_open: false,
            integer: false,
        },
        slider: Some(crate::models::Slider {
            min: 100.0,
            max: 10000.0,
            step: Some(50.0),
            log: false,
        }),
        required: false,
        description: "scale height of the exponential aerosol profile above the site",
    },
];

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: crate::models::ModelInfo = crate::models::ModelInfo {
    name: "physical",
    summary: "skylum's physically based spectral clear sky: Rayleigh, aerosol, ozone, \
              ground, multiple scattering in a spherical shell, 360-830 nm",
    source: "Bodhaine et al. 1999 (Rayleigh); Serdyuchenko et al. 2014 / Gorshelev et \
             al. 2014 via Bruneton 2017 (ozone); ASTM G-173 (sun); successive orders, \
             pseudo-spherical (Dahlback & Stamnes 1991); see models::physical",
    colour: true,
    example: "physical:aod=0.1,alpha=1.3,ssa=0.95,g=0.7,ozone=300,albedo=0.1,altitude=0",
    params: PARAMS,
    notes: NOTES,
    spectra: Some(SPECTRA),
    fit: Some(FIT),
};

/// The coarse scan of the aerosol optical depth: denser at small depths, where clear skies
/// lie and the sky changes fastest with it.
pub const AOD_SCAN: [f64; 12] = [
    0.0, 0.02, 0.05, 0.08, 0.12, 0.17, 0.25, 0.35, 0.5, 0.75, 1.2, 2.0,
];

/// What `fit` may vary: the aerosol optical depth at 550 nm (free by default), and on request
/// the Angstrom exponent, the single-scattering albedo and the ground albedo. The intervals are
/// those of clear skies (AERONET climatology: Angstrom exponent 0..2.5, single-scattering albedo
/// 0.6..1; ground albedo in the visible 0..0.5), narrower than the valid ranges of
/// [`Physical::new`]. Each point solves the atmosphere (about 0.4 s of CPU), so the search is
/// the physical sky's own ([`crate::fit::physical::AodSearch`]); the level is the model's own
/// (the sun's extraterrestrial spectrum).
pub const FIT: crate::models::FitSpace = crate::models::FitSpace {
    params: &[
        crate::models::FitParam {
            key: "aod",
            min: 0.0,
            max: 2.0,
            scan: crate::models::FitScan::Points(&AOD_SCAN),
            tolerance: 1e-3,
            note: "aerosol optical depth at 550 nm",
        },
        crate::models::FitParam {
            key: "alpha",
            min: 0.0,
            max: 2.5,
            scan: crate::models::FitScan::Points(&[0.0, 0.5, 1.0, 1.5, 2.0, 2.5]),
            tolerance: 5e-3,
            note: "Angstrom exponent",
        },
        crate::models::FitParam {
            key: "ssa",
            min: 0.6,
            max: 1.0,
            scan: crate::models::FitScan::Points(&[0.6, 0.7, 0.8, 0.9, 1.0]),
            tolerance: 2e-3,
            note: "aerosol single-scattering albedo",
        },
        crate::models::FitParam {
            key: "albedo",
            min: 0.0,
            max: 0.5,
            scan: crate::models::FitScan::Points(&[0.0, 0.05, 0.1, 0.2, 0.35, 0.5]),
            tolerance: 2e-3,
            note: "ground albedo",
        },
    ],
    default_free: 1,
    level: crate::models::FitLevel::Own,
    search: crate::models::FitSearch::Atmosphere,
    base: "physical",
};

/// The physical sky's spectra: its own bands, [`atmosphere::BANDS`].
pub const SPECTRA: crate::models::Spectra = crate::models::Spectra {
    first_nm: atmosphere::FIRST_BAND_NM,
    last_nm: atmosphere::FIRST_BAND_NM + (N_BANDS - 1) as f64 * BAND_WIDTH_NM,
    source: "the model's own 48 bands of 10 nm (360..830 nm), linear between band centres",
};

/// Notes of `skylum models`.
pub const NOTES: &[&str] = &[
    "Rayleigh: Bodhaine et al. 1999 eq. 29 (360 ppm CO2), exponential air with an 8 km scale \
     height holding Bodhaine's standard column (eq. 30: tau = 0.0971 at 550 nm at sea level), \
     depolarisation 0.0279; sun: ASTM G-173 extraterrestrial, 10 nm band means, 1 AU",
    "spherical shell (ground radius 6360 km + altitude, top 60 km); single scattering exact along \
     spherical paths; multiple scattering by successive orders to convergence (next order < 0.01 \
     % of the total) in the pseudo-spherical approximation, integrated along spherical lines of \
     sight; ground reflection included",
    "360-830 nm in 48 bands of 10 nm; luminance = 683 lm/W int ybar L; chromaticity from XYZ; \
     spectral radiance W m^-2 sr^-1 nm^-1 through `eval --spectral`",
    "without cached tables each sun is solved on its own (about a second); the command line \
     precomputes and caches the tables of an atmosphere where many suns are needed",
    "diagnostics: aod above 1 (a clear-sky model of a hazy sky), sun within 5 deg of the horizon \
     (the pseudo-spherical diffuse field is least accurate there), a solve that did not converge",
];
