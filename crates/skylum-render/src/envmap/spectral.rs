//! Spectral channels of an OpenEXR map, named by the layout of Fichet, Pacanowski & Wilkie,
//! "An OpenEXR Layout for Spectral Images", JCGT 10(3), 2021: one 32-bit float channel per
//! wavelength, `S0.<nm>nm` for the unpolarised (Stokes `S0`) emissive part, the wavelength in
//! nanometres written with six decimals and a comma for the decimal point (`S0.550,000000nm`:
//! a dot is OpenEXR's layer separator; the reference implementation,
//! afichet/spectral-exr `EXRSpectralImage::getStokesChannelName`), beside the RGB channels, with
//! the string attributes `spectralLayoutVersion` = `1.0` and `emissiveUnits` = `W.m^-2.sr^-1`.

use super::*;
use skylum::integrate::Quadrature;

/// The channel name of wavelength `nm` in the Fichet et al. 2021 layout: `S0.` then the
/// wavelength with six decimals and a comma for the decimal point, then `nm`.
///
/// ```
/// use skylum_render::envmap::spectral_channel_name;
/// assert_eq!(spectral_channel_name(380.0), "S0.380,000000nm");
/// assert_eq!(spectral_channel_name(552.5), "S0.552,500000nm");
/// ```
pub fn spectral_channel_name(nm: f64) -> String {
    format!("S0.{}nm", format!("{nm:.6}").replace('.', ","))
}

/// The spectral part of a map: the wavelengths and what each pixel's spectrum is made of. The
/// values are spectral radiance, W m^-2 sr^-1 nm^-1, at each wavelength (a sample of the model's
/// spectrum there, not an integral over a band): the sky's own spectra
/// ([`Sky::spectral_radiance`]), the drawn sun's ([`SunDisc::spectral_radiance`], the same
/// coverage as in the RGB channels) and a constant ground's, `albedo E_h(lambda) / pi`.
#[derive(Debug, Clone)]
pub struct Spectral<'a> {
    sky: &'a Sky,
    nms: Vec<f64>,
    /// Channel name and wavelength, sorted by name (OpenEXR's order of channels).
    channels: Vec<(String, f64)>,
    /// For each wavelength in `nms`, its position among the sorted channels.
    slot: Vec<usize>,
    /// The drawn sun's spectral radiance at `nms`.
    sun: Vec<f64>,
    /// The ground's spectral radiance at `nms`, if drawn.
    ground: Option<Vec<f64>>,
}

