//! The sky models, one file each, behind one interface.
//!
//! A [`Model`] is built from a spec (`NAME[:key=value,...]`, see [`crate::spec`]) with every
//! parameter validated; [`Model::sky`] fixes the sun and does the work that depends only on the
//! sun once, giving a [`Sky`] that is evaluated per direction. [`catalogue`] describes every model
//! with its parameters, units, defaults and valid ranges (what `skylum models` prints).
//!
//! Dispatch over models is an `enum`, matched once per call; bulk evaluation
//! ([`crate::field`]) matches once per batch so that inner loops see one concrete model.

pub mod cie;
#[cfg(feature = "hosek")]
pub mod hosek;
pub mod perez_allweather;
pub mod physical;
pub mod preetham;

use crate::angles::{SkyDirection, Sun};
use crate::colour::{Spectrum, White};
use crate::diagnostics::{check_sample, Diagnostic};
use crate::error::Error;
use crate::perez::PerezForm;
use crate::sample::SkySample;
use crate::spec::{Spec, SpecParams};
use crate::spectrum::{chromaticity_or_white, radiance_from_xy, Band};
use crate::sunlight::SunDisc;

/// One parameter of a model, for `skylum models` and for error messages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamInfo {
    /// The key in a spec.
    pub key: &'static str,
    /// The unit (`""` for none).
    pub unit: &'static str,
    /// The default, if the parameter may be left out.
    pub default: Option<&'static str>,
    /// What is valid, in words.
    pub valid: &'static str,
    /// What is valid, typed: what front ends build their forms from (the spec parser holds
    /// the same bounds; a test checks the two agree at every bound).
    pub domain: Domain,
    /// The part of the domain a slider should span, where the domain is open-ended or too wide
    /// for one (`None`: the domain itself).
    pub slider: Option<Slider>,
    /// Whether every spec of the model must give it (no default, no alternative).
    pub required: bool,
    /// What the parameter means, and its source.
    pub description: &'static str,
}

/// The values a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Domain {
    /// A number between `min` and `max` (`None`: unbounded on that side; `*_open`: the bound
    /// itself excluded), an integer where `integer`. Bounds that depend on other parameters
    /// (Perez's `1367 E0` of the day of year) are left unbounded here and said in `valid`.
    Number {
        /// Lower bound.
        min: Option<f64>,
        /// Whether the lower bound is excluded.
        min_open: bool,
        /// Upper bound.
        max: Option<f64>,
        /// Whether the upper bound is excluded.
        max_open: bool,
        /// Whether only integers are valid.
        integer: bool,
    },
    /// One of these words.
    Choice(&'static [&'static str]),
}

impl Domain {
    /// Whether `v` lies in a numeric domain (`false` for a choice).
    ///
    /// ```
    /// use skylum::models::Model;
    /// let t = Model::parse("preetham:T=3")?.info().params[0].domain;
    /// assert!(t.contains(1.0) && !t.contains(0.999));
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn contains(&self, v: f64) -> bool {
        match *self {
            Domain::Number {
                min,
                min_open,
                max,
                max_open,
                integer,
            } => {
                v.is_finite()
                    && min.is_none_or(|m| if min_open { v > m } else { v >= m })
                    && max.is_none_or(|m| if max_open { v < m } else { v <= m })
                    && (!integer || v.fract() == 0.0)
            }
            Domain::Choice(_) => false,
        }
    }
}

/// Where a front end's slider for a parameter runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slider {
    /// Left end.
    pub min: f64,
    /// Right end.
    pub max: f64,
    /// Step (`None`: a front end's choice, about 1/400 of the span).
    pub step: Option<f64>,
    /// Logarithmic.
    pub log: bool,
}

/// A model's description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// The name in specs.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// The paper it comes from.
    pub source: &'static str,
    /// Whether it has colour (chromaticity).
    pub colour: bool,
    /// An example spec.
    pub example: &'static str,
    /// The parameters.
    pub params: &'static [ParamInfo],
    /// Further notes: fitted ranges, diagnostics, where sources disagree.
    pub notes: &'static [&'static str],
    /// The model's spectra, if it has any ([`Sky::spectral_radiance`]).
    pub spectra: Option<Spectra>,
}

/// The spectral radiance a model gives: its wavelength range and how it is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectra {
    /// First wavelength with a value, nm.
    pub first_nm: f64,
    /// Last wavelength with a value, nm.
    pub last_nm: f64,
    /// How the spectra are made, in words.
    pub source: &'static str,
}

impl Spectra {
    /// The first wavelength of `nms` outside `first_nm..=last_nm` (a NaN counts as outside).
    pub fn first_outside(&self, nms: &[f64]) -> Option<f64> {
        nms.iter()
            .copied()
            .find(|&v| !(v >= self.first_nm && v <= self.last_nm))
    }

