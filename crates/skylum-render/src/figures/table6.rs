//! The table of section 6 of the review.

use super::*;

pub(super) fn table6(out: &Path, opts: &FigureOptions) -> Result<Figure, RenderError> {
    let csv = out.join("table6-preetham-cie-ratio.csv");
    let png = out.join("table6-preetham-cie-ratio.png");
    let svg = out.join("table6-preetham-cie-ratio.svg");
    let (lo, hi) = opts.cie_dv_ev;
    let pairs = [(10.0, 6u8, "> 2"), (5.0, 7, ">~ 1"), (2.9, 10, "<~ 1.25")];
    let q = Quadrature {
        zenith_panels: 12,
        azimuth_steps: 180,
    };
    let mut table = CsvTable::new(&[
        "turbidity",
        "cie_type",
        "sun_zenith_deg",
        "mean_preetham_over_cie_max_ratio",
        "mean_preetham_over_cie_min_ratio",
        "zenith_preetham_over_cie_max_ratio",
        "zenith_preetham_over_cie_min_ratio",
    ]);
    let mut series = Vec::new();
    let mut summary = Vec::new();
    let colours = [[200, 30, 30], [30, 110, 200], [30, 150, 30]];
    for ((t, ty, review), colour) in pairs.iter().zip(colours) {
        let (mut pmax, mut pmin) = (Vec::new(), Vec::new());
        let (mut all_max, mut all_min) = (Vec::new(), Vec::new());
        for &sz in &opts.table_sun_zeniths_deg {
            let s = sun(sz);
            let p = preetham(*t, PerezForm::Original).at(s);
            let cmax = cie(*ty, ZenithSource::DiffuseRatio(hi)).at(s);
            let cmin = cie(*ty, ZenithSource::DiffuseRatio(lo)).at(s);
            // Solid-angle weighted mean of Y_Pr / Y_CIE over the hemisphere:
            // int ratio d omega / 2 pi, with d omega = sin Z dZ d alpha; the quadrature weighs by
            // cos Z, so divide it out.
            let mean = |c: &skylum::models::cie::CieSky| {
                q.cos_weighted(0.0, |z, a| {
                    let d = SkyDirection::new(z, a).expect("node");
                    let r = p.sample(&d).luminance.unwrap_or(f64::NAN)
                        / c.sample(&d).luminance.unwrap_or(f64::NAN);
                    r / z.cos().max(1e-12)
                }) / std::f64::consts::TAU
            };
            let (mmax, mmin) = (mean(&cmax), mean(&cmin));
            let z = |c: &skylum::models::cie::CieSky| {
                p.zenith_luminance() / c.zenith_luminance().unwrap_or(f64::NAN)
            };
            table.row(&[
                V::F(*t),
                V::F(f64::from(*ty)),
                V::F(sz),
                V::F(mmax),
                V::F(mmin),
                V::F(z(&cmax)),
                V::F(z(&cmin)),
            ]);
            pmax.push((sz, mmax));
            pmin.push((sz, mmin));
            all_max.push(mmax);
            all_min.push(mmin);
        }
        let range = |v: &[f64]| {
            let (a, b) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            format!("{a:.2}..{b:.2}")
        };
        summary.push(format!(
            "<tr><td>{t}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            html_escape(review),
            range(&all_max),
            range(&all_min)
        ));
        series.push(Series {
            name: format!("T = {t} / type {ty}, vs CIE max"),
            points: pmax,
            colour,
            dashed: false,
        });
        series.push(Series {
            name: format!("T = {t} / type {ty}, vs CIE min"),
            points: pmin,
            colour,
            dashed: true,
        });
    }
    let plot = LinePlot {
        title: "Section 6: Preetham / CIE luminance ratio, hemisphere mean".into(),
        x_label: "sun zenith angle [deg]".into(),
        y_label: "solid-angle weighted mean of Y_Pr / Y_CIE".into(),
        log_y: true,
        x_range: None,
        series,
    };
    plot.save_png(&png, (900, 520))?;
    plot.save_svg(&svg, (900, 520))?;
    table.save(&csv)?;
    Ok(Figure {
        id: "table6".into(),
        title: "Table of section 6: Preetham / CIE luminance ratio".into(),
        image: png,
        files: vec![svg, csv.clone()],
        caption: format!(
            "The review's comparison of Preetham with CIE skies of similar shape: (T = 10, type 6), \
             (T = 5, type 7), (T = 2.9, type 10) over sun zenith {} deg. Statistic: for each sun \
             angle, the solid-angle weighted mean over the hemisphere of Y_Preetham / Y_CIE \
             (Gauss-Legendre x trapezoid quadrature, 96 x 180 nodes), against the CIE sky with \
             Kittler & Darula eq. 12 at Dv/Ev = {hi} (max) and {lo} (min). {KD06_NOTE} With \
             the Dv/Ev = {hi} end of the band the ratios for (T = 10, type 6) stay below the \
             review's \"> 2\": its own values came from that unavailable table.",
            fmt_list(&opts.table_sun_zeniths_deg),
        ),
        table_html: Some(format!(
            "<table><tr><th>T</th><th>CIE type</th><th>review</th><th>range of mean ratio vs \
             max</th><th>vs min</th></tr>{}</table>",
            summary.join("")
        )),
        size: (900, 520),
        diagnostics: vec![],
        warnings: table.warning(&csv, "").into_iter().collect(),
    })
}
