//! The sky models, one file (or folder) each, behind one interface.
//!
//! A [`Model`] is built from a spec (`NAME[:key=value,...]`, see [`crate::spec`]) with every
//! parameter validated; [`Model::sky`] fixes the sun and does the work that depends only on the
//! sun once, giving a [`Sky`] that is evaluated per direction. [`catalogue`] describes every model
//! with its parameters, units, defaults and valid ranges (what `skylum models` prints).
//!
//! A model's file implements two traits: `ModelKind` (its catalogue entries, spec parsing,
//! canonical spec, and its sky for a sun) and `SkyKind` (evaluation, diagnostics, and the
//! capabilities it has: its own spectra, its own sun, a ground albedo, an absolute-scale check,
//! its bulk kernel). The list in [`models!`](self) below is the one place that names every
//! model: it declares each model's module and makes the [`Model`] and [`Sky`] enums and their
//! dispatch, so that adding a model is its file plus one line there. Dispatch is an `enum`,
//! matched once per call; bulk evaluation ([`crate::field`]) matches once per batch, through
//! `Sky::bulk`, so that the inner loops see one concrete model.

mod info;

pub use info::{
    Domain, FitLevel, FitParam, FitScan, FitSearch, FitSpace, ModelInfo, ParamInfo, Slider, Spectra,
};

use crate::angles::{SkyDirection, Sun};
use crate::colour::{Spectrum, White};
use crate::diagnostics::{check_sample, Diagnostic};
use crate::error::Error;
use crate::kernel::BulkVisitor;
use crate::sample::SkySample;
use crate::spec::{Spec, SpecParams};
use crate::spectrum::{chromaticity_or_white, radiance_from_xy, Band};
use crate::sunlight::SunDisc;
use std::sync::LazyLock;

/// What a model's file implements for its model with validated parameters.
pub(crate) trait ModelKind: Sized {
    /// Its sky for one sun.
    type Sky: SkyKind;
    /// Its catalogue entries: one per name it answers to in specs (Preetham's two Perez forms
    /// are two names of one model).
    const INFOS: &'static [ModelInfo];
    /// The model from a spec's parameters; `name` is one of [`ModelKind::INFOS`]' names.
    fn from_params(name: &'static str, p: &mut SpecParams) -> Result<Self, Error>;
    /// Its name in specs.
    fn name(&self) -> &'static str;
    /// The canonical spec, which [`Model::parse`] reads back to the same model.
    fn spec(&self) -> String;
    /// Its sky for `sun`.
    fn at(&self, sun: Sun) -> Result<Self::Sky, Error>;
    /// This model with the parameters of its [`FitSpace`] (`INFOS`' `fit`) set to `values`
    /// (one per entry of its `params`, in order; the model's other parameters kept), and with
    /// the absolute level `level` where its level is [`FitLevel::Solved`] (`None`: relative
    /// only). Refuses values outside the parameters' valid ranges, naming them.
    fn fitted(&self, values: &[f64], level: Option<ZenithLevel>) -> Result<Self, Error>;
}

/// An absolute level found by a fit ([`FitLevel::Solved`]): the zenith luminance that scales
/// the model's relative distribution at this sun.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZenithLevel {
    /// Zenith luminance, cd/m^2.
    pub luminance: f64,
    /// The sun it holds for.
    pub sun: Sun,
}

