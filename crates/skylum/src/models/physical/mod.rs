//! `physical`: skylum's own physically based, spectral clear sky.
//!
//! The sky computed from the physics of a clear atmosphere: Rayleigh scattering by air
//! (Bodhaine et al. 1999), aerosol with an Angstrom law and a Henyey-Greenstein phase function,
//! ozone absorption (Serdyuchenko/Gorshelev 233 K cross-sections as tabulated by Bruneton 2017),
//! a Lambertian ground, the ASTM G-173 sun, in a spherical shell, with multiple scattering solved
//! to convergence; 48 bands of 10 nm from 360 to 830 nm, luminance and chromaticity through the
//! CIE 1931 colour matching functions (683 lm/W). [`atmosphere`] holds the inputs, [`solver`] the
//! radiative transfer (and why it is done the way it is), [`tables`] the precomputed data.
//!
//! A [`Physical`] model is an atmosphere; [`Physical::at`] gives the sky for one sun. Without
//! precomputed [`tables::Tables`] the multiple scattering is solved for that sun (about a second
//! on two cores); with them ([`Physical::with_tables`], computed once by
//! [`Physical::precompute`] and cached by the command line) it is interpolated between the
//! tables' sun angles. Either way the sky is then held as smooth tables of the single- and
//! multiple-scattering XYZ over the view zenith angle and the azimuth from the sun, with the
//! phase functions of the scattering angle applied exactly per direction, so that it evaluates
//! at bulk speed.
//!
//! ```
//! use skylum::angles::{SkyDirection, Sun};
//! use skylum::models::Model;
//! let sky = Model::parse("physical:aod=0.1,albedo=0.1")?.sky(Sun::from_degrees(45.0, 180.0)?)?;
//! let s = sky.sample(&SkyDirection::from_degrees(45.0, 0.0)?);
//! assert!(s.luminance.unwrap() > 1000.0 && s.luminance.unwrap() < 20000.0);
//! # Ok::<(), skylum::Error>(())
//! ```

// Numerical kernels index several arrays with one loop variable (bands, species, nodes).
#![allow(clippy::needless_range_loop)]

pub mod atmosphere;
mod bulk;
mod info;
pub mod solver;
mod sunlight;
mod table;
pub mod tables;

pub use info::*;
pub use sunlight::{sunlight, Sunlight};

use crate::angles::{SkyDirection, Sun};
use crate::colour::LUMINOUS_EFFICACY;
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::sample::SkySample;
use crate::spec::SpecParams;
use atmosphere::{
    band_cmf, hg_phase, rayleigh_phase, AtmosphereParams, Optics, BAND_WIDTH_NM, N_BANDS,
};
use solver::{GroundField, Resolution};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;
pub(crate) use bulk::PhysicalBulk;
pub(crate) use table::ScatterTable;
use tables::Tables;

const NAME: &str = "physical";

/// Valid aerosol optical depth at 550 nm.
pub const AOD_RANGE: Range = Range::closed(0.0, 5.0, "");
/// Valid Angstrom exponent.
pub const ALPHA_RANGE: Range = Range::closed(-1.0, 4.0, "");
/// Valid single-scattering albedo.
pub const SSA_RANGE: Range = Range::closed(0.0, 1.0, "");
/// Valid Henyey-Greenstein asymmetry.
pub const G_RANGE: Range = Range::closed(0.0, 0.9, "");
/// Valid ozone column, DU.
pub const OZONE_RANGE: Range = Range::closed(0.0, 1000.0, "DU");
/// Valid ground albedo.
pub const ALBEDO_RANGE: Range = Range::closed(0.0, 1.0, "");
/// Valid site altitude, m.
pub const ALTITUDE_RANGE: Range = Range::closed(0.0, 5000.0, "m");
/// Valid aerosol scale height, m.
pub const AEROSOL_HEIGHT_RANGE: Range = Range::closed(100.0, 10000.0, "m");
/// Valid Preetham turbidity for `T=`.
pub const TURBIDITY_RANGE: Range = Range::closed(1.0, 20.0, "");

/// The physical sky's parameters: one atmosphere.
#[derive(Clone)]
pub struct Physical {
    params: AtmosphereParams,
    turbidity: Option<f64>,
    resolution: Resolution,
    tables: Option<Arc<Tables>>,
}

