//! The renderer: a sky (and its sun) into rows of encoded pixels, on demand, with its checks.

use super::*;

/// The first non-finite value of `out` (rows from `j0`) as an error.
pub(super) fn check_finite(
    out: &[[f32; 3]],
    w: usize,
    j0: usize,
    grid: Option<&PixelGrid>,
) -> Result<(), EnvMapError> {
    match out.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        None => Ok(()),
        Some(k) => {
            let (i, j) = (k % w, j0 + k / w);
            Err(EnvMapError::NonFinite {
                i,
                j,
                direction_deg: grid
                    .and_then(|g| g.angles(i, j))
                    .map(|(z, a)| (z.to_degrees(), a.to_degrees())),
                value: out[k],
            })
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
    grid: PixelGrid,
    enc: Encoder,
    white: [f64; 2],
    /// Sky values from luminance (true) or relative luminance.
    absolute: bool,
    /// Equirect: zenith angle of each row; the first `sky_rows` are sky.
    zeniths: Vec<f64>,
    sky_rows: usize,
    azimuths: Vec<f64>,
    /// The sun's pixels, sorted by (row, column): `pixel = keep x pixel + add`.
    sun: Vec<(usize, usize, f64, [f64; 3])>,
    /// The ground's value and its first row.
    ground: Option<([f32; 3], usize)>,
    metadata: Vec<(String, String)>,
    chromaticities: Option<([[f64; 2]; 3], [f64; 2])>,
    sky_diagnostics: DiagnosticLog,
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
        sun: Option<&SunDisc>,
        opts: &EnvMapOptions,
    ) -> Result<Self, EnvMapError> {
        opts.check().map_err(EnvMapError::Invalid)?;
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
            Layout::Fisheye => h,
        };
        let azimuths: Vec<f64> = match opts.layout {
            Layout::Equirect => (0..w)
                .map(|i| grid.angles(i, 0).map_or(0.0, |(_, a)| a))
                .collect(),
            Layout::Fisheye => Vec::new(),
        };

        // The sun.
        let mut sun_px = Vec::new();
        let mut sun_note = "none".to_string();
        if let Some(disc) = sun {
            let xyz = disc.xyz().map(|c| c * sun_factor);
            sun_px = sun_pixels(&grid, disc, enc.encode(xyz));
            let [x, y] = disc.chromaticity();
            sun_note = format!(
                "disc of angular radius {:.4} deg ({:.4e} sr), uniform, luminance {:.6e} cd/m^2, \
                 chromaticity x {x:.5} y {y:.5}; Preetham et al. 1999 spectral attenuation",
                disc.radius().to_degrees(),
                disc.solid_angle(),
                disc.luminance()
            );
        }

        // The ground.
        let mut ground = None;
        let mut ground_note = "black (zero radiance below the horizon)".to_string();
        if let (Ground::Constant(albedo), Layout::Equirect) = (opts.ground, opts.layout) {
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
        match self.opts.layout {
            _ if !self.opts.include_sky => {}
            Layout::Equirect => {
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
            Layout::Fisheye => {
                let mut index = Vec::new();
                let mut dirs = Vec::new();
                for j in j0..j1 {
                    for i in 0..w {
                        if let Some(d) = self.grid.direction(i, j) {
                            index.push((j - j0) * w + i);
                            dirs.push(d);
                        }
                    }
                }
                let mut bulk = vec![BulkSample::default(); dirs.len()];
                evaluate_directions(self.sky, &dirs, &mut bulk);
                for ((&k, b), d) in index.iter().zip(&bulk).zip(&dirs) {
                    out[k] = enc.encode_f32(value_xyz(b, absolute, white));
                    if b.needs_check() {
                        log.extend(check_sample(name, d, &b.to_sample()));
                    }
                }
            }
        }
        // The sun.
        let first = self.sun.partition_point(|&(_, j, _, _)| j < j0);
        for &(i, j, keep, add) in self.sun[first..].iter().take_while(|s| s.1 < j1) {
            let p = &mut out[(j - j0) * w + i];
            for k in 0..3 {
                p[k] = (keep * p[k] as f64 + add[k]) as f32;
            }
        }
        // The ground.
        if let Some((v, from)) = self.ground {
            let g0 = from.max(j0);
            if g0 < j1 {
                out[(g0 - j0) * w..].fill(v);
            }
        }
        check_finite(out, w, j0, Some(&self.grid))?;
        Ok(log)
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
