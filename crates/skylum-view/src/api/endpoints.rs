//! The endpoints: each turns a [`Query`] into a response, through the library and the shared
//! front-end code of skylum-render.

use super::*;

/// `/api/sun?lat&lon&time[&sun_algorithm]`: as `skylum sun --format json` prints it.
pub(super) fn sun(q: &Query) -> ApiResult {
    let o = q.sun_options()?;
    for (k, flag) in [("lat", "--lat"), ("lon", "--lon"), ("time", "--time")] {
        if q.get(k)?.is_none() {
            return Err(ApiError::bad(
                k,
                format!("{flag} is needed: the sun from place and time needs lat, lon and time"),
            ));
        }
    }
    let time = o
        .parsed_time()
        .map_err(ApiError::option)?
        .ok_or_else(|| ApiError::bad("time", "--time is needed"))?;
    let algorithm = o.algorithm().map_err(ApiError::option)?;
    let (lat, lon) = (o.lat.unwrap_or(0.0), o.lon.unwrap_or(0.0));
    let p = skylum::sun::solar_position(
        lat,
        lon,
        &time,
        algorithm,
        &skylum::sun::SpaConditions::default(),
    )
    .map_err(|e| ApiError::option(options::flag_error(e, options::SUN_FLAGS, "--time")))?;
    let pr = Precision::DEFAULT;
    Ok(Response::json(
        200,
        &json!({
            "time": time.to_rfc3339(),
            "latitude_deg": json_number(lat, pr),
            "longitude_deg": json_number(lon, pr),
            "algorithm": algorithm.name(),
            "zenith_deg": json_number(p.zenith_deg, pr),
            "azimuth_deg": json_number(p.azimuth_deg, pr),
            "above_horizon": p.zenith_deg <= 90.0,
        }),
    ))
}

/// `/api/sky?spec&<sun>[&projection&orientation]`: the zenith values, the absolute scale and the
/// findings, those about directions looked for over a [`SKY_CHECK_SIZE`]-pixel map.
pub(super) fn sky(q: &Query) -> ApiResult {
    let spec = q.need(
        "spec",
        "a model spec such as preetham:T=2.4 (see /api/models)",
    )?;
    let m = model("spec", "--model", spec)?;
    let sun = q.sun()?;
    let s = sky_of("spec", "--model", &m, sun)?;
    let mut grid = q.grid(sun.azimuth())?;
    grid = PixelGrid::sky_map(grid.projection, grid.orientation, SKY_CHECK_SIZE);
    let field = skymap::evaluate_fast(&s, grid);
    Ok(Response::json(200, &sky_json(&m, &s, &field)))
}

/// What `/api/sky` answers, from a field evaluated for it (or for a map: `X-Skylum-Sky`).
pub(super) fn sky_json(m: &Model, s: &Sky, field: &GridField) -> serde_json::Value {
    let sun = s.sun();
    let z = s.zenith();
    let (absolute, problem) = match s.absolute_scale() {
        AbsoluteScale::Absolute(_) => (true, None),
        AbsoluteScale::RelativeOnly => (false, None),
        AbsoluteScale::Invalid { reason, .. } => (false, Some(reason)),
    };
    let invalid = field
        .samples
        .iter()
        .flatten()
        .filter(|x| skymap::sample_is_invalid(x))
        .count();
    let pixels = field.samples.iter().flatten().count();
    let pr = Precision::DEFAULT;
    json!({
        "spec": m.spec(),
        "model": m.name(),
        "sun_zenith_deg": json_number(degrees(sun.zenith()), pr),
        "sun_azimuth_deg": json_number(degrees(sun.azimuth()), pr),
        "zenith_luminance": json_optional(z.luminance, pr),
        "zenith_x": json_optional(z.chromaticity.map(|c| c[0]), pr),
        "zenith_y": json_optional(z.chromaticity.map(|c| c[1]), pr),
        "absolute": absolute,
        "absolute_problem": problem,
        "invalid_fraction": json_number(invalid as f64 / pixels.max(1) as f64, pr),
        "invalid_pixels": invalid,
        "pixels": pixels,
        "diagnostics": diagnostics_json(&field.diagnostics),
    })
}