impl std::fmt::Debug for Physical {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Physical")
            .field("spec", &self.spec())
            .field("tables", &self.tables.is_some())
            .finish()
    }
}

impl PartialEq for Physical {
    /// The same atmosphere (tables, being derived, are not compared).
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params
            && self.turbidity == other.turbidity
            && self.resolution == other.resolution
    }
}

/// Formats a number as the shortest text that reads back to it.
fn num(v: f64) -> String {
    format!("{v}")
}

impl Physical {
    /// An atmosphere from its parameters, validated (`aerosol_scale_height` and `altitude` in
    /// m, `ozone` in DU).
    ///
    /// ```
    /// use skylum::models::physical::Physical;
    /// let p = Physical::new(0.1, 1.3, 0.95, 0.7, 300.0, 0.1, 0.0).unwrap();
    /// assert_eq!(p.spec(), "physical:aod=0.1,alpha=1.3,ssa=0.95,g=0.7,ozone=300,albedo=0.1,altitude=0");
    /// assert!(Physical::new(-0.1, 1.3, 0.95, 0.7, 300.0, 0.1, 0.0).is_err());
    /// ```
    pub fn new(
        aod: f64,
        alpha: f64,
        ssa: f64,
        g: f64,
        ozone: f64,
        albedo: f64,
        altitude: f64,
    ) -> Result<Self, Error> {
        let checks = [
            ("aod", aod, AOD_RANGE),
            ("alpha", alpha, ALPHA_RANGE),
            ("ssa", ssa, SSA_RANGE),
            ("g", g, G_RANGE),
            ("ozone", ozone, OZONE_RANGE),
            ("albedo", albedo, ALBEDO_RANGE),
            ("altitude", altitude, ALTITUDE_RANGE),
        ];
        for (k, v, r) in checks {
            if !r.contains(v) {
                return Err(Error::out_of_range(format!("{NAME}:{k}"), v, r));
            }
        }
        Ok(Self {
            params: AtmosphereParams {
                aod,
                alpha,
                ssa,
                g,
                ozone,
                albedo,
                altitude,
                aerosol_scale_height: 1200.0,
                solar_factor: 1.0,
            },
            turbidity: None,
            resolution: Resolution::default(),
            tables: None,
        })
    }

    /// Reads a spec's parameters.
    pub(crate) fn from_params(p: &mut SpecParams) -> Result<Self, Error> {
        let t = p.number("T", &TURBIDITY_RANGE)?;
        let aod = p.number("aod", &AOD_RANGE)?;
        if t.is_some() && aod.is_some() {
            return Err(Error::Conflict {
                model: NAME,
                message: "give aod= or T=, not both".into(),
            });
        }
        let alpha = p.number("alpha", &ALPHA_RANGE)?.unwrap_or(1.3);
        let ssa = p.number("ssa", &SSA_RANGE)?.unwrap_or(0.95);
        let g = p.number("g", &G_RANGE)?.unwrap_or(0.7);
        let ozone = p.number("ozone", &OZONE_RANGE)?.unwrap_or(300.0);
        let albedo = p.number("albedo", &ALBEDO_RANGE)?.unwrap_or(0.1);
        let altitude = p.number("altitude", &ALTITUDE_RANGE)?.unwrap_or(0.0);
        let ha = p
            .number("aerosol_height", &AEROSOL_HEIGHT_RANGE)?
            .unwrap_or(1200.0);
        let mut m = Self::new(aod.unwrap_or(0.1), alpha, ssa, g, ozone, albedo, altitude)?;
        m.params.aerosol_scale_height = ha;
        if let Some(t) = t {
            m = m.with_turbidity(t)?;
        }
        Ok(m)
    }

