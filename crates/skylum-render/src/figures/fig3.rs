//! Fig. 3 of the review: a cut through the solar vertical.

use super::*;

pub(super) fn fig3(out: &Path, opts: &FigureOptions) -> Result<Figure, RenderError> {
    let stem = "fig3-solar-vertical-cut";
    let (png, svg, csv) = (
        out.join(format!("{stem}.png")),
        out.join(format!("{stem}.svg")),
        out.join(format!("{stem}.csv")),
    );
    let sz = opts.cut_sun_zenith_deg;
    let t = opts.cut_turbidity;
    let s = sun(sz);
    let pr = preetham(t, PerezForm::Original).at(s);
    let (lo, hi) = opts.cie_dv_ev;
    let cmax = cie(12, ZenithSource::DiffuseRatio(hi)).at(s);
    let cmin = cie(12, ZenithSource::DiffuseRatio(lo)).at(s);
    // The physical sky at the same turbidity (aod = (T - 1) tau_Rayleigh(550 nm)), solved for
    // this one sun.
    let al = opts.hosek_albedo;
    let phys_label = format!("physical T = {t}");
    let phys = Model::parse(&format!("physical:T={t},albedo={al}"))
        .and_then(|m| m.sky(s))
        .map_err(|e| RenderError {
            message: format!("fig3 ({phys_label}): {e}"),
        })?;
    let fast_label = format!("physical-fast T = {t}");
    let fast = Model::parse(&format!("physical-fast:T={t},albedo={al}"))
        .and_then(|m| m.sky(s))
        .map_err(|e| RenderError {
            message: format!("fig3 ({fast_label}): {e}"),
        })?;
    let mut table = CsvTable::new(&[
        "angle_deg",
        "zenith_deg",
        "azimuth_from_sun_deg",
        "preetham_cd_m2",
        "cie12_max_cd_m2",
        "cie12_min_cd_m2",
        "preetham_over_cie12_max_ratio",
        "preetham_over_cie12_min_ratio",
        "physical_cd_m2",
        "physical_fast_cd_m2",
    ]);
    let mut lines: [Vec<(f64, f64)>; 7] = Default::default();
    let mut log = DiagnosticLog::new();
    log.extend(pr.diagnostics());
    let mut phys_log = DiagnosticLog::new();
    phys_log.extend(phys.diagnostics());
    let mut fast_log = DiagnosticLog::new();
    fast_log.extend(fast.diagnostics());
    let mut cie_log = DiagnosticLog::new();
    for dv_ev in [hi, lo] {
        if let Ok(sky) = Model::Cie(cie(12, ZenithSource::DiffuseRatio(dv_ev))).sky(s) {
            cie_log.extend(sky.diagnostics());
        }
    }
    for k in 0..=360 {
        let a = -90.0 + 0.5 * k as f64;
        let d = vertical_direction(a);
        let p = pr.sample(&d).luminance.unwrap_or(f64::NAN);
        let mx = cmax.sample(&d).luminance.unwrap_or(f64::NAN);
        let mn = cmin.sample(&d).luminance.unwrap_or(f64::NAN);
        let ps = phys.sample(&d);
        let ph = ps.luminance.unwrap_or(f64::NAN);
        let fs = fast.sample(&d);
        let fa = fs.luminance.unwrap_or(f64::NAN);
        fast_log.extend(skylum::diagnostics::check_sample("physical-fast", &d, &fs));
        log.extend(skylum::diagnostics::check_sample(
            "preetham",
            &d,
            &pr.sample(&d),
        ));
        phys_log.extend(skylum::diagnostics::check_sample("physical", &d, &ps));
        table.row(&[
            V::F(a),
            V::F(a.abs()),
            V::F(if a < 0.0 { 180.0 } else { 0.0 }),
            V::F(p),
            V::F(mx),
            V::F(mn),
            V::F(p / mx),
            V::F(p / mn),
            V::F(ph),
            V::F(fa),
        ]);
        for (l, v) in lines
            .iter_mut()
            .zip([p, mx, mn, 10.0 * p / mx, 10.0 * p / mn, ph, fa])
        {
            l.push((a, v));
        }
    }
    let [lp, lmax, lmin, rmax, rmin, lphys, lfast] = lines;
    let plot = LinePlot {
        title: format!(
            "Fig. 3: solar vertical, Preetham T = {t} vs CIE type 12 and the physical sky, sun \
             zenith {sz} deg"
        ),
        x_label:
            "angle from the zenith along the solar vertical [deg] (negative: away from the sun)"
                .into(),
        y_label: "luminance [cd/m^2]; ratio x 10".into(),
        log_y: true,
        x_range: Some((-90.0, 90.0)),
        series: vec![
            Series {
                name: format!("Preetham T = {t}"),
                points: lp,
                colour: [0, 0, 0],
                dashed: false,
            },
            Series {
                name: format!("CIE 12 maximum (Dv/Ev = {hi})"),
                points: lmax,
                colour: [210, 30, 30],
                dashed: false,
            },
            Series {
                name: format!("CIE 12 minimum (Dv/Ev = {lo})"),
                points: lmin,
                colour: [30, 150, 30],
                dashed: false,
            },
            Series {
                name: phys_label.clone(),
                points: lphys,
                colour: [150, 60, 200],
                dashed: false,
            },
            Series {
                name: fast_label.clone(),
                points: lfast,
                colour: [230, 140, 20],
                dashed: true,
            },
            Series {
                name: "Preetham / CIE max x 10".into(),
                points: rmax,
                colour: [210, 30, 30],
                dashed: true,
            },
            Series {
                name: "Preetham / CIE min x 10".into(),
                points: rmin,
                colour: [30, 150, 30],
                dashed: true,
            },
        ],
    };
    let mut plot = plot;
    let mut measured_note = String::new();
    if let Some(scan) = crate::measured_maps::nearest_scan(&opts.measured, sz) {
        let pts = crate::measured_maps::measured_cut_points(scan);
        let msz = scan
            .sun
            .map(|s| s.zenith().to_degrees())
            .unwrap_or(f64::NAN);
        measured_note = format!(
            " Blue: the measured scan {} (sun zenith {msz:.2} deg), its {} samples within {} deg of \
             azimuth of the solar vertical.",
            scan.name,
            pts.len(),
            crate::measured_maps::CUT_TOLERANCE_DEG
        );
        plot.series.push(Series {
            name: format!("measured {} (sun zenith {msz:.1} deg)", scan.name),
            points: pts,
            colour: [30, 60, 220],
            dashed: false,
        });
    }
    let size = (900u32, 560u32);
    plot.save_png(&png, size)?;
    plot.save_svg(&svg, size)?;
    table.save(&csv)?;
    let why = format!(
        " (the CIE 12 zenith luminance from Kittler & Darula eq. 12 at sun zenith {sz} deg is {} \
         cd/m^2, so the ratios to it are not finite)",
        cmax.zenith_luminance().unwrap_or(f64::NAN)
    );
    let warnings: Vec<String> = table.warning(&csv, &why).into_iter().collect();
    let mut diags = DiagLines::default();
    diags.add(&format!("Preetham T = {t}"), sz, &log);
    diags.add("CIE 12", sz, &cie_log);
    diags.add(&phys_label, sz, &phys_log);
    diags.add(&fast_label, sz, &fast_log);
    Ok(Figure {
        id: "fig3".into(),
        title: "Fig. 3: a cut through the solar vertical".into(),
        image: png,
        files: vec![svg, csv],
        caption: format!(
            "Luminance along the solar vertical (sun on the right, at +{sz} deg) for a very clear \
             sky: Preetham T = {t} (black), and CIE type 12 with its zenith luminance from \
             Kittler & Darula eq. 12 at Dv/Ev = {hi} (red, maximum) and {lo} (green, minimum); \
             purple: skylum's physical sky at the same turbidity (aerosol optical depth at 550 \
             nm (T - 1) times Rayleigh's, ground albedo {al} (--hosek-albedo), multiple \
             scattering solved to convergence for this sun), beyond the review; \
             dashed: Preetham / CIE x 10. Options: --cut-turbidity {t}, --cut-sun-zenith {sz}, \
             --cie-dv-ev {lo}..{hi}. {KD06_NOTE} Log scale; step 0.5 deg.{measured_note}"
        ),
        size: (size.0 as usize, size.1 as usize),
        diagnostics: diags.lines(),
        warnings,
        table_html: None,
    })
}