impl<'a> Spectral<'a> {
    /// Checks that the sky has spectra covering `nms` and prepares the sun's and the ground's
    /// spectra. `sun` is the disc drawn in the map; `ground_sun` the sun that lights the ground
    /// (drawn or a separate light).
    pub(super) fn new(
        sky: &'a Sky,
        nms: &[f64],
        sun: Option<&SunDisc>,
        ground_sun: Option<&SunDisc>,
        opts: &EnvMapOptions,
    ) -> Result<Self, EnvMapError> {
        let Some(spectra) = sky.info().spectra else {
            return Err(EnvMapError::Invalid(format!(
                "spectral channels need a model with spectra; '{}' has none (models with spectra: {})",
                sky.name(),
                skylum::models::catalogue()
                    .iter()
                    .filter(|m| m.spectra.is_some())
                    .map(|m| m.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        };
        spectra
            .check(sky.name(), nms)
            .map_err(|e| EnvMapError::Invalid(format!("spectral channels: {e}")))?;
        if opts.units != Units::Radiance {
            return Err(EnvMapError::Invalid(format!(
                "spectral channels hold spectral radiance (W m^-2 sr^-1 nm^-1), so they go with \
                 units radiance, not {}",
                opts.units.name()
            )));
        }
        let mut named: Vec<(String, f64)> = nms
            .iter()
            .map(|&nm| (spectral_channel_name(nm), nm))
            .collect();
        named.sort_by(|a, b| a.0.cmp(&b.0));
        if named.windows(2).any(|p| p[0].0 == p[1].0) {
            return Err(EnvMapError::Invalid(
                "spectral channels: a wavelength is given twice (to six decimals)".into(),
            ));
        }
        let slot = nms
            .iter()
            .map(|&nm| {
                let name = spectral_channel_name(nm);
                named.iter().position(|c| c.0 == name).unwrap_or(0)
            })
            .collect();
        let sun_l = match sun {
            Some(d) => nms.iter().map(|&nm| d.spectral_radiance().at(nm)).collect(),
            None => vec![0.0; nms.len()],
        };
        let ground = match (opts.ground, opts.layout) {
            (Ground::Constant(albedo), Layout::Equirect | Layout::EqualArea) => {
                let mut e = if opts.include_sky {
                    sky_spectral_irradiance(sky, nms)?
                } else {
                    vec![0.0; nms.len()]
                };
                if let Some(d) = ground_sun {
                    let c = d.solid_angle() * d.sun().zenith().cos();
                    for (v, &nm) in e.iter_mut().zip(nms) {
                        *v += d.spectral_radiance().at(nm) * c;
                    }
                }
                Some(e.into_iter().map(|v| albedo * v / PI).collect())
            }
            _ => None,
        };
        Ok(Self {
            sky,
            nms: nms.to_vec(),
            channels: named,
            slot,
            sun: sun_l,
            ground,
        })
    }

    /// The channels, name and wavelength, in name order.
    pub fn channels(&self) -> &[(String, f64)] {
        &self.channels
    }

    /// The spectral values of rows `rows` of `r`'s map into `out`: per pixel, one value per
    /// channel in name order (`rows.len() x width x channels`).
    pub(super) fn rows(
        &self,
        r: &EnvMapRenderer<'_>,
        rows: Range<usize>,
        out: &mut [f32],
    ) -> Result<(), EnvMapError> {
        let opts = r.options();
        let (w, nb) = (opts.width, self.nms.len());
        let (j0, j1) = (rows.start, rows.end);
        out.fill(0.0);
        let slot = &self.slot;
        let put = |out: &mut [f32], k: usize, l: &[f64]| {
            for (b, v) in l.iter().enumerate() {
                out[k * nb + slot[b]] = *v as f32;
            }
        };
        let eval = |d: &SkyDirection| -> Result<Vec<f64>, EnvMapError> {
            self.sky
                .spectral_radiance(d, &self.nms)
                .map_err(|e| EnvMapError::Invalid(format!("spectral channels: {e}")))
        };
        if opts.include_sky {
            match opts.layout {
                Layout::Equirect => {
                    let (zeniths, azimuths, sky_rows) = r.equirect_rows();
                    for (j, &z) in zeniths.iter().enumerate().take(j1.min(sky_rows)).skip(j0) {
                        for (i, &a) in azimuths.iter().enumerate().take(w) {
                            let d = SkyDirection::new(z, a)
                                .map_err(|e| EnvMapError::Invalid(e.to_string()))?;
                            put(out, (j - j0) * w + i, &eval(&d)?);
                        }
                    }
                }
                _ => {
                    let (index, dirs, fractions) = r.sky_directions(rows.clone());
                    for ((&k, d), &f) in index.iter().zip(&dirs).zip(&fractions) {
                        let l = eval(d)?;
                        if f == 1.0 {
                            put(out, k, &l);
                        } else {
                            put(out, k, &l.iter().map(|v| f * v).collect::<Vec<f64>>());
                        }
                    }
                }
            }
        }
        if let Some(g) = &self.ground {
            for j in j0..j1 {
                for i in 0..w {
                    let k = (j - j0) * w + i;
                    match opts.layout {
                        Layout::Equirect if j >= r.equirect_rows().2 => put(out, k, g),
                        Layout::EqualArea => {
                            let f = equal_area_sky_fraction(w, i, j);
                            if f < 1.0 {
                                for (b, v) in g.iter().enumerate() {
                                    out[k * nb + self.slot[b]] += ((1.0 - f) * v) as f32;
                                }
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
        let sun = r.sun_pixel_list();
        let first = sun.partition_point(|s| s.1 < j0);
        for &(i, j, keep, _, fnorm) in sun[first..].iter().take_while(|s| s.1 < j1) {
            let base = ((j - j0) * w + i) * nb;
            let below_ground = opts.layout == Layout::Equirect
                && self.ground.is_some()
                && j >= r.equirect_rows().2;
            if below_ground {
                continue; // the equirect ground is drawn over the sun, as in the RGB channels
            }
            for (b, l) in self.sun.iter().enumerate() {
                let p = &mut out[base + self.slot[b]];
                *p = (keep * *p as f64 + fnorm * l) as f32;
            }
        }
        if let Some((k, v)) = out.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let px = k / nb;
            return Err(EnvMapError::NonFinite {
                i: px % w,
                j: j0 + px / w,
                direction_deg: r
                    .pixel_angles(px % w, j0 + px / w)
                    .map(|(z, a)| (z.to_degrees(), a.to_degrees())),
                value: [*v; 3],
            });
        }
        Ok(())
    }
}

/// The sky's spectral horizontal irradiance at `nms`, W m^-2 nm^-1: `int L(lambda) cos Z d omega`
/// by [`Quadrature::cos_weighted`] (12 x 8 nodes in `Z`, 180 in azimuth), each node's spectrum
/// computed once.
fn sky_spectral_irradiance(sky: &Sky, nms: &[f64]) -> Result<Vec<f64>, EnvMapError> {
    let q = Quadrature {
        zenith_panels: 12,
        azimuth_steps: 180,
    };
    let az0 = sky.sun().azimuth();
    let mut nodes: Vec<Vec<f64>> = Vec::new();
    let mut failed = None;
    q.cos_weighted(az0, |z, a| {
        let l = SkyDirection::new(z, a)
            .map_err(|e| e.to_string())
            .and_then(|d| sky.spectral_radiance(&d, nms).map_err(|e| e.to_string()));
        match l {
            Ok(l) => nodes.push(l),
            Err(e) => {
                failed.get_or_insert(e);
                nodes.push(vec![0.0; nms.len()]);
            }
        }
        0.0
    });
    if let Some(e) = failed {
        return Err(EnvMapError::Invalid(format!("spectral channels: {e}")));
    }
    Ok((0..nms.len())
        .map(|b| {
            let mut k = 0;
            q.cos_weighted(az0, |_, _| {
                k += 1;
                nodes[k - 1][b]
            })
        })
        .collect())
}