    /// The same atmosphere with the aerosol optical depth of Preetham's turbidity `T`:
    /// `aod = (T - 1) tau_Rayleigh(550 nm)` (Preetham et al. 1999, section 3: `T = (tau_m +
    /// tau_h) / tau_m`), `tau_Rayleigh` the vertical optical depth of air above the site.
    pub fn with_turbidity(mut self, t: f64) -> Result<Self, Error> {
        if !TURBIDITY_RANGE.contains(t) {
            return Err(Error::out_of_range(format!("{NAME}:T"), t, TURBIDITY_RANGE));
        }
        let o = Optics::new(&AtmosphereParams {
            aod: 0.0,
            ..self.params
        });
        let column = o.vertical_columns(self.params.altitude, atmosphere::TOP_ALTITUDE);
        self.params.aod = (t - 1.0) * o.k[19][0] * column[0];
        self.turbidity = Some(t);
        self.tables = None;
        Ok(self)
    }

    /// The same atmosphere with another aerosol optical depth (for fitting).
    pub fn with_aod(mut self, aod: f64) -> Result<Self, Error> {
        if !AOD_RANGE.contains(aod) {
            return Err(Error::out_of_range(format!("{NAME}:aod"), aod, AOD_RANGE));
        }
        self.params.aod = aod;
        self.turbidity = None;
        self.tables = None;
        Ok(self)
    }

    /// The same atmosphere with one parameter changed (for fitting): `key` is one of `aod`,
    /// `alpha`, `ssa`, `g`, `albedo`, `ozone`, each checked against its valid range.
    pub fn with_param(mut self, key: &str, value: f64) -> Result<Self, Error> {
        let (slot, range) = match key {
            "aod" => return self.with_aod(value),
            "alpha" => (&mut self.params.alpha, ALPHA_RANGE),
            "ssa" => (&mut self.params.ssa, SSA_RANGE),
            "g" => (&mut self.params.g, G_RANGE),
            "albedo" => (&mut self.params.albedo, ALBEDO_RANGE),
            "ozone" => (&mut self.params.ozone, OZONE_RANGE),
            _ => {
                return Err(Error::Invalid {
                    parameter: format!("{NAME} parameter"),
                    value: key.into(),
                    expected: "aod, alpha, ssa, g, albedo or ozone".into(),
                })
            }
        };
        if !range.contains(value) {
            return Err(Error::out_of_range(format!("{NAME}:{key}"), value, range));
        }
        // (A T= atmosphere keeps its T: none of these changes the aod at 550 nm.)
        *slot = value;
        self.tables = None;
        Ok(self)
    }

    /// The value of a parameter named as [`Self::with_param`] takes it.
    pub fn param(&self, key: &str) -> Option<f64> {
        let p = &self.params;
        Some(match key {
            "aod" => p.aod,
            "alpha" => p.alpha,
            "ssa" => p.ssa,
            "g" => p.g,
            "albedo" => p.albedo,
            "ozone" => p.ozone,
            _ => return None,
        })
    }

    /// The same atmosphere solved at another resolution (for convergence studies).
    pub fn with_resolution(mut self, res: Resolution) -> Self {
        self.resolution = res;
        self.tables = None;
        self
    }

    /// The parameters.
    pub fn params(&self) -> &AtmosphereParams {
        &self.params
    }

    /// The solver's resolution.
    pub fn resolution(&self) -> &Resolution {
        &self.resolution
    }

    /// The optical properties per band.
    pub fn optics(&self) -> Optics {
        Optics::new(&self.params)
    }

    /// The canonical spec.
    pub fn spec(&self) -> String {
        let p = &self.params;
        let mut s = match self.turbidity {
            Some(t) => format!("{NAME}:T={}", num(t)),
            None => format!("{NAME}:aod={}", num(p.aod)),
        };
        s += &format!(
            ",alpha={},ssa={},g={},ozone={},albedo={},altitude={}",
            num(p.alpha),
            num(p.ssa),
            num(p.g),
            num(p.ozone),
            num(p.albedo),
            num(p.altitude)
        );
        if p.aerosol_scale_height != 1200.0 {
            s += &format!(",aerosol_height={}", num(p.aerosol_scale_height));
        }
        s
    }

    /// The key of this atmosphere's tables: every parameter (as the full-precision spec), the
    /// aerosol optical depth actually used, the resolution and [`tables::TABLE_VERSION`].
    pub fn table_key(&self) -> String {
        format!(
            "physical-tables v{}; {}; aod={:e}; {:?}",
            tables::TABLE_VERSION,
            self.spec(),
            self.params.aod,
            self.resolution
        )
    }

