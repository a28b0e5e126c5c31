//! `fit --residual-map` and `--cut`: the pictures of a fit, staged with the others.

use super::{Args, TargetInfo, CUT_TOLERANCE_DEG};
use crate::cli_error::CliError;
use crate::commands::numbered;
use crate::sun_args::degrees;
use skylum::fit::{Fit, Measure};
use skylum::models::Model;
use skylum_render::output::OutputSet;

fn render_err(e: impl std::fmt::Display) -> CliError {
    CliError::io("writing the pictures", std::io::Error::other(e.to_string()))
}

/// The residual map and the solar-vertical cut of one fit, as requested, staged in `set`.
pub(super) fn pictures(
    args: &Args,
    info: &TargetInfo,
    f: &Fit,
    many: bool,
    set: &mut OutputSet,
    written: &mut Vec<String>,
) -> Result<(), CliError> {
    use skylum_render::measured_maps::{
        ratio_map, residual_map, solar_vertical_angle, solar_vertical_cut,
    };
    if args.residual_map.is_none() && args.cut.is_none() {
        return Ok(());
    }
    let t = &info.target;
    let z = degrees(t.sun.zenith());
    let model_sky = skylum::fit::fitted_sky(&f.best.model, t.sun)?;
    let zenith = f.measure == Measure::Zenith;
    let k = f.best.score.scale;
    // Relative luminance is compared when the target is relative only, and for the zenith error.
    let relative = !t.absolute || zenith;
    let model_value = |s: &skylum::sample::SkySample| {
        if relative {
            s.relative
        } else {
            s.luminance.unwrap_or(s.relative)
        }
    };
    // CIE fits carry their Lz in the spec (k is that Lz): their own luminance is already scaled;
    // absolute and zenith errors have k = 1.
    let k_model = if (matches!(f.best.model, Model::Cie(_)) && t.absolute)
        || f.measure != Measure::Relative
    {
        1.0
    } else {
        k
    };
    let title = format!(
        "{}{} / ({}{})  sun zenith {z:.2} deg",
        t.name,
        if zenith {
            " (relative to its zenith)"
        } else {
            ""
        },
        if k_model != 1.0 && k_model.is_finite() {
            format!("{k_model:.4} x ")
        } else {
            String::new()
        },
        f.best.model.spec()
    );
    let grid = skylum::grid::PixelGrid::sky_map(
        skylum::projection::Projection::Stereographic,
        skylum::projection::Orientation::sun_right(t.sun.azimuth()),
        args.map_size,
    );
    if let Some(path) = &args.residual_map {
        let file = numbered(path, many, z);
        let span = if let Some(m) = &info.measured {
            let dirs: Vec<skylum::angles::SkyDirection> =
                m.samples.iter().map(|s| s.direction).collect();
            let fitted = skylum::fit::fitted_values(t, &model_sky, f.measure, &dirs);
            let dots = skylum_render::measured_maps::residual_dots(m, &fitted);
            let (c, scale) =
                residual_map(grid, &dots, Some((t.sun.zenith(), t.sun.azimuth())), &title);
            set.write(&file, |tmp| c.save_png(tmp).map_err(|e| e.to_string()))
                .map_err(render_err)?;
            scale.span
        } else {
            let target_sky = info.sky.as_ref().expect("a model target has its sky");
            let fa = skylum_render::skymap::evaluate(target_sky, grid);
            let fb = skylum_render::skymap::evaluate(&model_sky, grid);
            let (c, scale, _) = ratio_map(&fa, &fb, relative, k_model, &title);
            set.write(&file, |tmp| c.save_png(tmp).map_err(|e| e.to_string()))
                .map_err(render_err)?;
            scale.span
        };
        written.push(format!(
            "wrote {} (residual map, diverging scale 10^-{span}..10^{span})",
            file.display()
        ));
    }
    if let Some(path) = &args.cut {
        let file = numbered(path, many, z);
        // Measured points are divided by the target's zenith luminance for the zenith error.
        let lz = if zenith && t.absolute {
            t.zenith.unwrap_or(1.0)
        } else {
            1.0
        };
        let (points, name) = if let Some(m) = &info.measured {
            let tol = CUT_TOLERANCE_DEG.to_radians();
            let pts: Vec<(f64, f64)> = m
                .usable()
                .filter_map(|(s, _)| {
                    solar_vertical_angle(&s.direction, t.sun.azimuth(), tol)
                        .map(|a| (a, s.luminance / lz))
                })
                .collect();
            (
                pts,
                format!(
                    "measured: {} (samples within {CUT_TOLERANCE_DEG} deg of the solar vertical)",
                    m.name
                ),
            )
        } else {
            let target_sky = info.sky.as_ref().expect("a model target has its sky");
            let pts: Vec<(f64, f64)> = (0..=360)
                .map(|s| {
                    let a = -90.0 + 0.5 * s as f64;
                    let az = if a < 0.0 {
                        t.sun.azimuth() + std::f64::consts::PI
                    } else {
                        t.sun.azimuth()
                    };
                    let d = skylum::angles::SkyDirection::new(a.abs().to_radians(), az)
                        .expect("on the hemisphere");
                    (a, model_value(&target_sky.sample(&d)))
                })
                .collect();
            (pts, format!("target: {}", t.name))
        };
        let plot = solar_vertical_cut(
            &model_sky,
            &format!(
                "fit: {}{}",
                f.best.model.spec(),
                if k_model != 1.0 {
                    format!(" x {k_model:.4}")
                } else {
                    String::new()
                }
            ),
            k_model,
            relative,
            &points,
            &name,
            &format!(
                "solar vertical, sun zenith {z:.2} deg ({} fit{})",
                f.measure.name(),
                if zenith {
                    ", each sky / its zenith"
                } else {
                    ""
                }
            ),
        );
        let svg = file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        set.write(&file, |tmp| {
            if svg {
                plot.save_svg(tmp, (900, 560))
            } else {
                plot.save_png(tmp, (900, 560))
            }
            .map_err(|e| e.to_string())
        })
        .map_err(render_err)?;
        written.push(format!("wrote {} (solar-vertical cut)", file.display()));
    }
    Ok(())
}
