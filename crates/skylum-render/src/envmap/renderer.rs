//! The renderer: a sky (and its sun) into rows of encoded pixels, on demand, with its checks.

use super::*;

/// The first non-finite value of `out` (rows from `j0`) as an error.
pub(super) fn check_finite(
    out: &[[f32; 3]],
    w: usize,
    j0: usize,
    angles: Option<&PixelAngles>,
) -> Result<(), EnvMapError> {
    match out.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        None => Ok(()),
        Some(k) => {
            let (i, j) = (k % w, j0 + k / w);
            Err(EnvMapError::NonFinite {
                i,
                j,
                direction_deg: angles
                    .and_then(|f| f(i, j))
                    .map(|(z, a)| (z.to_degrees(), a.to_degrees())),
                value: out[k],
            })
        }
    }
}

/// Zenith angle and azimuth of a pixel `(i, j)`, if it shows a direction.
pub(super) type PixelAngles<'a> = dyn Fn(usize, usize) -> Option<(f64, f64)> + 'a;

/// How the sun goes with a map.
#[derive(Debug, Clone, Copy)]
pub enum SunMode<'a> {
    /// No sun: the sky alone, the ground lit by the sky.
    None,
    /// The sun as a disc of its true size in the map ([`SunDisc`]; `skylum envmap --sun`).
    Disc(&'a SunDisc),
    /// The sun left out of the map, to be given to the renderer as a light of its own
    /// ([`SunLight`]; `skylum envmap --sun light`); a constant ground is still lit by it, so that
    /// the map and the light together are the map with the disc.
    Light(&'a SunDisc),
}

impl<'a> SunMode<'a> {
    /// The disc drawn in the map.
    pub fn drawn(&self) -> Option<&'a SunDisc> {
        match self {
            SunMode::Disc(d) => Some(d),
            _ => None,
        }
    }

    /// The sun, drawn or not.
    pub fn disc(&self) -> Option<&'a SunDisc> {
        match self {
            SunMode::Disc(d) | SunMode::Light(d) => Some(d),
            SunMode::None => None,
        }
    }
}

/// Converts CIE XYZ (luminance, or relative luminance for relative units) to the map's encoding
/// and units: one matrix, the encoding's times the units' scale.
#[derive(Debug, Clone, Copy)]
pub(super) struct Encoder {
    matrix: Mat3,
}

impl Encoder {
    pub(super) fn new(units: Units, encoding: Encoding) -> Self {
        let scale = match units {
            Units::Radiance => 1.0 / LUMINOUS_EFFICACY,
            Units::Luminance | Units::Relative => 1.0,
        };
        let m = match encoding {
            Encoding::LinearSrgb => XYZ_TO_SRGB,
            Encoding::Aces => XYZ_TO_ACES2065_1,
            Encoding::Grey => [[0.0, 1.0, 0.0]; 3],
        };
        Self {
            matrix: m.map(|row| row.map(|c| c * scale)),
        }
    }

    #[inline]
    pub(super) fn encode(&self, xyz: [f64; 3]) -> [f64; 3] {
        mat3_mul_vec(&self.matrix, xyz)
    }

    #[inline]
    fn encode_f32(&self, xyz: [f64; 3]) -> [f32; 3] {
        let v = self.encode(xyz);
        [v[0] as f32, v[1] as f32, v[2] as f32]
    }

    /// `out[k]` = the encoded value of `bulk[k]` ([`value_xyz`]), in a loop without branches.
    fn encode_bulk(
        &self,
        bulk: &[BulkSample],
        absolute: bool,
        white: [f64; 2],
        out: &mut [[f32; 3]],
    ) {
        for (p, b) in out.iter_mut().zip(bulk) {
            *p = self.encode_f32(value_xyz(b, absolute, white));
        }
    }
}