    /// Precomputes the tables of this atmosphere (every sun angle); `progress(done, total)`.
    pub fn precompute(&self, progress: &mut dyn FnMut(usize, usize)) -> Tables {
        Tables::compute(self.table_key(), &self.optics(), &self.resolution, progress)
    }

    /// This atmosphere with its precomputed tables. Refuses tables of another atmosphere.
    pub fn with_tables(mut self, tables: Arc<Tables>) -> Result<Self, Error> {
        if tables.key() != self.table_key() {
            return Err(Error::Invalid {
                parameter: "physical tables".into(),
                value: tables.key().to_string(),
                expected: format!("the tables of {}", self.table_key()),
            });
        }
        self.tables = Some(tables);
        Ok(self)
    }

    /// Whether tables are attached.
    pub fn has_tables(&self) -> bool {
        self.tables.is_some()
    }

    /// The precomputed tables it carries, if any.
    pub fn tables(&self) -> Option<&Arc<Tables>> {
        self.tables.as_ref()
    }

    /// The sky for one sun. Its multiple scattering is interpolated linearly in the sun's
    /// zenith angle between the nodes of [`Tables::compute`] (5 deg apart), stored as `f32`:
    /// from the tables attached ([`Physical::with_tables`], the on-disk cache), or, without
    /// them, from the two nodes around this sun solved now ([`Tables::bracketing`]). The numbers
    /// are the same bits either way: a cache only makes a sky faster. [`Physical::at_exact`]
    /// solves for the sun itself.
    pub fn at(&self, sun: Sun) -> PhysicalSky {
        let optics = self.optics();
        let ms = match &self.tables {
            Some(t) => t.field_at(sun.zenith()),
            None => Tables::bracketing(self.table_key(), &optics, &self.resolution, sun.zenith())
                .field_at(sun.zenith()),
        };
        PhysicalSky::build(self.clone(), optics, sun, ms)
    }

    /// The sky for one sun with the multiple scattering solved for that very sun (one solve,
    /// not interpolated between the tables' nodes): what a fit uses, whose every candidate is
    /// a new atmosphere, and studies of the interpolation. Its values differ from
    /// [`Physical::at`]'s by the interpolation between nodes 5 deg apart (about 2e-4 relative in
    /// luminance).
    pub fn at_exact(&self, sun: Sun) -> PhysicalSky {
        let optics = self.optics();
        let ms = solver::multiple_scattering(&optics, &self.resolution, sun.zenith().cos());
        PhysicalSky::build(self.clone(), optics, sun, ms)
    }
}

impl PhysicalSky {
    /// A sky of arbitrary optics (for tests and studies, e.g. scaled optical depths): the
    /// multiple scattering solved for this sun at `resolution`. Its `model()` is the default
    /// atmosphere and says nothing about these optics.
    pub fn from_optics(optics: Optics, resolution: Resolution, sun: Sun) -> Self {
        let ms = solver::multiple_scattering(&optics, &resolution, sun.zenith().cos());
        Self::from_field(optics, resolution, sun, ms)
    }

    /// A sky of arbitrary optics with a given multiple-scattering field.
    pub fn from_field(optics: Optics, resolution: Resolution, sun: Sun, ms: GroundField) -> Self {
        let model = Physical::new(0.1, 1.3, 0.95, 0.7, 300.0, 0.1, 0.0)
            .expect("defaults are valid")
            .with_resolution(resolution);
        Self::build(model, optics, sun, ms)
    }
}

/// The physical sky for one sun.
#[derive(Clone)]
pub struct PhysicalSky {
    model: Physical,
    optics: Optics,
    ms: GroundField,
    /// The sky's XYZ tables over the view zenith angle and the azimuth from the sun, and their
    /// evaluation.
    table: ScatterTable,
    cmf: [[f64; 3]; N_BANDS],
}

impl std::fmt::Debug for PhysicalSky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicalSky")
            .field("model", &self.model)
            .field("sun", &self.table.sun)
            .finish()
    }
}

impl PartialEq for PhysicalSky {
    fn eq(&self, other: &Self) -> bool {
        self.model == other.model && self.table.sun == other.table.sun
    }
}