    /// Checks that every wavelength of `nms` lies in `first_nm..=last_nm`; the error names the
    /// first one outside, the model and its range.
    ///
    /// ```
    /// use skylum::models::Model;
    /// let m = Model::parse("physical")?;
    /// let spectra = m.info().spectra.unwrap();
    /// assert!(spectra.check("physical", &[450.0, 550.0]).is_ok());
    /// assert!(spectra.check("physical", &[300.0]).unwrap_err().to_string().contains("360"));
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn check(&self, model: &str, nms: &[f64]) -> Result<(), Error> {
        match self.first_outside(nms) {
            Some(nm) => Err(Error::Invalid {
                parameter: "wavelength".into(),
                value: format!("{} nm", crate::spec::spec_number(nm)),
                expected: format!(
                    "{}..={} nm, the spectra of model '{model}'",
                    self.first_nm, self.last_nm
                ),
            }),
            None => Ok(()),
        }
    }
}

/// Every model skylum knows: each model's file describes it ([`ModelInfo`]), and this list is
/// where a model is added.
pub fn catalogue() -> &'static [ModelInfo] {
    &[
        preetham::INFO,
        preetham::INFO_CIE,
        cie::INFO,
        perez_allweather::INFO,
        #[cfg(feature = "hosek")]
        hosek::INFO,
        physical::INFO,
    ]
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

/// A model with validated parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Model {
    /// Preetham et al. 1999, in either Perez form.
    Preetham(preetham::Preetham),
    /// A CIE 2003 standard general sky.
    Cie(cie::Cie),
    /// The Perez et al. 1993 all-weather sky.
    PerezAllWeather(perez_allweather::PerezAllWeather),
    /// Hosek & Wilkie 2012.
    #[cfg(feature = "hosek")]
    Hosek(hosek::Hosek),
    /// skylum's physically based sky.
    Physical(physical::Physical),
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
        let model = match info.name {
            "preetham" => Model::Preetham(preetham::Preetham::from_params(
                &mut p,
                PerezForm::Original,
            )?),
            "preetham-cie" => {
                Model::Preetham(preetham::Preetham::from_params(&mut p, PerezForm::Cie2003)?)
            }
            "cie" => Model::Cie(cie::Cie::from_params(&mut p)?),
            "perez" => {
                Model::PerezAllWeather(perez_allweather::PerezAllWeather::from_params(&mut p)?)
            }
            #[cfg(feature = "hosek")]
            "hosek" => Model::Hosek(hosek::Hosek::from_params(&mut p)?),
            "physical" => Model::Physical(physical::Physical::from_params(&mut p)?),
            other => unreachable!("catalogue lists '{other}' without a constructor"),
        };
        p.finish()?;
        Ok(model)
    }

    /// The model's name in specs.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Preetham(m) => m.name(),
            Model::Cie(_) => "cie",
            Model::PerezAllWeather(_) => "perez",
            #[cfg(feature = "hosek")]
            Model::Hosek(_) => "hosek",
            Model::Physical(_) => "physical",
        }
    }

    /// The canonical spec, which [`Model::parse`] reads back to the same model.
    pub fn spec(&self) -> String {
        match self {
            Model::Preetham(m) => m.spec(),
            Model::Cie(m) => m.spec(),
            Model::PerezAllWeather(m) => m.spec(),
            #[cfg(feature = "hosek")]
            Model::Hosek(m) => m.spec(),
            Model::Physical(m) => m.spec(),
        }
    }

    /// The model's description.
    pub fn info(&self) -> &'static ModelInfo {
        info_named(self.name())
    }

    /// The sky for one sun position.
    pub fn sky(&self, sun: Sun) -> Result<Sky, Error> {
        Ok(match self {
            Model::Preetham(m) => Sky::Preetham(m.at(sun)),
            Model::Cie(m) => Sky::Cie(m.at(sun)),
            Model::PerezAllWeather(m) => Sky::PerezAllWeather(m.at(sun)),
            #[cfg(feature = "hosek")]
            Model::Hosek(m) => Sky::Hosek(m.at(sun)?),
            Model::Physical(m) => Sky::Physical(m.at(sun)),
        })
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

/// A model with the sun fixed: ready to evaluate in any direction.
///
/// Built once per sun and evaluated millions of times, so its variants are stored inline
/// (no boxing) even where their sizes differ.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Sky {
    /// A Preetham sky.
    Preetham(preetham::PreethamSky),
    /// A CIE sky.
    Cie(cie::CieSky),
    /// A Perez all-weather sky.
    PerezAllWeather(perez_allweather::PerezAllWeatherSky),
    /// A Hosek-Wilkie sky.
    #[cfg(feature = "hosek")]
    Hosek(hosek::HosekSky),
    /// A physical sky.
    Physical(physical::PhysicalSky),
}