/// XYZ of a bulk value: its luminance (`absolute`) or its relative luminance, with the model's
/// chromaticity or the white's.
#[inline]
pub(super) fn value_xyz(b: &BulkSample, absolute: bool, white: [f64; 2]) -> [f64; 3] {
    let lum = if absolute { b.luminance } else { b.relative };
    let (x, y) = if b.x.is_nan() {
        (white[0], white[1])
    } else {
        (b.x, b.y)
    };
    xyy_to_xyz(x, y, lum)
}

/// Renders an environment map on demand, any band of rows at a time ([`PixelRows`]): the
/// streaming writers use it so that memory does not grow with the map.
#[derive(Debug)]
pub struct EnvMapRenderer<'a> {
    sky: &'a Sky,
    opts: EnvMapOptions,
    /// The pixel grid (`None` for the equal-area layout).
    grid: Option<PixelGrid>,
    enc: Encoder,
    white: [f64; 2],
    /// Sky values from luminance (true) or relative luminance.
    absolute: bool,
    /// Equirect: zenith angle of each row; the first `sky_rows` are sky.
    zeniths: Vec<f64>,
    sky_rows: usize,
    azimuths: Vec<f64>,
    /// The sun's pixels, sorted by (row, column): `pixel = keep x pixel + add`, `add` the
    /// disc's value times the normalised coverage (the last field).
    sun: Vec<(usize, usize, f64, [f64; 3], f64)>,
    /// The ground's value and its first row.
    ground: Option<([f32; 3], usize)>,
    metadata: Vec<(String, String)>,
    chromaticities: Option<([[f64; 2]; 3], [f64; 2])>,
    sky_diagnostics: DiagnosticLog,
    /// The spectral channels, if asked for ([`Spectral`]).
    pub(super) spectral: Option<Spectral<'a>>,
}

impl<'a> EnvMapRenderer<'a> {
    /// Checks the options against the sky and prepares everything that does not depend on the
    /// row: the sun's pixels, the ground's value, the metadata.
    ///
    /// Refused ([`EnvMapError::Invalid`]): bad options; neither sky nor sun drawn; a sun on a
    /// sky without an absolute scale; [`Units::Radiance`] or [`Units::Luminance`] for a sky
    /// with relative luminance only, or whose absolute scale is not valid for this sun
    /// ([`Sky::absolute_scale`]: a zenith formula outside its range, a zenith luminance that is
    /// not a positive finite number).
    pub fn new(
        sky: &'a Sky,
        model_spec: &str,
        sun: Option<&'a SunDisc>,
        opts: &EnvMapOptions,
    ) -> Result<Self, EnvMapError> {
        let mode = match sun {
            Some(d) => SunMode::Disc(d),
            None => SunMode::None,
        };
        Self::with(sky, model_spec, mode, opts, &[])
    }