/// Unit vector of a view zenith angle and azimuth from the sun.
fn view_vector(theta: f64, phi: f64) -> [f64; 3] {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    [st * cp, st * sp, ct]
}

impl PhysicalSky {
    fn build(model: Physical, optics: Optics, sun: Sun, ms: GroundField) -> Self {
        let res = model.resolution;
        let (nv, na) = (res.view_zeniths, res.view_azimuths);
        let sun_vec = table::sun_vector(sun.zenith());
        let cmf = band_cmf();
        let columns = atmosphere::ColumnTable::shared(&optics);
        let scale = LUMINOUS_EFFICACY * BAND_WIDTH_NM;
        let cells: Vec<(usize, usize)> =
            (0..nv).flat_map(|v| (0..na).map(move |a| (v, a))).collect();
        let compute = |&(v, a): &(usize, usize)| {
            let th = FRAC_PI_2 * v as f64 / (nv - 1) as f64;
            let ph = PI * a as f64 / (na - 1) as f64;
            let ss = solver::single_scattering(
                &optics,
                Some(&columns),
                view_vector(th, ph),
                sun_vec,
                res.path_steps,
            );
            let (mut air, mut aer, mut multi) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            let cos_m: Vec<f64> = (0..ms.modes).map(|m| (m as f64 * ph).cos()).collect();
            for b in 0..N_BANDS {
                let e0 = optics.solar[b];
                let mut l_ms = 0.0;
                for m in 0..ms.modes {
                    l_ms += ms.at(b, v, m) * cos_m[m];
                }
                for j in 0..3 {
                    let c = cmf[b][j] * scale;
                    air[j] += c * e0 * ss[b][0];
                    aer[j] += c * e0 * ss[b][1];
                    multi[j] += c * l_ms;
                }
            }
            (air, aer, multi)
        };
        #[cfg(feature = "parallel")]
        let vals: Vec<_> = {
            use rayon::prelude::*;
            cells.par_iter().map(compute).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let vals: Vec<_> = cells.iter().map(compute).collect();
        let tab = vals
            .iter()
            .map(|(a, m, u)| [a[0], a[1], a[2], m[0], m[1], m[2], u[0], u[1], u[2]])
            .collect();
        let table = ScatterTable::new(sun, optics.g, nv, na, tab);
        Self {
            model,
            optics,
            ms,
            table,
            cmf,
        }
    }

    /// The model.
    pub fn model(&self) -> &Physical {
        &self.model
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        self.table.sun
    }

    /// Zenith luminance, cd/m^2.
    pub fn zenith_luminance(&self) -> f64 {
        self.table.zenith_luminance
    }

    /// The multiple-scattering field at the ground (per band, view node, Fourier mode).
    pub fn multiple_scattering(&self) -> &GroundField {
        &self.ms
    }

    /// CIE 1931 XYZ in one direction, `Y` in cd/m^2: linear in the tables of the smooth
    /// factors (view zenith angle, azimuth from the sun), the phase functions of the scattering
    /// angle exact.
    #[inline]
    pub fn xyz(&self, dir: &SkyDirection) -> [f64; 3] {
        self.table.xyz(dir)
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        self.table.sample(dir)
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) in each band of [`atmosphere::BANDS`] in one
    /// direction, computed for that direction (single scattering marched along its own ray;
    /// multiple scattering linear between the view zenith nodes).
    pub fn spectral_radiance(&self, dir: &SkyDirection) -> [f64; N_BANDS] {
        let (th, ph, cg) = self.table.angles(dir);
        let res = &self.model.resolution;
        let ss = solver::single_scattering(
            &self.optics,
            None,
            view_vector(th, ph),
            self.table.sun_vec,
            res.path_steps,
        );
        let pr = rayleigh_phase(cg);
        let pa = hg_phase(self.optics.g, cg);
        let (v0, tv) = self.table.zenith_node(th);
        let cos_m: Vec<f64> = (0..self.ms.modes).map(|m| (m as f64 * ph).cos()).collect();
        std::array::from_fn(|b| {
            let mut l_ms = 0.0;
            for m in 0..self.ms.modes {
                let lm = (1.0 - tv) * self.ms.at(b, v0, m) + tv * self.ms.at(b, v0 + 1, m);
                l_ms += lm * cos_m[m];
            }
            self.optics.solar[b] * (pr * ss[b][0] + pa * ss[b][1]) + l_ms
        })
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) at wavelengths `nms` (nm, each within
    /// [`SPECTRA`]'s range: check them with [`crate::models::Spectra::check`]) in one direction:
    /// [`Self::spectral_radiance`]'s bands interpolated linearly between their centres.
    pub fn spectral_radiance_at(&self, dir: &SkyDirection, nms: &[f64]) -> Vec<f64> {
        let l = self.spectral_radiance(dir);
        nms.iter()
            .map(|&nm| atmosphere::at_wavelength(&l, nm))
            .collect()
    }

    /// XYZ of a spectrum of [`PhysicalSky::spectral_radiance`].
    pub fn spectrum_xyz(&self, l: &[f64; N_BANDS]) -> [f64; 3] {
        band_xyz(&self.cmf, l)
    }

    /// Direct normal spectral irradiance of the sun at the ground, W m^-2 nm^-1 per band
    /// (`E0 T` along the sun's spherical path; zero below the horizon).
    pub fn direct_normal(&self) -> [f64; N_BANDS] {
        direct_beam(&self.optics, self.table.sun_vec[2])
    }

    /// The solar disc seen from the ground, for envmaps: the direct normal irradiance
    /// ([`Self::direct_normal`]) spread evenly over a disc of radius
    /// [`crate::sunlight::SOLAR_RADIUS`], `L = E_n / (2 pi (1 - cos r))` per band (a uniform
    /// disc, without limb darkening, as Preetham's and Hosek-Wilkie's suns). Its XYZ comes from
    /// the same band colour-matching weights as the sky's, so the disc's normal illuminance is
    /// the direct normal illuminance of [`sunlight`].
    ///
    /// ```
    /// use skylum::angles::Sun;
    /// use skylum::models::{Model, Sky};
    /// let Sky::Physical(sky) = Model::parse("physical:aod=0.1")?.sky(Sun::from_degrees(30.0, 180.0)?)? else {
    ///     unreachable!()
    /// };
    /// let disc = sky.sun_disc()?;
    /// let ev = disc.normal_illuminance(); // lx, about 100 klx for a clear sky
    /// assert!(ev > 80_000.0 && ev < 125_000.0, "{ev}");
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn sun_disc(&self) -> Result<crate::sunlight::SunDisc, Error> {
        beam_disc(
            self.table.sun,
            &self.direct_normal(),
            "the physical sky's direct beam through its own atmosphere",
        )
    }

    /// Findings independent of the direction.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        let p = &self.model.params;
        if p.aod > 1.0 {
            out.push(Diagnostic {
                kind: DiagnosticKind::Haze,
                model: NAME,
                message: format!(
                    "aod = {} above 1: a hazy sky, beyond what a clear-sky aerosol profile \
                     describes",
                    p.aod
                ),
                direction: None,
            });
        }
        if self.table.sun.zenith().to_degrees() > 85.0 {
            out.push(Diagnostic {
                kind: DiagnosticKind::SunNearHorizon,
                model: NAME,
                message: format!(
                    "sun zenith {:.2} deg: within 5 deg of the horizon the pseudo-spherical \
                     multiple-scattering field is least accurate",
                    self.table.sun.zenith().to_degrees()
                ),
                direction: None,
            });
        }
        if !self.ms.converged {
            out.push(Diagnostic {
                kind: DiagnosticKind::NonFinite,
                model: NAME,
                message: format!(
                    "successive orders did not converge within {} orders",
                    self.model.resolution.max_orders
                ),
                direction: None,
            });
        }
        out
    }
}

/// XYZ of a spectrum in the bands, `Y` in cd/m^2 for radiance: `683 lm/W x 10 nm x sum cmf_b
/// L_b` with the bands' colour-matching weights `cmf` ([`atmosphere::band_cmf`]).
pub(crate) fn band_xyz(cmf: &[[f64; 3]; N_BANDS], l: &[f64; N_BANDS]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for b in 0..N_BANDS {
        for j in 0..3 {
            out[j] += LUMINOUS_EFFICACY * BAND_WIDTH_NM * cmf[b][j] * l[b];
        }
    }
    out
}

/// The direct normal spectral irradiance at the ground of `optics` for a sun at zenith-angle
/// cosine `mu_s`, W m^-2 nm^-1 per band: `E0 exp(-tau)` along the sun's spherical path (Beer's
/// law), zero when the path meets the ground.
pub(crate) fn direct_beam(optics: &Optics, mu_s: f64) -> [f64; N_BANDS] {
    let c = optics.columns_to_top(optics.ground_altitude, mu_s);
    std::array::from_fn(|b| c.map_or(0.0, |c| optics.solar[b] * (-optics.tau(b, &c)).exp()))
}

/// The solar disc of a direct beam `e` (W m^-2 nm^-1 per band) for envmaps: spread evenly over a
/// disc of radius [`crate::sunlight::SOLAR_RADIUS`], `L = E_n / (2 pi (1 - cos r))` per band,
/// its XYZ from the bands' colour-matching weights; `source` says where the beam comes from.
pub(crate) fn beam_disc(
    sun: Sun,
    e: &[f64; N_BANDS],
    source: &'static str,
) -> Result<crate::sunlight::SunDisc, Error> {
    let radius = crate::sunlight::SOLAR_RADIUS;
    let omega = crate::sunlight::disc_solid_angle(radius);
    let l: [f64; N_BANDS] = std::array::from_fn(|b| e[b] / omega);
    let spectrum =
        crate::colour::Spectrum::new(atmosphere::FIRST_BAND_NM, BAND_WIDTH_NM, l.to_vec())?;
    let xyz = band_xyz(&band_cmf(), &l);
    crate::sunlight::SunDisc::from_model(sun, radius, spectrum, xyz, source)
}

impl super::ModelKind for Physical {
    type Sky = PhysicalSky;
    const INFOS: &'static [super::ModelInfo] = &[INFO];