impl Sky {
    /// The model's name.
    pub fn name(&self) -> &'static str {
        match self {
            Sky::Preetham(s) => s.model().name(),
            Sky::Cie(_) => "cie",
            Sky::PerezAllWeather(_) => "perez",
            #[cfg(feature = "hosek")]
            Sky::Hosek(_) => "hosek",
            Sky::Physical(_) => "physical",
        }
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        match self {
            Sky::Preetham(s) => s.sun(),
            Sky::Cie(s) => s.sun(),
            Sky::PerezAllWeather(s) => s.sun(),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => s.sun(),
            Sky::Physical(s) => s.sun(),
        }
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        match self {
            Sky::Preetham(s) => s.sample(dir),
            Sky::Cie(s) => s.sample(dir),
            Sky::PerezAllWeather(s) => s.sample(dir),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => s.sample(dir),
            Sky::Physical(s) => s.sample(dir),
        }
    }

    /// The sky at the zenith: `relative` is 1, `luminance` the zenith luminance.
    pub fn zenith(&self) -> SkySample {
        self.sample(&SkyDirection::ZENITH)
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
        if let Sky::Cie(s) = self {
            if let Some(reason) = s.absolute_scale_problem() {
                return AbsoluteScale::Invalid {
                    zenith_luminance: lz,
                    reason,
                };
            }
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

    /// Findings that do not depend on the view direction (parameters, sun, zenith values).
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        match self {
            Sky::Preetham(s) => s.diagnostics(),
            Sky::Cie(s) => s.diagnostics(),
            Sky::PerezAllWeather(s) => s.diagnostics(),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => s.diagnostics(),
            Sky::Physical(s) => s.diagnostics(),
        }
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

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) at each wavelength of `nms` (nm) in one
    /// direction: the model's own spectra ([`ModelInfo::spectra`]). The physical sky's bands
    /// are interpolated linearly between their centres
    /// ([`physical::PhysicalSky::spectral_radiance_at`]), and so are Hosek-Wilkie's eleven
    /// bands of its spectral dataset (`hosek::HosekSky::spectral_radiance_at`); Preetham's spectrum is the CIE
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
        match self {
            Sky::Physical(s) => Ok(s.spectral_radiance_at(dir, nms)),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => Ok(s.spectral_radiance_at(dir, nms)),
            _ => {
                let spectrum = self
                    .spectrum_in_white(dir, White::D65, Band::Full)
                    .ok_or_else(|| Error::Invalid {
                        parameter: "model".into(),
                        value: self.name().into(),
                        expected: "a sky with an absolute luminance".into(),
                    })?;
                Ok(nms.iter().map(|&nm| spectrum.at(nm)).collect())
            }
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

    /// The sun of this sky's own atmosphere, as a disc for environment maps: the physical
    /// sky's direct beam ([`physical::PhysicalSky::sun_disc`]), Preetham's sun attenuated by
    /// the model's turbidity ([`SunDisc::preetham`], Preetham et al. 1999 appendix A.1),
    /// Hosek-Wilkie's solar radiance function with its limb darkening
    /// ([`hosek::HosekSky::sun_disc`]). `None` for models without a sun of their own (CIE,
    /// Perez): give those a turbidity for [`SunDisc::preetham`].
    pub fn own_sun_disc(&self) -> Option<Result<SunDisc, Error>> {
        match self {
            Sky::Physical(s) => Some(s.sun_disc()),
            Sky::Preetham(s) => Some(SunDisc::preetham(s.sun(), s.model().turbidity())),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => Some(s.sun_disc()),
            _ => None,
        }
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

    /// Whether a sun of another turbidity ([`SunDisc::preetham`]) may be put in this sky:
    /// false where the sun must pass through the model's own atmosphere (the physical sky).
    pub fn sun_takes_turbidity(&self) -> bool {
        !matches!(self, Sky::Physical(_))
    }

    /// The sun's direct normal illuminance (lx) that this sky's inputs give: that of
    /// [`Sky::own_sun_disc`], or for the Perez all-weather sky from its irradiances
    /// ([`perez_allweather::PerezAllWeatherSky::direct_normal_illuminance`]). `None` when the
    /// model does not say.
    pub fn direct_normal_illuminance(&self) -> Option<Result<f64, Error>> {
        match self {
            Sky::PerezAllWeather(s) => s.direct_normal_illuminance().map(Ok),
            _ => self
                .own_sun_disc()
                .map(|d| d.map(|d| d.normal_illuminance())),
        }
    }

    /// The ground albedo the sky was computed with, where the model has one (the physical
    /// sky's `albedo`, Hosek-Wilkie's `albedo`): what a scene's ground under this sky should
    /// reflect.
    pub fn ground_albedo(&self) -> Option<f64> {
        match self {
            Sky::Physical(s) => Some(s.model().params().albedo),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => Some(s.model().albedo()),
            _ => None,
        }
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