    /// [`EnvMapRenderer::new`] with the sun as a disc, as a separate light or not at all
    /// ([`SunMode`]), and spectral channels at the wavelengths `spectral_nm` (nm; none when
    /// empty; [`Spectral`]).
    ///
    /// Refused besides what [`EnvMapRenderer::new`] refuses: [`SunMode::Light`] without the sky
    /// (the map would be empty); spectral channels of a model without spectra or outside their
    /// range ([`skylum::models::ModelInfo::spectra`]), in units other than [`Units::Radiance`], or
    /// in a .hdr (the caller's: this renderer does not write).
    ///
    /// ```
    /// use skylum::{angles::Sun, models::Model};
    /// use skylum_render::envmap::{
    ///     EnvMapOptions, EnvMapRenderer, Layout, SunLight, SunMode, Units,
    /// };
    /// let sky = Model::parse("preetham:T=3")?.sky(Sun::from_degrees(40.0, 135.0)?)?;
    /// let disc = sky.own_sun_disc().unwrap()?;
    /// let opts = EnvMapOptions {
    ///     layout: Layout::EqualArea,
    ///     width: 64,
    ///     height: 64,
    ///     ground: skylum_render::envmap::Ground::Black,
    ///     white: skylum::colour::White::D65,
    ///     units: Units::Radiance,
    ///     encoding: Default::default(),
    ///     include_sky: true,
    /// };
    /// // The map without its sun, and the sun as a light for the renderer.
    /// let map = EnvMapRenderer::with(&sky, "preetham:T=3", SunMode::Light(&disc), &opts, &[])?
    ///     .render()?;
    /// let light = SunLight::new(&sky, &disc, &opts)?;
    /// assert_eq!(map.width, 64);
    /// assert!(light.normal_illuminance_lx > 5e4);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with(
        sky: &'a Sky,
        model_spec: &str,
        mode: SunMode<'a>,
        opts: &EnvMapOptions,
        spectral_nm: &[f64],
    ) -> Result<Self, EnvMapError> {
        opts.check().map_err(EnvMapError::Invalid)?;
        let sun = mode.disc();
        if matches!(mode, SunMode::Light(_)) && !opts.include_sky {
            return Err(EnvMapError::Invalid(
                "the sun as a separate light leaves nothing in a map without the sky: draw the \
                 sky, or the sun as a disc"
                    .into(),
            ));
        }
        if !opts.include_sky && sun.is_none() {
            return Err(EnvMapError::Invalid(
                "neither the sky nor the sun is drawn: nothing to write".into(),
            ));
        }
        let s = sky.sun();
        let scale = match sky.absolute_scale() {
            AbsoluteScale::Absolute(lz) => Some(lz),
            AbsoluteScale::RelativeOnly => None,
            AbsoluteScale::Invalid { reason, .. }
                if opts.units != Units::Relative || sun.is_some() =>
            {
                return Err(EnvMapError::Invalid(format!(
                    "the sky's absolute scale is not valid at sun zenith {:.4} deg ({reason}), \
                     so its pixels cannot be written in absolute units or with a sun (use \
                     --units relative without --sun, or give the zenith luminance, e.g. Lz=)",
                    s.zenith().to_degrees()
                )))
            }
            AbsoluteScale::Invalid { .. } => None,
        };
        if sun.is_some() && scale.is_none() {
            return Err(EnvMapError::Invalid(
                "the sun disc needs a sky with absolute luminance; this sky is relative only \
                 (give its zenith luminance, e.g. Lz= or Dv=)"
                    .into(),
            ));
        }
        if scale.is_none() && opts.units != Units::Relative {
            return Err(EnvMapError::Invalid(format!(
                "the sky has relative luminance only (no absolute scale), so it cannot be \
                 written in {} units: use --units relative (zenith = 1), or give its zenith \
                 luminance (e.g. Lz= or Dv=)",
                opts.units.name()
            )));
        }
        let absolute = opts.units != Units::Relative;
        // Relative units of an absolute sky: the sun and the ground divided by Lz too.
        let sun_factor = match (absolute, scale) {
            (false, Some(lz)) => 1.0 / lz,
            _ => 1.0,
        };
        let (w, h) = (opts.width, opts.height);
        let grid = opts.layout.grid(w, h);
        let white = opts.white.chromaticity();
        let enc = Encoder::new(opts.units, opts.encoding);
        let zeniths: Vec<f64> = (0..h).map(|j| (j as f64 + 0.5) * PI / h as f64).collect();
        // Rows down to the horizon (a row centred on it included) are sky.
        let sky_rows = match opts.layout {
            Layout::Equirect => zeniths.iter().take_while(|&&z| z <= FRAC_PI_2).count(),
            Layout::Fisheye | Layout::EqualArea => h,
        };
        let azimuths: Vec<f64> = match (&grid, opts.layout) {
            (Some(g), Layout::Equirect) => (0..w)
                .map(|i| g.angles(i, 0).map_or(0.0, |(_, a)| a))
                .collect(),
            _ => Vec::new(),
        };

        // The sun.
        let mut sun_px = Vec::new();
        let mut sun_note = "none".to_string();
        if let Some(disc) = sun {
            let [x, y] = disc.chromaticity();
            let described = format!(
                "disc of angular radius {:.4} deg ({:.4e} sr), uniform, luminance {:.6e} cd/m^2, \
                 chromaticity x {x:.5} y {y:.5}; {}",
                disc.radius().to_degrees(),
                disc.solid_angle(),
                disc.luminance(),
                disc.source()
            );
            if let SunMode::Disc(_) = mode {
                let xyz = disc.xyz().map(|c| c * sun_factor);
                let l = enc.encode(xyz);
                sun_px = match &grid {
                    Some(g) => sun_pixels(
                        sun_coverage(g, disc),
                        centre_pixel(g, disc),
                        |i, j| pixel_solid_angle(g, i, j),
                        disc,
                        l,
                    ),
                    None => {
                        let [u, v] =
                            equal_area_from_direction(disc.sun().direction().unit_vector());
                        let at = |t: f64| ((t * w as f64) as usize).min(w - 1);
                        sun_pixels(
                            equal_area_sun_coverage(w, disc),
                            Some((at(u), at(v))),
                            |_, _| equal_area_pixel_solid_angle(w),
                            disc,
                            l,
                        )
                    }
                };
                sun_note = described;
            } else {
                sun_note = format!(
                    "not in the map: a separate light for the renderer (skylum envmap --sun light \
                     writes it beside the map, FILE.sun.json); the {described}"
                );
            }
        }

        // The ground.
        let mut ground = None;
        let mut ground_note = "black (zero radiance below the horizon)".to_string();
        if let (Ground::Constant(albedo), Layout::Equirect | Layout::EqualArea) =
            (opts.ground, opts.layout)
        {
            let sky_e = if opts.include_sky {
                sky_horizontal_illuminance(sky, absolute, white)
            } else {
                [0.0; 3]
            };
            let sun_e = horizontal_illuminance_xyz_sun(sun);
            let e: [f64; 3] = std::array::from_fn(|k| sky_e[k] + sun_e[k] * sun_factor);
            let l = e.map(|c| albedo * c / PI);
            ground = Some((enc.encode_f32(l), sky_rows));
            ground_note = format!(
                "Lambertian, albedo {albedo}, lit by {}: L = albedo E_h / pi with \
                 E_h = {:.6e} ({})",
                match (opts.include_sky, sun.is_some()) {
                    (true, true) => "the sky and the sun",
                    (true, false) => "the sky",
                    _ => "the sun",
                },
                e[1],
                if absolute {
                    "Y, lx"
                } else {
                    "Y, relative to the zenith luminance"
                }
            );
        } else if let (Ground::Constant(albedo), Layout::Fisheye) = (opts.ground, opts.layout) {
            ground_note = format!("albedo {albedo} given, but a fisheye shows no ground");
        }

        let units = match (opts.units, scale) {
            (Units::Radiance, _) => "W m^-2 sr^-1: CIE XYZ / 683 lm/W (Y x 683 lm/W = luminance \
                 in cd/m^2; not Radiance's 179 lm/W convention)"
                .to_string(),
            (Units::Luminance, _) => "cd/m^2 (CIE Y = luminance)".to_string(),
            (Units::Relative, Some(lz)) => format!(
                "relative to the zenith luminance: CIE Y = luminance / {lz:.6e} cd/m^2 (Y = 1 at \
                 the zenith)"
            ),
            (Units::Relative, None) => "relative to the zenith luminance: CIE Y = luminance / \
                 zenith luminance (Y = 1 at the zenith; the sky has no valid absolute scale)"
                .to_string(),
        };
        let (encoding, chromaticities) = match opts.encoding {
            Encoding::LinearSrgb => (
                "linear sRGB (IEC 61966-2-1 primaries, D65 white), no transfer curve",
                Some((SRGB_PRIMARIES, SRGB_WHITE)),
            ),
            Encoding::Aces => (
                "ACES2065-1 (SMPTE ST 2065-1, AP0), colorimetric: no chromatic adaptation",
                Some((ACES_AP0_PRIMARIES, ACES_WHITE)),
            ),
            Encoding::Grey => ("grey: CIE Y in every channel", None),
        };
        let metadata = vec![
            (
                "software".into(),
                format!("skylum {}", env!("CARGO_PKG_VERSION")),
            ),
            ("model".into(), model_spec.to_string()),
            (
                "sun_zenith_deg".into(),
                format!("{:.6}", s.zenith().to_degrees()),
            ),
            (
                "sun_azimuth_deg".into(),
                format!("{:.6}", s.azimuth().to_degrees()),
            ),
            (
                "sky".into(),
                if opts.include_sky {
                    "drawn".to_string()
                } else {
                    "not drawn (sun only)".to_string()
                },
            ),
            ("sun_disc".into(), sun_note),
            ("units".into(), units),
            ("encoding".into(), encoding.to_string()),
            (
                "white".into(),
                format!(
                    "{} (x {:.5}, y {:.5}), the colour of models without chromaticity",
                    opts.white.name(),
                    white[0],
                    white[1]
                ),
            ),
            ("layout".into(), opts.layout.convention().to_string()),
            ("ground".into(), ground_note),
        ];
        let mut metadata: Vec<(String, String)> = metadata;
        let spectral = if spectral_nm.is_empty() {
            None
        } else {
            let sp = Spectral::new(sky, spectral_nm, mode.drawn(), sun, opts)?;
            metadata.push((
                "spectral".into(),
                format!(
                    "{} channels S0.<nm>nm (Fichet, Pacanowski & Wilkie 2021, JCGT 10(3)), \
                     {}..{} nm: spectral radiance in W m^-2 sr^-1 nm^-1 at each wavelength (a \
                     sample of the model's spectrum, not a band integral), beside the RGB \
                     channels; {}",
                    spectral_nm.len(),
                    skylum::spec::spec_number(spectral_nm[0]),
                    skylum::spec::spec_number(spectral_nm[spectral_nm.len() - 1]),
                    sky.info().spectra.map_or("", |s| s.source)
                ),
            ));
            Some(sp)
        };
        if opts.layout == Layout::EqualArea
            || matches!(mode, SunMode::Light(_))
            || spectral.is_some()
        {
            metadata.push(("renderers".into(), renderer_note(opts)));
        }
        let mut sky_diagnostics = DiagnosticLog::new();
        sky_diagnostics.extend(sky.diagnostics());
        Ok(Self {
            sky,
            opts: opts.clone(),
            grid,
            enc,
            white,
            absolute,
            zeniths,
            sky_rows,
            azimuths,
            sun: sun_px,
            ground,
            metadata,
            chromaticities,
            sky_diagnostics,
            spectral,
        })
    }

    /// The findings that do not depend on the direction (the sky's parameters, its zenith).
    pub fn sky_diagnostics(&self) -> &DiagnosticLog {
        &self.sky_diagnostics
    }

    /// The whole map in memory (`12 x width x height` bytes plus the sky's evaluation), with the
    /// sky's findings and every direction's.
    pub fn render(&self) -> Result<EnvMap, EnvMapError> {
        let (w, h) = (self.opts.width, self.opts.height);
        let mut pixels = vec![[0f32; 3]; w * h];
        // Bands of 16 rows on every core.
        let logs: Vec<Result<DiagnosticLog, EnvMapError>> = pixels
            .par_chunks_mut(16 * w)
            .enumerate()
            .map(|(b, band)| self.rows(16 * b..16 * b + band.len() / w, band))
            .collect();
        let mut diagnostics = self.sky_diagnostics.clone();
        for log in logs {
            diagnostics.merge(log?);
        }
        Ok(EnvMap {
            width: w,
            height: h,
            pixels,
            metadata: self.metadata.clone(),
            chromaticities: self.chromaticities,
            diagnostics,
        })
    }
}