/// What a model's file implements for its sky (the sun fixed). The defaults are the answers of
/// a model without the capability.
pub(crate) trait SkyKind: Sync {
    /// The model's name.
    fn name(&self) -> &'static str;
    /// The sun.
    fn sun(&self) -> Sun;
    /// The sky in one direction.
    fn sample(&self, dir: &SkyDirection) -> SkySample;
    /// Findings that do not depend on the view direction.
    fn diagnostics(&self) -> Vec<Diagnostic>;
    /// Why an absolute scale the spec asks for is not valid for this sun, if it is not
    /// ([`Sky::absolute_scale`]).
    fn absolute_scale_problem(&self) -> Option<String> {
        None
    }
    /// The model's own spectral radiance at `nms` (already checked against
    /// [`ModelInfo::spectra`]); `None`: made from the daylight basis of its chromaticity
    /// ([`Sky::spectrum_in_white`]).
    fn own_spectral_radiance(&self, _dir: &SkyDirection, _nms: &[f64]) -> Option<Vec<f64>> {
        None
    }
    /// The sun of the model's own atmosphere ([`Sky::own_sun_disc`]).
    fn own_sun_disc(&self) -> Option<Result<SunDisc, Error>> {
        None
    }
    /// Whether a Preetham sun of another turbidity may be put in this sky
    /// ([`Sky::sun_takes_turbidity`]).
    fn sun_takes_turbidity(&self) -> bool {
        true
    }
    /// The sun's direct normal illuminance, lx ([`Sky::direct_normal_illuminance`]).
    fn direct_normal_illuminance(&self) -> Option<Result<f64, Error>> {
        self.own_sun_disc()
            .map(|d| d.map(|d| d.normal_illuminance()))
    }
    /// The ground albedo the sky was computed with ([`Sky::ground_albedo`]).
    fn ground_albedo(&self) -> Option<f64> {
        None
    }
    /// The sunlight at the ground in the physical sky's bands (direct beam, diffuse and global
    /// horizontal), for models with a spectral sun and sky ([`Sky::sunlight`]).
    fn sunlight(&self) -> Option<physical::Sunlight> {
        None
    }
    /// Whether the sky's values are the same, bit for bit, at azimuths mirrored about the
    /// solar vertical (true of the closed-form skies of the angle to the sun; a map may then
    /// compute one half and mirror it). False unless a model says so.
    fn mirror_symmetric(&self) -> bool {
        false
    }
    /// How the sky is evaluated in bulk: one call of `v`'s methods with the model's kernel
    /// ([`crate::kernel`]); by default its plain `sample` per direction.
    fn bulk<'a, V: BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        v.plain()
    }
}