/// JSON as one ASCII line for a header field: every character past ASCII (and every control
/// character) as a `\uXXXX` escape, which JSON reads back as the same text.
pub fn ascii_json(v: &serde_json::Value) -> String {
    let text = serde_json::to_string(v).unwrap_or_default();
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_ascii() && !c.is_ascii_control() {
            out.push(c);
        } else {
            let mut buf = [0u16; 2];
            for u in c.encode_utf16(&mut buf) {
                out.push_str(&format!("\\u{u:04x}"));
            }
        }
    }
    out
}

/// Radians to degrees for output, rounded to 1e-9 deg (as the command line prints them).
pub(super) fn degrees(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

/// Evaluates `sky` on `grid` (or takes it from another request of the same redraw), giving up
/// (409) when the request is superseded.
pub(super) fn field(
    shared: &Fields,
    m: &Model,
    sky: &Sky,
    grid: PixelGrid,
    ticket: &Ticket,
) -> Result<Arc<GridField>, ApiError> {
    if !ticket.is_current() {
        return Err(ApiError::superseded());
    }
    shared
        .get_or_compute(&crate::fields::key(m, sky, &grid), || {
            skymap::evaluate_fast_while(sky, grid, &|| ticket.is_current())
        })
        .ok_or_else(ApiError::superseded)
}

/// The models of `keys` (query key, command-line option), each required.
pub(super) fn models_of(q: &Query, keys: &[(&str, &'static str)]) -> Result<Vec<Model>, ApiError> {
    keys.iter()
        .map(|(key, flag)| {
            let spec = q.need(key, "a model spec such as preetham:T=2.4 (see /api/models)")?;
            model(key, flag, spec)
        })
        .collect()
}

/// `/api/map.png?spec&<sun>&<map>[&bare][&download]` and
/// `/api/split.png?upper&lower&<sun>&<map>[&bare][&download]`.
pub(super) fn map_png(q: &Query, ticket: &Ticket, split: bool, shared: &Fields) -> ApiResult {
    let quantity = q.quantity()?;
    let specs: Vec<(&str, &'static str)> = if split {
        vec![("upper", "--model"), ("lower", "--lower")]
    } else {
        vec![("spec", "--model")]
    };
    let mut models = Vec::new();
    for (key, flag) in &specs {
        let spec = q.need(key, "a model spec such as preetham:T=2.4 (see /api/models)")?;
        models.push((key, *flag, model(key, flag, spec)?));
    }
    let sun = q.sun()?;
    let grid = q.grid(sun.azimuth())?;
    let bare = q.flag("bare")?;
    let download = q.flag("download")?;
    let mut skies = Vec::new();
    for (key, flag, m) in &models {
        let s = sky_of(key, flag, m, sun)?;
        if quantity == Quantity::Luminance {
            options::check_absolute(flag, m, &s).map_err(|e| {
                let mut err = ApiError::bad("scale", e.message);
                err.key = Some(key.to_string());
                err
            })?;
        }
        skies.push(s);
    }
    let t0 = Instant::now();
    let mut fields = Vec::new();
    for ((_, _, m), s) in models.iter().zip(&skies) {
        fields.push(field(shared, m, s, grid, ticket)?);
    }
    let eval_ms = t0.elapsed().as_secs_f64() * 1e3;
    let scale = scale_of(quantity);
    let t1 = Instant::now();
    let (png, counts) = if bare {
        let (rgba, counts) =
            skymap::bare_map(&fields[0], fields.get(1).map(|f| &**f), quantity, &scale);
        let png = skylum_render::canvas::encode_png(grid.width, grid.height, &rgba, true, true);
        (png, counts)
    } else {
        let title = skymap::map_title(
            &models[0].2.spec(),
            models.get(1).map(|m| m.2.spec()).as_deref(),
            sun.zenith(),
        );
        let (canvas, counts) = skymap::sky_map(
            &fields[0],
            fields.get(1).map(|f| &**f),
            quantity,
            &scale,
            &title,
        );
        (canvas.png_bytes(!download), counts)
    };
    let png = png.map_err(|e| ApiError::status(500, format!("encoding the PNG: {e}")))?;
    let draw_ms = t1.elapsed().as_secs_f64() * 1e3;
    let mut r = Response::new(200, "image/png", png);
    if !split {
        r = r.with_header(
            "X-Skylum-Sky",
            ascii_json(&sky_json(&models[0].2, &skies[0], &fields[0])),
        );
    }
    r = r
        .with_header("X-Skylum-Pixels", counts.sky.to_string())
        .with_header("X-Skylum-Invalid-Pixels", counts.invalid.to_string())
        .with_header(
            "Server-Timing",
            format!("eval;dur={eval_ms:.1}, draw;dur={draw_ms:.1}"),
        );
    if download {
        let name = if split { "split" } else { "map" };
        r = r.with_header(
            "Content-Disposition",
            format!("attachment; filename=\"skylum-{name}.png\""),
        );
    }
    Ok(r)
}

/// `/api/scale.json?scale=relative|absolute`: the shared legend.
pub(super) fn scale_json(q: &Query) -> ApiResult {
    if q.get("scale")? == Some("ratio") {
        let span = q.number("span", "span")?.unwrap_or(1.0);
        if !(span > 0.0 && span <= 3.0) {
            return Err(ApiError::bad(
                "span",
                format!("span {span}: expected 0 < span <= 3 decades"),
            ));
        }
        let d = skylum_render::scale::DivergingScale { span };
        let hex = |c: [u8; 3]| format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
        let stops: Vec<serde_json::Value> = (-8..=8)
            .map(|k| {
                let v = 10f64.powf(span * k as f64 / 8.0);
                json!([v, hex(d.rgb(v))])
            })
            .collect();
        return Ok(Response::json(
            200,
            &json!({
                "scale": "ratio",
                "unit": "a/b",
                "min": 10f64.powf(-span),
                "max": 10f64.powf(span),
                "log": true,
                "span": span,
                "stops": stops,
                "invalid": hex(d.rgb(f64::NAN)),
            }),
        ));
    }
    let quantity = q.quantity()?;
    let scale = scale_of(quantity);
    let hex = |c: [u8; 3]| format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
    let mut stops = Vec::new();
    for k in scale.lo..scale.hi {
        stops.push(json!([10f64.powi(k), hex(scale.colour_at(k, 0.0))]));
        stops.push(json!([10f64.powi(k + 1), hex(scale.colour_at(k, 1.0))]));
    }
    Ok(Response::json(
        200,
        &json!({
            "scale": match quantity { Quantity::RelativePercent => "relative", Quantity::Luminance => "absolute" },
            "unit": quantity.unit(),
            "min": 10f64.powi(scale.lo),
            "max": 10f64.powi(scale.hi),
            "log": true,
            "stops": stops,
            "invalid": hex(skylum_render::scale::INVALID),
            "below": hex(skylum_render::scale::BELOW),
            "outline": [hex(skymap::INVALID_OUTLINE[0]), hex(skymap::INVALID_OUTLINE[1])],
        }),
    ))
}

/// `/api/ratio.png?a&b&<sun>&<map>[&bare][&download]`: the map of a/b on `skylum compare
/// --map`'s diverging scale: absolute luminances with `scale=absolute` (both skies must have
/// one), else each sky relative to its own zenith. The span is in `X-Skylum-Ratio-Span`.
pub(super) fn ratio_png(q: &Query, ticket: &Ticket, shared: &Fields) -> ApiResult {
    let quantity = q.quantity()?;
    let models = models_of(q, &[("a", "--a"), ("b", "--b")])?;
    let sun = q.sun()?;
    let grid = q.grid(sun.azimuth())?;
    let (bare, download) = (q.flag("bare")?, q.flag("download")?);
    let keys = ["a", "b"];
    let flags = ["--a", "--b"];
    let mut skies = Vec::new();
    for ((m, key), flag) in models.iter().zip(keys).zip(flags) {
        let s = sky_of(key, flag, m, sun)?;
        if quantity == Quantity::Luminance {
            options::check_absolute(flag, m, &s).map_err(|e| {
                let mut err = ApiError::bad("scale", e.message);
                err.key = Some(key.to_string());
                err
            })?;
        }
        skies.push(s);
    }
    let t0 = Instant::now();
    let fa = field(shared, &models[0], &skies[0], grid, ticket)?;
    let fb = field(shared, &models[1], &skies[1], grid, ticket)?;
    let eval_ms = t0.elapsed().as_secs_f64() * 1e3;
    let cq = if quantity == Quantity::Luminance {
        skylum::compare::Quantity::Absolute
    } else {
        skylum::compare::Quantity::Zenith
    };
    let relative = cq == skylum::compare::Quantity::Zenith;
    let t1 = Instant::now();
    let (png, span, invalid) = if bare {
        let (rgba, scale, invalid) = measured_maps::bare_ratio_map(&fa, &fb, relative, 1.0);
        let png = skylum_render::canvas::encode_png(grid.width, grid.height, &rgba, true, true);
        (png, scale.span, invalid)
    } else {
        let title =
            measured_maps::ratio_title(&models[0].spec(), &models[1].spec(), cq, 1.0, sun.zenith());
        let (canvas, scale, invalid) = measured_maps::ratio_map(&fa, &fb, relative, 1.0, &title);
        (canvas.png_bytes(!download), scale.span, invalid)
    };
    let png = png.map_err(|e| ApiError::status(500, format!("encoding the PNG: {e}")))?;
    let draw_ms = t1.elapsed().as_secs_f64() * 1e3;
    let r = Response::new(200, "image/png", png)
        .with_header("X-Skylum-Ratio-Span", span.to_string())
        .with_header("X-Skylum-Invalid-Pixels", invalid.to_string())
        .with_header(
            "Server-Timing",
            format!("eval;dur={eval_ms:.1}, draw;dur={draw_ms:.1}"),
        );
    Ok(if download {
        r.with_header(
            "Content-Disposition",
            "attachment; filename=\"skylum-ratio.png\"",
        )
    } else {
        r
    })
}

/// The JSON of a value that may not exist: `null` for none and for a non-finite one (a plot
/// has nothing to draw there).
pub(super) fn plot_number(v: Option<f64>) -> serde_json::Value {
    match v {
        Some(v) if v.is_finite() => json_number(v, Precision::DEFAULT),
        _ => serde_json::Value::Null,
    }
}

/// The skies of `spec=` (1..=[`MAX_SKIES`]).
pub(super) fn skies_of(q: &Query, sun: Sun) -> Result<Vec<(Model, Sky)>, ApiError> {
    let specs = q.all("spec");
    if specs.is_empty() || specs.len() > MAX_SKIES {
        return Err(ApiError::bad(
            "spec",
            format!(
                "spec is given {} times: give 1..={MAX_SKIES} skies",
                specs.len()
            ),
        ));
    }
    specs
        .iter()
        .map(|spec| {
            let m = model("spec", "--model", spec)?;
            let s = sky_of("spec", "--model", &m, sun)?;
            Ok((m, s))
        })
        .collect()
}

/// `/api/cut.json?spec=S1&spec=S2...&<sun>` and `/api/cut.csv?...`: the solar-vertical cut of
/// every sky (Fig. 3's angle convention, every 0.5 deg), with the measured capture's samples on
/// its solar vertical.
pub(super) fn cut(
    q: &Query,
    measured: Option<&skylum::measured::MeasuredSky>,
    csv: bool,
) -> ApiResult {
    let sun = q.sun()?;
    let skies = skies_of(q, sun)?;
    let cut = measured_maps::solar_vertical_directions(sun);
    let samples: Vec<Vec<skylum::sample::SkySample>> = skies
        .iter()
        .map(|(_, s)| cut.iter().map(|(_, d)| s.sample(d)).collect())
        .collect();
    if csv {
        let mut header = vec![
            "angle_deg".to_string(),
            "zenith_deg".to_string(),
            "azimuth_deg".to_string(),
        ];
        for (m, _) in &skies {
            header.push(format!("luminance_cd_m2 {}", m.spec()));
            header.push(format!("relative {}", m.spec()));
        }
        let pr = Precision::DEFAULT;
        let rows = cut.iter().enumerate().map(|(k, (a, d))| {
            let mut row = vec![
                format_number(*a, pr),
                format_number(d.zenith().to_degrees(), pr),
                format_number(d.azimuth().to_degrees(), pr),
            ];
            for s in &samples {
                row.push(format_optional(s[k].luminance, pr));
                row.push(format_number(s[k].relative, pr));
            }
            row
        });
        let text = skylum_render::output::csv_table(&header, rows)
            .map_err(|e| ApiError::status(500, format!("writing the CSV: {e}")))?;
        return Ok(
            Response::new(200, "text/csv; charset=utf-8", text.into_bytes()).with_header(
                "Content-Disposition",
                "attachment; filename=\"skylum-cut.csv\"",
            ),
        );
    }
    let series: Vec<serde_json::Value> = skies
        .iter()
        .zip(&samples)
        .map(|((m, s), smp)| {
            let mut log = skylum::diagnostics::DiagnosticLog::new();
            log.extend(s.diagnostics());
            for ((_, d), x) in cut.iter().zip(smp) {
                log.extend(skylum::diagnostics::check_sample(s.name(), d, x));
            }
            json!({
                "spec": m.spec(),
                "absolute": s.zenith().luminance.is_some(),
                "luminance": smp.iter().map(|x| plot_number(x.luminance)).collect::<Vec<_>>(),
                "relative": smp.iter().map(|x| plot_number(Some(x.relative))).collect::<Vec<_>>(),
                "diagnostics": diagnostics_json(&log),
            })
        })
        .collect();
    let measured_points: Vec<serde_json::Value> = measured
        .map(measured_maps::measured_cut_points)
        .unwrap_or_default()
        .into_iter()
        .map(|(a, l)| json!({ "angle_deg": a, "luminance": l }))
        .collect();
    Ok(Response::json(
        200,
        &json!({
            "angle_deg": cut.iter().map(|(a, _)| *a).collect::<Vec<_>>(),
            "sun_zenith_deg": json_number(degrees(sun.zenith()), Precision::DEFAULT),
            "sun_azimuth_deg": json_number(degrees(sun.azimuth()), Precision::DEFAULT),
            "series": series,
            "measured": measured_points,
            "measured_sun_zenith_deg": plot_number(
                measured.and_then(|m| m.sun).map(|s| degrees(s.zenith()))
            ),
        }),
    ))
}

/// `/api/eval.json?spec=S1...&<sun>&zenith_deg&azimuth_deg[&precision][&spectral]`: every sky in
/// one direction (with `spectral=450,550,650` or `380..780:10` also its spectral radiance,
/// W m^-2 sr^-1 nm^-1, for models with spectra; `precision=full|DIGITS` as `--precision`), the
/// numbers `skylum eval` prints.
pub(super) fn eval_json(q: &Query) -> ApiResult {
    let sun = q.sun()?;
    let skies = skies_of(q, sun)?;
    let z = q
        .number("zenith_deg", "zenith_deg")?
        .ok_or_else(|| ApiError::bad("zenith_deg", "zenith_deg is needed: 0..=90"))?;
    let a = q
        .number("azimuth_deg", "azimuth_deg")?
        .ok_or_else(|| ApiError::bad("azimuth_deg", "azimuth_deg is needed"))?;
    let d = skylum::angles::SkyDirection::from_degrees(z, a)
        .map_err(|e| ApiError::bad("zenith_deg", format!("zenith_deg {z}: {e}")))?;
    let pr = match q.get("precision")? {
        None => Precision::DEFAULT,
        Some(t) => skylum_render::options::precision(t)
            .map_err(|e| ApiError::bad("precision", format!("precision {e}")))?,
    };
    let nms = match q.get("spectral")? {
        None => None,
        Some(t) => Some(
            skylum_render::options::wavelengths("spectral", t)
                .map_err(|e| ApiError::bad("spectral", e.message))?,
        ),
    };
    let mut values: Vec<serde_json::Value> = Vec::with_capacity(skies.len());
    for (m, s) in &skies {
        // Through the bulk path, as `skylum eval` and Python evaluate: the same bits.
        let x = skylum_render::skymap::bulk_samples(s, &[d]).0[0];
        let mut v = json!({
            "spec": m.spec(),
            "luminance": json_optional(x.luminance, pr),
            "relative": json_number(x.relative, pr),
            "x": json_optional(x.chromaticity.map(|c| c[0]), pr),
            "y": json_optional(x.chromaticity.map(|c| c[1]), pr),
        });
        if let Some(nms) = &nms {
            // The one path of every front end: the model's own spectra, or an error naming it.
            let l = s
                .spectral_radiance(&d, nms)
                .map_err(|e| ApiError::bad("spectral", format!("spectral: {e}")))?;
            v["spectral"] = l.iter().map(|&l| json_number(l, pr)).collect();
        }
        values.push(v);
    }
    Ok(Response::json(
        200,
        &json!({
            "zenith_deg": z,
            "azimuth_deg": a,
            "gamma_deg": json_number(sun.gamma_to(&d).0.to_degrees(), pr),
            "values": values,
        }),
    ))
}

/// `/api/map.csv?spec&<sun>&<map>`: every sky pixel's direction and values, in the columns
/// `skylum eval` writes (size at most [`MAX_CSV_SIZE`]).
pub(super) fn map_csv(q: &Query, ticket: &Ticket) -> ApiResult {
    let [m] = <[Model; 1]>::try_from(models_of(q, &[("spec", "--model")])?)
        .map_err(|_| ApiError::bad("spec", "one spec"))?;
    let sun = q.sun()?;
    let grid = q.grid(sun.azimuth())?;
    let size = q.integer("size", "--size")?.unwrap_or(DEFAULT_SIZE);
    if size > MAX_CSV_SIZE {
        return Err(ApiError::bad(
            "size",
            format!("--size {size}: at most {MAX_CSV_SIZE} pixels for the CSV"),
        ));
    }
    let s = sky_of("spec", "--model", &m, sun)?;
    let mut dirs = Vec::new();
    for j in 0..grid.height {
        if !ticket.is_current() {
            return Err(ApiError::superseded());
        }
        for i in 0..grid.width {
            if let Some(d) = grid.direction(i, j) {
                dirs.push(d);
            }
        }
    }
    let (samples, _) = skymap::bulk_samples(&s, &dirs);
    let pr = Precision::DEFAULT;
    let mut w = skylum_render::output::CsvWriter::new(
        Vec::with_capacity(dirs.len() * 80),
        &skylum_render::output::EVAL_COLUMNS,
    )
    .map_err(|e| ApiError::status(500, format!("writing the CSV: {e}")))?;
    for (d, x) in dirs.iter().zip(&samples) {
        let row = skylum_render::output::eval_row(
            sun,
            d.zenith().to_degrees(),
            d.azimuth().to_degrees(),
            d,
            x,
            pr,
        );
        w.row(row.iter())
            .map_err(|e| ApiError::status(500, format!("writing the CSV: {e}")))?;
    }
    let bytes = w
        .finish()
        .map_err(|e| ApiError::status(500, format!("writing the CSV: {e}")))?;
    Ok(
        Response::new(200, "text/csv; charset=utf-8", bytes).with_header(
            "Content-Disposition",
            "attachment; filename=\"skylum-map.csv\"",
        ),
    )
}

/// `/api/envmap.exr?spec&<sun>[&width]`: the sky as `skylum envmap` writes it at its defaults
/// (equirectangular `width x width/2`, black ground, D65 white, linear sRGB, RLE; radiance for a
/// sky with an absolute scale, relative units for one without).
pub(super) fn envmap_exr(q: &Query, ticket: &Ticket) -> ApiResult {
    use skylum_render::envmap::{
        write_exr_to, Compression, Encoding, EnvMapOptions, EnvMapRenderer, Ground, Layout, Units,
    };
    let [m] = <[Model; 1]>::try_from(models_of(q, &[("spec", "--model")])?)
        .map_err(|_| ApiError::bad("spec", "one spec"))?;
    let sun = q.sun()?;
    let width = q.integer("width", "--size")?.unwrap_or(DEFAULT_EXR_WIDTH);
    options::map_size("--size", width, 2, MAX_EXR_WIDTH)
        .map_err(|e| ApiError::bad("width", e.message))?;
    let s = sky_of("spec", "--model", &m, sun)?;
    let defaults = |e: String| ApiError::status(500, format!("the envmap defaults: {e}"));
    let opts = EnvMapOptions {
        layout: Layout::Equirect,
        width,
        height: width / 2,
        ground: Ground::parse("black").map_err(defaults)?,
        white: skylum::colour::White::parse("D65").map_err(|e| defaults(e.to_string()))?,
        units: Units::default_for(&s),
        encoding: Encoding::default(),
        include_sky: true,
    };
    let spec = m.spec();
    let renderer = EnvMapRenderer::new(&s, &spec, None, &opts)
        .map_err(|e| ApiError::bad("spec", format!("--model {spec}: {e}")))?;
    if !ticket.is_current() {
        return Err(ApiError::superseded());
    }
    let mut out = std::io::Cursor::new(Vec::new());
    write_exr_to(&renderer, &mut out, Compression::default(), |_, _| {})
        .map_err(|e| ApiError::bad("spec", format!("--model {spec}: {e}")))?;
    Ok(
        Response::new(200, "image/x-exr", out.into_inner()).with_header(
            "Content-Disposition",
            "attachment; filename=\"skylum-sky.exr\"",
        ),
    )
}