impl PixelRows for EnvMapRenderer<'_> {
    fn width(&self) -> usize {
        self.opts.width
    }
    fn height(&self) -> usize {
        self.opts.height
    }
    fn metadata(&self) -> &[(String, String)] {
        &self.metadata
    }
    fn chromaticities(&self) -> Option<([[f64; 2]; 3], [f64; 2])> {
        self.chromaticities
    }

    fn rows(&self, rows: Range<usize>, out: &mut [[f32; 3]]) -> Result<DiagnosticLog, EnvMapError> {
        let w = self.opts.width;
        let (j0, j1) = (rows.start, rows.end);
        assert_eq!(out.len(), (j1 - j0) * w, "rows: output size");
        // Outside the sky (a fisheye's corners, the ground) 0 unless drawn below.
        let sky_end = match self.opts.layout {
            Layout::Equirect if self.opts.include_sky => j1.min(self.sky_rows).max(j0),
            _ => j0,
        };
        out[(sky_end - j0) * w..].fill([0.0; 3]);
        let mut log = DiagnosticLog::new();
        let name = self.sky.name();
        let (enc, absolute, white) = (self.enc, self.absolute, self.white);
        // The sky.
        match (self.opts.layout, &self.grid) {
            _ if !self.opts.include_sky => {}
            (Layout::Equirect, _) => {
                let js = j1.min(self.sky_rows);
                if js > j0 {
                    let zr = ZenithRows::new(self.zeniths[j0..js].to_vec(), self.azimuths.clone())
                        .map_err(|e| EnvMapError::Invalid(e.to_string()))?;
                    let mut bulk = vec![BulkSample::default(); zr.len()];
                    evaluate_rows(self.sky, &zr, &mut bulk);
                    enc.encode_bulk(&bulk, absolute, white, out);
                    if bulk.iter().any(BulkSample::needs_check) {
                        for (k, b) in bulk.iter().enumerate().filter(|(_, b)| b.needs_check()) {
                            let d = zr.direction(k / w, k % w);
                            log.extend(check_sample(name, &d, &b.to_sample()));
                        }
                    }
                }
            }
            _ => {
                let (index, dirs, fractions) = self.sky_directions(j0..j1);
                let mut bulk = vec![BulkSample::default(); dirs.len()];
                evaluate_directions(self.sky, &dirs, &mut bulk);
                for (((&k, b), d), &f) in index.iter().zip(&bulk).zip(&dirs).zip(&fractions) {
                    out[k] = if f == 1.0 {
                        enc.encode_f32(value_xyz(b, absolute, white))
                    } else {
                        enc.encode_f32(value_xyz(b, absolute, white).map(|c| f * c))
                    };
                    if b.needs_check() {
                        log.extend(check_sample(name, d, &b.to_sample()));
                    }
                }
            }
        }
        if self.opts.layout == Layout::EqualArea {
            // The ground, before the sun: a pixel the horizon cuts takes both in proportion.
            if let Some((v, _)) = self.ground {
                for j in j0..j1 {
                    for i in 0..w {
                        let f = equal_area_sky_fraction(w, i, j);
                        if f < 1.0 {
                            let p = &mut out[(j - j0) * w + i];
                            let sky = if self.opts.include_sky { *p } else { [0.0; 3] };
                            *p = std::array::from_fn(|k| sky[k] + ((1.0 - f) * v[k] as f64) as f32);
                        }
                    }
                }
            }
        }
        // The sun.
        let first = self.sun.partition_point(|&(_, j, _, _, _)| j < j0);
        for &(i, j, keep, add, _) in self.sun[first..].iter().take_while(|s| s.1 < j1) {
            let p = &mut out[(j - j0) * w + i];
            for k in 0..3 {
                p[k] = (keep * p[k] as f64 + add[k]) as f32;
            }
        }
        // The ground.
        if let (Some((v, from)), Layout::Equirect) = (self.ground, self.opts.layout) {
            let g0 = from.max(j0);
            if g0 < j1 {
                out[(g0 - j0) * w..].fill(v);
            }
        }
        check_finite(out, w, j0, Some(&|i, j| self.pixel_angles(i, j)))?;
        Ok(log)
    }

    fn spectral_channels(&self) -> &[(String, f64)] {
        self.spectral.as_ref().map_or(&[], |s| s.channels())
    }

    fn spectral_rows(&self, rows: Range<usize>, out: &mut [f32]) -> Result<(), EnvMapError> {
        match &self.spectral {
            Some(s) => s.rows(self, rows, out),
            None => Ok(()),
        }
    }
}