/// The list of models: each line names a model's module (`models/NAME.rs` or
/// `models/NAME/mod.rs`), its model type and its sky type, with the doc line of its variant.
/// It declares the modules and makes [`Model`], [`Sky`], their dispatch and the [`catalogue`].
macro_rules! models {
    // `$d` is a `$` token, passed in so that the macros made here can have variables of
    // their own.
    ($d:tt $( $(#[cfg($cfg:meta)])? #[doc = $doc:literal] $module:ident :: { $model:ident, $sky:ident } ),* $(,)?) => {
        $( $(#[cfg($cfg)])? pub mod $module; )*

        /// A model with validated parameters.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Model {
            $( $(#[cfg($cfg)])? #[doc = $doc] $model($module::$model), )*
        }

        /// A model with the sun fixed: ready to evaluate in any direction.
        ///
        /// Built once per sun and evaluated millions of times, so its variants are stored
        /// inline (no boxing) even where their sizes differ.
        #[derive(Debug, Clone, PartialEq)]
        #[allow(clippy::large_enum_variant)]
        pub enum Sky {
            $( $(#[cfg($cfg)])? #[doc = $doc] $model($module::$sky), )*
        }

        /// Every model's catalogue entries, in the list's order.
        static CATALOGUE: LazyLock<Vec<ModelInfo>> = LazyLock::new(|| {
            let mut all = Vec::new();
            $( $(#[cfg($cfg)])? all.extend_from_slice(<$module::$model as ModelKind>::INFOS); )*
            all
        });

        /// The model of catalogue entry `name` from a spec's parameters.
        fn from_params(name: &'static str, p: &mut SpecParams) -> Result<Model, Error> {
            $(
                $(#[cfg($cfg)])?
                if <$module::$model as ModelKind>::INFOS.iter().any(|i| i.name == name) {
                    return Ok(Model::$model(<$module::$model as ModelKind>::from_params(name, p)?));
                }
            )*
            unreachable!("catalogue lists '{name}' without a model")
        }

        /// `body` with `x` bound to the model of any variant.
        macro_rules! each_model {
            ($d m:expr, $d x:ident => $d body:expr) => {
                match $d m { $( $(#[cfg($cfg)])? Model::$model($d x) => $d body, )* }
            };
        }

        impl Model {
            /// This model with its fitted parameters set (`ModelKind::fitted`: `values` one
            /// per parameter of its [`FitSpace`], in order; `level` the zenith luminance where
            /// the level is solved).
            ///
            /// ```
            /// use skylum::models::Model;
            /// let m = Model::parse("perez:epsilon=1,delta=0.1,clamps=radiance")?;
            /// let f = m.fitted(&[2.8, 0.2], None)?;
            /// assert_eq!(f.spec(), "perez:epsilon=2.8,delta=0.2,clamps=radiance");
            /// let e = m.fitted(&[0.5, 0.2], None).unwrap_err().to_string();
            /// assert!(e.contains("perez:epsilon"));
            /// # Ok::<(), skylum::Error>(())
            /// ```
            pub fn fitted(&self, values: &[f64], level: Option<ZenithLevel>) -> Result<Model, Error> {
                let space = self.info().fit.ok_or_else(|| Error::Invalid {
                    parameter: "fit model".into(),
                    value: self.name().into(),
                    expected: format!("a model fit can vary ({})", fittable_names().join(", ")),
                })?;
                if values.len() != space.params.len() {
                    return Err(Error::Invalid {
                        parameter: format!("{} fitted values", self.name()),
                        value: values.len().to_string(),
                        expected: format!(
                            "{} ({})",
                            space.params.len(),
                            space.params.iter().map(|p| p.key).collect::<Vec<_>>().join(", ")
                        ),
                    });
                }
                match self {
                    $( $(#[cfg($cfg)])? Model::$model(m) => Ok(Model::$model(ModelKind::fitted(m, values, level)?)), )*
                }
            }

            /// The sky for one sun.
            pub fn sky(&self, sun: Sun) -> Result<Sky, Error> {
                match self {
                    $( $(#[cfg($cfg)])? Model::$model(m) => Ok(Sky::$model(ModelKind::at(m, sun)?)), )*
                }
            }
        }

        /// `body` with `x` bound to the sky of any variant.
        macro_rules! each_sky {
            ($d s:expr, $d x:ident => $d body:expr) => {
                match $d s { $( $(#[cfg($cfg)])? Sky::$model($d x) => $d body, )* }
            };
        }
    };
}

models! {
    $
    /// Preetham et al. 1999, in either Perez form.
    preetham::{Preetham, PreethamSky},
    /// A CIE 2003 standard general sky.
    cie::{Cie, CieSky},
    /// The Perez et al. 1993 all-weather sky.
    perez_allweather::{PerezAllWeather, PerezAllWeatherSky},
    #[cfg(feature = "hosek")]
    /// Hosek & Wilkie 2012.
    hosek::{Hosek, HosekSky},
    /// skylum's physically based sky.
    physical::{Physical, PhysicalSky},
    /// The physical sky fitted: its accuracy at the analytic skies' speed.
    physical_fast::{PhysicalFast, PhysicalFastSky},
}

/// Every model skylum knows: each model's file describes it ([`ModelInfo`]); the list of
/// [`models!`](self) in this file is where a model is added.
pub fn catalogue() -> &'static [ModelInfo] {
    &CATALOGUE
}

/// The catalogue entry of a model built into skylum (a name `Model::name` gives).
fn info_named(name: &str) -> &'static ModelInfo {
    catalogue()
        .iter()
        .find(|m| m.name == name)
        .expect("every model is in the catalogue")
}

/// The names of all models.
pub fn names() -> Vec<&'static str> {
    catalogue().iter().map(|m| m.name).collect()
}

/// The names of the models `fit` can vary (those with a [`ModelInfo::fit`]), in catalogue
/// order.
///
/// ```
/// let names = skylum::models::fittable_names();
/// assert!(names.contains(&"cie") && names.contains(&"perez"));
/// ```
pub fn fittable_names() -> Vec<&'static str> {
    catalogue()
        .iter()
        .filter(|m| m.fit.is_some())
        .map(|m| m.name)
        .collect()
}

impl Model {
    /// Builds a model from a spec such as `preetham:T=2.4` or
    /// `preetham:T=2.4,coefficients=code`.
    ///
    /// ```
    /// use skylum::models::Model;
    /// let m = Model::parse("preetham-cie:T=2.4").unwrap();
    /// assert_eq!(m.spec(), "preetham-cie:T=2.4");
    /// let e = Model::parse("preetham:T=0.5").unwrap_err();
    /// assert!(e.to_string().contains("preetham:T"));
    /// ```
    pub fn parse(text: &str) -> Result<Self, Error> {
        let spec = Spec::parse(text)?;
        #[cfg(not(feature = "hosek"))]
        if spec.name == "hosek" {
            return Err(Error::Invalid {
                parameter: "model".into(),
                value: "hosek".into(),
                expected: "a model built into this skylum: hosek needs the cargo feature \
                           `hosek` of the skylum crate (on by default)"
                    .into(),
            });
        }
        let info = catalogue()
            .iter()
            .find(|m| m.name == spec.name)
            .ok_or_else(|| Error::UnknownModel {
                name: spec.name.clone(),
                known: names(),
            })?;
        let keys: Vec<&'static str> = info.params.iter().map(|p| p.key).collect();
        let mut p = SpecParams::new(info.name, &keys, &spec);
        let model = from_params(info.name, &mut p)?;
        p.finish()?;
        Ok(model)
    }

    /// The model's name in specs.
    pub fn name(&self) -> &'static str {
        each_model!(self, m => ModelKind::name(m))
    }

    /// The canonical spec, which [`Model::parse`] reads back to the same model.
    pub fn spec(&self) -> String {
        each_model!(self, m => ModelKind::spec(m))
    }

    /// The model's description.
    pub fn info(&self) -> &'static ModelInfo {
        info_named(self.name())
    }

    /// The model `fit --model NAME` starts from: the base spec of NAME's [`FitSpace`] (whose
    /// other parameters the fit holds). An error names the fittable models.
    ///
    /// ```
    /// use skylum::models::Model;
    /// assert_eq!(Model::fit_base("cie")?.name(), "cie");
    /// assert!(Model::fit_base("sun").unwrap_err().to_string().contains("perez"));
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn fit_base(name: &str) -> Result<Model, Error> {
        match catalogue()
            .iter()
            .find(|m| m.name == name)
            .and_then(|m| m.fit)
        {
            Some(space) => Model::parse(space.base),
            None => Err(Error::Invalid {
                parameter: "fit model".into(),
                value: name.into(),
                expected: format!("one of {}", fittable_names().join(", ")),
            }),
        }
    }
}

/// What a sky's luminance is on an absolute scale; see [`Sky::absolute_scale`].
#[derive(Debug, Clone, PartialEq)]
pub enum AbsoluteScale {
    /// Absolute, with this zenith luminance in cd/m^2.
    Absolute(f64),
    /// Relative to the zenith luminance only (the spec gives no absolute scale).
    RelativeOnly,
    /// The spec asks for an absolute scale, but for this sun it is not valid.
    Invalid {
        /// What the formula gives at the zenith, if anything (cd/m^2).
        zenith_luminance: Option<f64>,
        /// Why, in words, with the source of the stated range.
        reason: String,
    },
}

impl Sky {
    /// The model's name.
    pub fn name(&self) -> &'static str {
        each_sky!(self, s => SkyKind::name(s))
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        each_sky!(self, s => SkyKind::sun(s))
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        each_sky!(self, s => SkyKind::sample(s, dir))
    }

    /// Findings that do not depend on the view direction (parameters, sun, zenith values).
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        each_sky!(self, s => SkyKind::diagnostics(s))
    }

    /// How this sky is evaluated in bulk: `v`'s loop with the model's kernel (the field's
    /// driver, [`crate::field`]).
    #[inline]
    pub(crate) fn bulk<'a, V: BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        each_sky!(self, s => SkyKind::bulk(s, v))
    }

    /// Why the absolute scale the spec asks for is not valid for this sun (the CIE skies'
    /// Kittler-Darula zenith formula outside its stated range), if it is not.
    fn absolute_scale_problem(&self) -> Option<String> {
        each_sky!(self, s => SkyKind::absolute_scale_problem(s))
    }

    /// The sunlight at the ground (W m^-2 nm^-1 in the physical sky's bands: the direct normal,
    /// diffuse horizontal and global horizontal irradiance), for models with a spectral sun and
    /// sky (the physical sky, [`physical::sunlight`]); `None` for the others.
    pub fn sunlight(&self) -> Option<physical::Sunlight> {
        each_sky!(self, s => SkyKind::sunlight(s))
    }

    /// Whether the sky's values are the same, bit for bit, at azimuths mirrored about the
    /// solar vertical, so that a map may compute one half and mirror it.
    pub fn mirror_symmetric(&self) -> bool {
        each_sky!(self, s => SkyKind::mirror_symmetric(s))
    }

    /// The model's own spectra, where it has them (not through the daylight basis).
    fn own_spectral_radiance(&self, dir: &SkyDirection, nms: &[f64]) -> Option<Vec<f64>> {
        each_sky!(self, s => SkyKind::own_spectral_radiance(s, dir, nms))
    }

    /// The sky at the zenith: `relative` is 1, `luminance` the zenith luminance.
    pub fn zenith(&self) -> SkySample {
        self.sample(&SkyDirection::ZENITH)
    }

    /// The sky in one direction with the findings about that direction.
    pub fn evaluate(&self, dir: &SkyDirection) -> (SkySample, Vec<Diagnostic>) {
        let s = self.sample(dir);
        (s, check_sample(self.name(), dir, &s))
    }

    /// The model's description.
    pub fn info(&self) -> &'static ModelInfo {
        info_named(self.name())
    }

    /// What this sky gives in every direction ([`crate::bulk::Availability`]): the rule by
    /// which bulk output becomes samples ([`crate::bulk::BulkSample::sample_of`]).
    pub fn availability(&self) -> crate::bulk::Availability {
        let z = self.zenith();
        crate::bulk::Availability {
            luminance: z.luminance.is_some(),
            chromaticity: z.chromaticity.is_some(),
        }
    }

    /// Spectral radiance through the daylight basis in one direction (W m^-2 sr^-1 nm^-1), on
    /// the grid of `band`: from the model's chromaticity where it has one (Preetham), else from
    /// the chromaticity of `white` (the CIE and Perez skies give luminance only), scaled to the
    /// direction's luminance ([`radiance_from_xy`]). `None` when the sky has no absolute
    /// luminance. For a model's own spectra use [`Sky::spectral_radiance`].
    pub fn spectrum_in_white(
        &self,
        dir: &SkyDirection,
        white: White,
        band: Band,
    ) -> Option<Spectrum> {
        let s = self.sample(dir);
        let lum = s.luminance?;
        let [x, y] = chromaticity_or_white(&s, white);
        Some(radiance_from_xy(x, y, lum, band))
    }

    /// The sun disc an environment map of this sky draws: a Preetham sun of `turbidity` where
    /// one is given and the sky takes one ([`Sky::sun_takes_turbidity`]), else the sky's own
    /// ([`Sky::own_sun_disc`]). The one rule of `skylum envmap --sun [--sun-turbidity T]` and
    /// Python's `envmap(sun=True[, sun_turbidity=T])`; each front end words the refusal.
    pub fn sun_disc_for(&self, turbidity: Option<f64>) -> Result<SunDisc, SunDiscRefusal> {
        match turbidity {
            Some(_) if !self.sun_takes_turbidity() => Err(SunDiscRefusal::TurbidityNotTaken),
            Some(t) => SunDisc::preetham(self.sun(), t).map_err(SunDiscRefusal::BadTurbidity),
            None => match self.own_sun_disc() {
                Some(disc) => disc.map_err(SunDiscRefusal::OwnSun),
                None => Err(SunDiscRefusal::TurbidityNeeded),
            },
        }
    }

    /// Whether this sky's luminance is absolute (cd/m^2), relative to the zenith only, or asked
    /// for as absolute but not valid for this sun (a zenith formula outside its stated range, or
    /// a zenith luminance that is not a positive finite number). Consumers that label values as
    /// absolute (environment maps in radiance units, absolute comparisons) read this first.
    ///
    /// ```
    /// use skylum::{angles::Sun, models::{AbsoluteScale, Model}};
    /// let sun = Sun::from_degrees(90.0, 0.0).unwrap();
    /// let sky = Model::parse("cie:type=12,Dv=20000,zenith=kd").unwrap().sky(sun).unwrap();
    /// assert!(matches!(sky.absolute_scale(), AbsoluteScale::Invalid { zenith_luminance: None, .. }));
    /// let sky = Model::parse("cie:type=12,Dv=20000").unwrap().sky(sun).unwrap();
    /// assert!(matches!(sky.absolute_scale(), AbsoluteScale::Absolute(_)));
    /// let sky = Model::parse("cie:type=12").unwrap().sky(sun).unwrap();
    /// assert_eq!(sky.absolute_scale(), AbsoluteScale::RelativeOnly);
    /// ```
    pub fn absolute_scale(&self) -> AbsoluteScale {
        let lz = self.zenith().luminance;
        if let Some(reason) = self.absolute_scale_problem() {
            return AbsoluteScale::Invalid {
                zenith_luminance: lz,
                reason,
            };
        }
        match lz {
            None => AbsoluteScale::RelativeOnly,
            Some(l) if l.is_finite() && l > 0.0 => AbsoluteScale::Absolute(l),
            Some(l) => AbsoluteScale::Invalid {
                zenith_luminance: Some(l),
                reason: format!(
                    "the zenith luminance is {} cd/m^2, not a positive finite number",
                    crate::spec::spec_number(l)
                ),
            },
        }
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) at each wavelength of `nms` (nm) in one
    /// direction: the model's own spectra ([`ModelInfo::spectra`]). The physical sky's bands
    /// are interpolated linearly between their centres
    /// ([`physical::PhysicalSky::spectral_radiance_at`]); Preetham's spectrum is the CIE
    /// daylight basis of its chromaticity scaled to its luminance over 300..=830 nm
    /// (Preetham et al. 1999, section 3). This is the one path by which every front end
    /// (`skylum eval --spectral`, `sunlight`, Python's `Sky.spectrum`) gets a sky's spectra.
    ///
    /// An error when the model has no spectra, when a wavelength is outside their range, or
    /// when the sky has no absolute luminance.
    ///
    /// ```
    /// use skylum::{angles::{SkyDirection, Sun}, models::Model};
    /// let sky = Model::parse("preetham:T=3")?.sky(Sun::from_degrees(40.0, 0.0)?)?;
    /// let l = sky.spectral_radiance(&SkyDirection::from_degrees(30.0, 180.0)?, &[450.0, 550.0])?;
    /// assert!(l[0] > l[1] && l[1] > 0.0); // a blue sky
    /// assert!(sky.spectral_radiance(&SkyDirection::ZENITH, &[900.0]).is_err());
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn spectral_radiance(&self, dir: &SkyDirection, nms: &[f64]) -> Result<Vec<f64>, Error> {
        let Some(spectra) = self.info().spectra else {
            return Err(Error::Invalid {
                parameter: "model".into(),
                value: self.name().into(),
                expected: format!("a model with spectra ({})", spectral_model_names()),
            });
        };
        spectra.check(self.name(), nms)?;
        if let Some(own) = self.own_spectral_radiance(dir, nms) {
            return Ok(own);
        }
        let spectrum = self
            .spectrum_in_white(dir, White::D65, Band::Full)
            .ok_or_else(|| Error::Invalid {
                parameter: "model".into(),
                value: self.name().into(),
                expected: "a sky with an absolute luminance".into(),
            })?;
        Ok(nms.iter().map(|&nm| spectrum.at(nm)).collect())
    }

    /// The sun of this sky's own atmosphere, as a disc for environment maps: the physical
    /// sky's direct beam ([`physical::PhysicalSky::sun_disc`]), Preetham's sun attenuated by
    /// the model's turbidity ([`SunDisc::preetham`], Preetham et al. 1999 appendix A.1).
    /// `None` for models without a sun of their own (CIE, Perez, Hosek-Wilkie's RGB data):
    /// give those a turbidity for [`SunDisc::preetham`].
    pub fn own_sun_disc(&self) -> Option<Result<SunDisc, Error>> {
        each_sky!(self, s => SkyKind::own_sun_disc(s))
    }

    /// Whether a sun of another turbidity ([`SunDisc::preetham`]) may be put in this sky:
    /// false where the sun must pass through the model's own atmosphere (the physical sky).
    pub fn sun_takes_turbidity(&self) -> bool {
        each_sky!(self, s => SkyKind::sun_takes_turbidity(s))
    }

    /// The sun's direct normal illuminance (lx) that this sky's inputs give: that of
    /// [`Sky::own_sun_disc`], or for the Perez all-weather sky from its irradiances
    /// ([`perez_allweather::PerezAllWeatherSky::direct_normal_illuminance`]). `None` when the
    /// model does not say.
    pub fn direct_normal_illuminance(&self) -> Option<Result<f64, Error>> {
        each_sky!(self, s => SkyKind::direct_normal_illuminance(s))
    }

    /// The ground albedo the sky was computed with, where the model has one (the physical
    /// sky's `albedo`, Hosek-Wilkie's `albedo`): what a scene's ground under this sky should
    /// reflect.
    pub fn ground_albedo(&self) -> Option<f64> {
        each_sky!(self, s => SkyKind::ground_albedo(s))
    }
}

/// Why [`Sky::sun_disc_for`] gives no sun disc.
#[derive(Debug, Clone, PartialEq)]
pub enum SunDiscRefusal {
    /// A turbidity was given for a sky whose sun passes through its own atmosphere.
    TurbidityNotTaken,
    /// The sky has no sun of its own and no turbidity was given.
    TurbidityNeeded,
    /// The turbidity given is not valid (the error names its range).
    BadTurbidity(Error),
    /// The sky's own sun could not be made.
    OwnSun(Error),
}

/// The names of the models with spectra, for messages.
pub fn spectral_model_names() -> String {
    catalogue()
        .iter()
        .filter(|m| m.spectra.is_some())
        .map(|m| m.name)
        .collect::<Vec<_>>()
        .join(", ")
}