    fn from_params(_name: &'static str, p: &mut SpecParams) -> Result<Self, Error> {
        Physical::from_params(p)
    }

    fn name(&self) -> &'static str {
        NAME
    }

    fn spec(&self) -> String {
        Physical::spec(self)
    }

    fn at(&self, sun: Sun) -> Result<PhysicalSky, Error> {
        Ok(Physical::at(self, sun))
    }

    /// `aod`, `alpha`, `ssa` and `albedo` ([`FIT`]) set by [`Physical::with_param`]; the rest of
    /// the atmosphere kept.
    fn fitted(
        &self,
        values: &[f64],
        _level: Option<super::ZenithLevel>,
    ) -> Result<Self, Error> {
        let mut m = self.clone();
        for (p, &v) in FIT.params.iter().zip(values) {
            m = m.with_param(p.key, v)?;
        }
        Ok(m)
    }
}

impl super::SkyKind for PhysicalSky {
    fn name(&self) -> &'static str {
        NAME
    }

    fn sun(&self) -> Sun {
        PhysicalSky::sun(self)
    }

    #[inline]
    fn sample(&self, dir: &SkyDirection) -> SkySample {
        PhysicalSky::sample(self, dir)
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        PhysicalSky::diagnostics(self)
    }

    /// Its 48 bands, interpolated linearly between their centres
    /// ([`PhysicalSky::spectral_radiance_at`]).
    fn own_spectral_radiance(&self, dir: &SkyDirection, nms: &[f64]) -> Option<Vec<f64>> {
        Some(self.spectral_radiance_at(dir, nms))
    }

    /// The direct beam through the model's own atmosphere ([`PhysicalSky::sun_disc`]).
    fn own_sun_disc(&self) -> Option<Result<crate::sunlight::SunDisc, Error>> {
        Some(self.sun_disc())
    }

    /// No: the sun must pass through the model's own atmosphere.
    fn sun_takes_turbidity(&self) -> bool {
        false
    }

    fn ground_albedo(&self) -> Option<f64> {
        Some(self.model().params().albedo)
    }

    fn sunlight(&self) -> Option<Sunlight> {
        Some(sunlight(self))
    }

    fn bulk<'a, V: crate::kernel::BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        v.own(bulk::PhysicalBulk(&self.table))
    }
}
