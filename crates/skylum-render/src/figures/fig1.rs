//! Fig. 1 of the review: Preetham's zenith luminance over sun zenith and turbidity.

use super::*;

/// Preetham's zenith luminance Yz (eqs. (1)-(2) of the review), paper coefficients.
pub(super) fn yz(t: f64, sz_deg: f64) -> f64 {
    preetham(t, PerezForm::Original).zenith_luminance(sz_deg.to_radians())
}

/// Points of the zero contour Yz = 0 inside `[x0, x1] x [t0, t1]`: sign changes along both
/// axes on a grid of `nx x nt` intervals, each refined by bisection.
pub(super) fn zero_contour(
    (x0, x1): (f64, f64),
    (t0, t1): (f64, f64),
    (nx, nt): (usize, usize),
) -> Vec<(f64, f64)> {
    let bisect = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if (f(a) < 0.0) == (f(m) < 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    let (dx, dt) = ((x1 - x0) / nx as f64, (t1 - t0) / nt as f64);
    let mut contour = Vec::new();
    for k in 0..=nt {
        let t = t0 + dt * k as f64;
        let f = |sz: f64| yz(t, sz);
        for i in 0..nx {
            let (a, b) = (x0 + dx * i as f64, x0 + dx * (i + 1) as f64);
            if (f(a) < 0.0) != (f(b) < 0.0) {
                contour.push((bisect(&f, a, b), t));
            }
        }
    }
    for i in 0..=nx {
        let sz = x0 + dx * i as f64;
        let f = |t: f64| yz(t, sz);
        for k in 0..nt {
            let (a, b) = (t0 + dt * k as f64, t0 + dt * (k + 1) as f64);
            if (f(a) < 0.0) != (f(b) < 0.0) {
                contour.push((sz, bisect(&f, a, b)));
            }
        }
    }
    contour
}

/// One panel of Fig. 1: Yz as cells of `(dx, dt)` centred on a grid over the ranges, the zero
/// contour as single black pixels (so that it never hides the cells it separates).
#[allow(clippy::too_many_arguments)]
pub(super) fn fig1_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    xr: (f64, f64),
    tr: (f64, f64),
    (dx, dt): (f64, f64),
    scale: &DecadeScale,
    contour: &[(f64, f64)],
    mark: Option<((f64, f64), (f64, f64))>,
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (crate::canvas::FONT, 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(xr.0..xr.1, tr.0..tr.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("sun zenith angle theta_s [deg]")
        .y_desc("turbidity T")
        .label_style((crate::canvas::FONT, 13))
        .axis_desc_style((crate::canvas::FONT, 14))
        .draw()
        .map_err(|e| e.to_string())?;
    let nx = ((xr.1 - xr.0) / dx).round() as usize;
    let nt = ((tr.1 - tr.0) / dt).round() as usize;
    let cells = (0..=nt)
        .flat_map(|j| (0..=nx).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (x, t) = (xr.0 + dx * i as f64, tr.0 + dt * j as f64);
            let c = scale.rgb(yz(t, x));
            Rectangle::new(
                [
                    ((x - dx / 2.0).max(xr.0), (t - dt / 2.0).max(tr.0)),
                    ((x + dx / 2.0).min(xr.1), (t + dt / 2.0).min(tr.1)),
                ],
                RGBColor(c[0], c[1], c[2]).filled(),
            )
        });
    chart.draw_series(cells).map_err(|e| e.to_string())?;
    chart
        .draw_series(contour.iter().map(|&p| Pixel::new(p, BLACK)))
        .map_err(|e| e.to_string())?;
    if let Some(((a, b), (c, d))) = mark {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, c), (b, d)],
                RGBColor(40, 40, 40).stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The region of Fig. 1 shown enlarged: the review's low-turbidity negative region
/// (T <= 1.1 at theta_s <= 12.5 deg) is a sliver of the full plot.
pub(super) const FIG1_ZOOM: ((f64, f64), (f64, f64)) = ((0.0, 30.0), (1.0, 1.3));

pub(super) fn fig1(out: &Path) -> Result<Figure, RenderError> {
    let png = out.join("fig1-preetham-zenith-luminance.png");
    let csv = out.join("fig1-preetham-zenith-luminance.csv");
    let (nx, ny) = (181usize, 191usize); // sun zenith 0..90 step 0.5; T 1..20 step 0.1
    let mut table = CsvTable::new(&["sun_zenith_deg", "turbidity", "zenith_luminance_cd_m2"]);
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let t = 1.0 + 0.1 * j as f64;
        for i in 0..nx {
            let sz = 0.5 * i as f64;
            let v = yz(t, sz);
            values.push(v);
            table.row(&[V::F(sz), V::S(&format!("{t:.1}")), V::F(v)]);
        }
    }
    let negative = values.iter().filter(|v| **v < 0.0).count();
    let (zx, zt) = FIG1_ZOOM;
    let (zdx, zdt) = (0.25, 0.0025);
    let zoom_negative = {
        let (mut n, mut all) = (0usize, 0usize);
        let mut x = zx.0;
        while x <= zx.1 + 1e-9 {
            let mut t = zt.0;
            while t <= zt.1 + 1e-9 {
                all += 1;
                n += usize::from(yz(t, x) < 0.0);
                t += zdt;
            }
            x += zdx;
        }
        (n, all)
    };
    let scale = DecadeScale::fitting(values.iter().copied(), (2, 5));
    let contour = zero_contour((0.0, 90.0), (1.0, 20.0), (900, 1900));
    let zoom_contour = zero_contour(zx, zt, (600, 300));
    let (w, h) = (820usize, 880usize);
    let mut rgb = vec![255u8; w * h * 3];
    {
        crate::canvas::ensure_font();
        let root =
            crate::text::TextBackend(BitMapBackend::with_buffer(&mut rgb, (w as u32, h as u32)))
                .into_drawing_area();
        let (left, _) = root.split_horizontally(w as u32 - 150);
        let (top, bottom) = left.split_vertically(560);
        fig1_panel(
            &top,
            "Fig. 1: Preetham zenith luminance Yz (eq. 1), negative in red",
            (0.0, 90.0),
            (1.0, 20.0),
            (0.5, 0.1),
            &scale,
            &contour,
            Some(FIG1_ZOOM),
        )
        .map_err(|e| RenderError::at(&png, e))?;
        fig1_panel(
            &bottom,
            "enlarged: T 1..1.3, theta_s 0..30 deg (the box above)",
            zx,
            zt,
            (zdx, zdt),
            &scale,
            &zoom_contour,
            None,
        )
        .map_err(|e| RenderError::at(&png, e))?;
        root.present().map_err(|e| RenderError::at(&png, e))?;
    }
    let mut canvas = Canvas {
        width: w,
        height: h,
        rgb,
    };
    skymap::colour_bar(
        &mut canvas,
        w as i64 - 130,
        60,
        22,
        380,
        &scale,
        Quantity::Luminance,
    );
    canvas.save_png(&png)?;
    table.save(&csv)?;
    Ok(Figure {
        id: "fig1".into(),
        title: "Fig. 1: Preetham zenith luminance".into(),
        image: png,
        files: vec![csv.clone()],
        caption: format!(
            "Zenith luminance Yz of Preetham et al. (1999), eqs. (1)-(2) of the review, in cd/m^2 \
             (paper coefficients), over sun zenith 0..90 deg (step 0.5) and turbidity 1..20 \
             (step 0.1). Logarithmic decade scale; negative values in red ({negative} of {} grid \
             cells); the black line is the zero contour Yz = 0 (sign changes refined by bisection, \
             drawn one pixel wide). The lower panel enlarges T 1..1.3 at theta_s 0..30 deg (steps \
             0.0025 and 0.25), where the review's low-turbidity negative region (T <= 1.1, \
             theta_s <= 12.5 deg) lies: {} of its {} cells are negative. The model was fitted for \
             T = 2..6 only.",
            nx * ny,
            zoom_negative.0,
            zoom_negative.1
        ),
        size: (w, h),
        diagnostics: vec![],
        warnings: table.warning(&csv, "").into_iter().collect(),
        table_html: None,
    })
}