impl EnvMapRenderer<'_> {
    /// The layout.
    pub fn layout(&self) -> Layout {
        self.opts.layout
    }

    /// Zenith angle and azimuth (radians) of the centre of pixel `(i, j)` (`None` outside a
    /// fisheye's circle).
    pub fn pixel_angles(&self, i: usize, j: usize) -> Option<(f64, f64)> {
        match &self.grid {
            Some(g) => g.angles(i, j),
            None => Some(angles_of(equal_area_pixel_direction(self.opts.width, i, j))),
        }
    }

    /// The sky's directions of rows `rows` for the fisheye and equal-area layouts (the equirect
    /// layout's are [`ZenithRows`]): the index of each in the band, the direction, and the
    /// fraction of the pixel that is sky. The equal-area layout's sky is the upper hemisphere
    /// (`z > 0`, [`equal_area_sky_fraction`]); a pixel the horizon cuts takes the sky of its
    /// centre, or of the horizon below it, for its part above.
    pub(super) fn sky_directions(
        &self,
        rows: Range<usize>,
    ) -> (Vec<usize>, Vec<SkyDirection>, Vec<f64>) {
        let w = self.opts.width;
        let mut index = Vec::new();
        let mut dirs = Vec::new();
        let mut fractions = Vec::new();
        for j in rows.clone() {
            for i in 0..w {
                let (d, f) = match &self.grid {
                    Some(g) => (g.direction(i, j), 1.0),
                    None => {
                        let f = equal_area_sky_fraction(w, i, j);
                        if f == 0.0 {
                            (None, f)
                        } else {
                            let (z, a) = angles_of(equal_area_pixel_direction(w, i, j));
                            (SkyDirection::new(z.min(FRAC_PI_2), a).ok(), f)
                        }
                    }
                };
                if let Some(d) = d {
                    index.push((j - rows.start) * w + i);
                    dirs.push(d);
                    fractions.push(f);
                }
            }
        }
        (index, dirs, fractions)
    }

    /// The sun's pixels: `(i, j, keep, add, normalised coverage)`.
    pub(super) fn sun_pixel_list(&self) -> &[(usize, usize, f64, [f64; 3], f64)] {
        &self.sun
    }

    /// Equirect: the zenith angles of the rows and the azimuths of the columns, and the rows
    /// of sky.
    pub(super) fn equirect_rows(&self) -> (&[f64], &[f64], usize) {
        (&self.zeniths, &self.azimuths, self.sky_rows)
    }

    /// The options.
    pub fn options(&self) -> &EnvMapOptions {
        &self.opts
    }
}

/// Renders the sky (and `sun`, if given) into an environment map in memory
/// ([`EnvMapRenderer::render`]).
///
/// `model_spec` is recorded in the metadata. The options and the sky are checked as
/// [`EnvMapRenderer::new`] says; a map with a NaN or infinite pixel is refused.
pub fn render(
    sky: &Sky,
    model_spec: &str,
    sun: Option<&SunDisc>,
    opts: &EnvMapOptions,
) -> Result<EnvMap, EnvMapError> {
    EnvMapRenderer::new(sky, model_spec, sun, opts)?.render()
}
