//! The sheets: Figs. 4-7 of the review, and beyond it Preetham, Hosek-Wilkie, the physical sky
//! and the CIE clear skies side by side.

use super::*;

pub(super) struct SheetSpec {
    pub(super) id: &'static str,
    pub(super) stem: &'static str,
    pub(super) title: String,
    pub(super) caption: String,
    pub(super) quantity: Quantity,
    pub(super) row_labels: Vec<String>,
    /// What the halves of a split circle show (upper, lower), for diagnostics and the CSV.
    pub(super) half_labels: (String, String),
    /// Per row: (upper model, lower model), evaluated at each sun zenith.
    pub(super) rows: Vec<(Model, Option<Model>)>,
}

/// A sheet computed but not yet drawn (its colour scale is chosen over its group).
pub(super) struct SheetData {
    spec: SheetSpec,
    sheet: Sheet,
    table: CsvTable,
    diagnostics: Vec<String>,
}

pub(super) fn compute_sheet(
    opts: &FigureOptions,
    spec: SheetSpec,
    tick: &(dyn Fn() + Sync),
) -> Result<SheetData, RenderError> {
    let g = grid(opts);
    let dirs = csv_directions();
    let mut table = CsvTable::new(&[
        "row",
        "sun_zenith_deg",
        "half",
        "model",
        "zenith_deg",
        "azimuth_from_sun_deg",
        "luminance_cd_m2",
        "relative_to_zenith_ratio",
    ]);
    let mut diags = DiagLines::default();
    let mut cells = Vec::new();
    for (label, (upper, lower)) in spec.row_labels.iter().zip(&spec.rows) {
        let mut row = Vec::new();
        for &sz in &opts.sun_zeniths_deg {
            let mut fields: Vec<ValueField> = Vec::new();
            for (half, m) in [
                (&spec.half_labels.0, Some(upper)),
                (&spec.half_labels.1, lower.as_ref()),
            ] {
                let Some(m) = m else { continue };
                let sky: Sky = m.sky(sun(sz)).map_err(|e| RenderError {
                    message: format!("{} ({label}, sun zenith {sz} deg): {e}", spec.id),
                })?;
                let spec_text = m.spec();
                for d in &dirs {
                    let smp = sky.sample(d);
                    table.row(&[
                        V::S(label),
                        V::F(sz),
                        V::S(half),
                        V::S(&spec_text),
                        V::F(d.zenith().to_degrees().round()),
                        V::F(d.azimuth().to_degrees().round()),
                        V::O(smp.luminance),
                        V::F(smp.relative),
                    ]);
                }
                let field: GridField = skymap::evaluate(&sky, g);
                let sky_name = if lower.is_some() {
                    format!("{label}, {half}")
                } else {
                    label.clone()
                };
                diags.add(&sky_name, sz, &field.diagnostics);
                fields.push(ValueField::of(&field, spec.quantity));
                tick();
            }
            let lower_f = if fields.len() > 1 { fields.pop() } else { None };
            let Some(upper_f) = fields.pop() else {
                continue;
            };
            row.push(Cell {
                upper: upper_f,
                lower: lower_f,
            });
        }
        cells.push(row);
    }
    let sheet = Sheet {
        title: spec.title.clone(),
        row_labels: spec.row_labels.clone(),
        column_labels: opts
            .sun_zeniths_deg
            .iter()
            .map(|z| format!("theta_s = {z}"))
            .collect(),
        cells,
        quantity: spec.quantity,
    };
    Ok(SheetData {
        spec,
        sheet,
        table,
        diagnostics: diags.lines(),
    })
}

/// Draws a group of sheets with one colour scale, the smallest that holds every value of all
/// of them (so that the same colour means the same value on every sheet of the group).
pub(super) fn finish_group<const N: usize>(
    out: &Path,
    opts: &FigureOptions,
    group: [Result<SheetData, RenderError>; N],
    what: &str,
) -> Result<[Figure; N], RenderError> {
    let mut data = Vec::with_capacity(N);
    for d in group {
        data.push(d?);
    }
    let scale = Sheet::common_scale(data.iter().map(|d| &d.sheet));
    let members: Vec<String> = data.iter().map(|d| d.spec.id.to_string()).collect();
    let figs = data
        .into_iter()
        .map(|d| finish_sheet(out, opts, d, &scale, what, &members))
        .collect::<Result<Vec<_>, _>>()?;
    figs.try_into()
        .map_err(|_| RenderError::at(out, "sheet group of the wrong size"))
}

pub(super) fn finish_sheet(
    out: &Path,
    opts: &FigureOptions,
    mut data: SheetData,
    scale: &DecadeScale,
    what: &str,
    members: &[String],
) -> Result<Figure, RenderError> {
    let spec = data.spec;
    let png = out.join(format!("{}.png", spec.stem));
    let csv = out.join(format!("{}.csv", spec.stem));
    let (canvas, counts): (Canvas, MapCounts) = data.sheet.draw(scale);
    canvas.save_png(&png)?;
    data.table.save(&csv)?;
    Ok(Figure {
        id: spec.id.into(),
        title: spec.title,
        image: png,
        files: vec![csv.clone()],
        caption: format!(
            "{} {} projection, sun on the right horizon, looking up; circles {} px; columns: sun \
             zenith {} deg; logarithmic decade scale {} from 10^{} to 10^{}, the one scale of \
             every {what} sheet ({}), so equal colours are equal values across them; {}. The CSV \
             holds every circle's values at zenith 0..90 deg step 5 and azimuth from the sun \
             0..180 deg step 10.",
            spec.caption,
            opts.projection.name(),
            opts.circle_px,
            fmt_list(&opts.sun_zeniths_deg),
            spec.quantity.unit(),
            scale.lo,
            scale.hi,
            members.join(", "),
            counts.caption()
        ),
        size: (canvas.width, canvas.height),
        diagnostics: data.diagnostics,
        warnings: data.table.warning(&csv, "").into_iter().collect(),
        table_html: None,
    })
}

pub(super) fn cie_row_label(t: &CieType) -> String {
    format!("type {} ({})", t.number, t.group_label())
}

pub(super) fn fig4_spec() -> SheetSpec {
    let types = &skylum::models::cie::CIE_TYPES;
    SheetSpec {
        id: "fig4",
        stem: "fig4-cie-relative",
        title: "Fig. 4: the 16 CIE 2003 standard general skies, relative luminance".into(),
        caption: "Relative luminance (percent of the zenith) of the 16 CIE 2003 / ISO 15469 \
                  standard general skies, one row per type (16: Moon & Spencer)."
            .into(),
        quantity: Quantity::RelativePercent,
        row_labels: types.iter().map(cie_row_label).collect(),
        half_labels: ("whole".into(), String::new()),
        rows: types
            .iter()
            .map(|t| (Model::Cie(cie(t.number, ZenithSource::Relative)), None))
            .collect(),
    }
}

pub(super) fn fig5_spec(opts: &FigureOptions) -> SheetSpec {
    let types = &skylum::models::cie::CIE_TYPES[..15];
    let (lo, hi) = opts.cie_dv_ev;
    SheetSpec {
        id: "fig5",
        stem: "fig5-cie-absolute",
        title: format!(
            "Fig. 5: CIE skies 1-15, absolute luminance (upper: Dv/Ev = {hi}, lower: {lo})"
        ),
        caption: format!(
            "Absolute luminance (cd/m^2) of CIE types 1-15; the zenith luminance is Kittler & \
             Darula's eq. 12 with Dv/Ev = {hi} in each upper half (maximum) and {lo} in each \
             lower half (minimum) (option --cie-dv-ev {lo}..{hi}). {KD06_NOTE} Several of the \
             eq. 12 coefficients are themselves not sourced, see `skylum cie-types`."
        ),
        quantity: Quantity::Luminance,
        row_labels: types.iter().map(cie_row_label).collect(),
        half_labels: (
            format!("upper half (Dv/Ev = {hi})"),
            format!("lower half (Dv/Ev = {lo})"),
        ),
        rows: types
            .iter()
            .map(|t| {
                (
                    Model::Cie(cie(t.number, ZenithSource::DiffuseRatio(hi))),
                    Some(Model::Cie(cie(t.number, ZenithSource::DiffuseRatio(lo)))),
                )
            })
            .collect(),
    }
}

pub(super) fn fig67_spec(opts: &FigureOptions, absolute: bool) -> SheetSpec {
    let (id, stem, what, quantity) = if absolute {
        (
            "fig7",
            "fig7-preetham-absolute",
            "absolute luminance (cd/m^2)",
            Quantity::Luminance,
        )
    } else {
        (
            "fig6",
            "fig6-preetham-relative",
            "relative luminance (percent of the zenith)",
            Quantity::RelativePercent,
        )
    };
    SheetSpec {
        id,
        stem,
        title: format!(
            "Fig. {}: Preetham, {what}; upper eq. (4), lower eq. (5)",
            if absolute { 7 } else { 6 }
        ),
        caption: format!(
            "Preetham et al. (1999) {what}, one row per turbidity T = {} (paper coefficients); \
             each upper half uses the Perez function eq. (4) as published, each lower half the \
             review's trial variant with the CIE form eq. (5).",
            fmt_list(&opts.turbidities)
        ),
        quantity,
        row_labels: opts
            .turbidities
            .iter()
            .map(|t| format!("T = {t}"))
            .collect(),
        half_labels: (
            "upper half (eq. 4)".into(),
            "lower half (eq. 5, CIE form)".into(),
        ),
        rows: opts
            .turbidities
            .iter()
            .map(|&t| {
                (
                    Model::Preetham(preetham(t, PerezForm::Original)),
                    Some(Model::Preetham(preetham(t, PerezForm::Cie2003))),
                )
            })
            .collect(),
    }
}

// ---------------------------------------------------------------------------------------------
// Beyond the review: Preetham, Hosek-Wilkie and the CIE clear sky side by side.

/// The rows of the model sheets, `(label, model)`: one more model is one more entry here (its
/// count goes into [`models_sheet_sizes`] through this same list). A model that cannot be built
/// (e.g. Hosek-Wilkie without the `hosek` feature) is left out with a note.
pub(super) fn models_rows(opts: &FigureOptions, absolute: bool) -> (Vec<(String, Model)>, String) {
    let t = opts.models_turbidity;
    let al = opts.hosek_albedo;
    let (lo, hi) = opts.cie_dv_ev;
    let mut rows: Vec<(String, Model)> = vec![(
        format!("Preetham T = {t}"),
        Model::Preetham(preetham(t, PerezForm::Original)),
    )];
    let mut note = String::new();
    match Model::parse(&format!("hosek:T={t},albedo={al}")) {
        Ok(m) => rows.push((format!("Hosek-Wilkie T = {t}"), m)),
        Err(e) => note = format!(" Hosek-Wilkie is not shown: {e}."),
    }
    match Model::parse(&format!("physical:T={t},albedo={al}")) {
        Ok(m) => rows.push((format!("physical T = {t}"), m)),
        Err(e) => note.push_str(&format!(" The physical sky is not shown: {e}.")),
    }
    match Model::parse(&format!("physical-fast:T={t},albedo={al}")) {
        Ok(m) => rows.push((format!("physical-fast T = {t}"), m)),
        Err(e) => note.push_str(&format!(" physical-fast is not shown: {e}.")),
    }
    if absolute {
        rows.push((
            format!("CIE 12, Dv/Ev {hi}"),
            Model::Cie(cie(12, ZenithSource::DiffuseRatio(hi))),
        ));
        rows.push((
            format!("CIE 12, Dv/Ev {lo}"),
            Model::Cie(cie(12, ZenithSource::DiffuseRatio(lo))),
        ));
        rows.push((
            format!("CIE 13, Dv/Ev {hi}"),
            Model::Cie(cie(13, ZenithSource::DiffuseRatio(hi))),
        ));
    } else {
        rows.push((
            "CIE 12 (V-4)".into(),
            Model::Cie(cie(12, ZenithSource::Relative)),
        ));
        rows.push((
            "CIE 13 (V-5)".into(),
            Model::Cie(cie(13, ZenithSource::Relative)),
        ));
    }
    (rows, note)
}

/// The sheet with the tables of each physical atmosphere in it precomputed once
/// ([`skylum::models::physical::Physical::precompute`]) and kept in `memo` for the next sheet:
/// one precomputation for every sun of both model sheets instead of a solve per sun.
pub(super) fn with_physical_tables(
    mut spec: SheetSpec,
    memo: &mut Vec<Arc<Tables>>,
) -> Result<SheetSpec, RenderError> {
    for (m, _) in &mut spec.rows {
        let Model::Physical(p) = m else { continue };
        if p.has_tables() {
            continue;
        }
        let key = p.table_key();
        let tables = match memo.iter().find(|t| t.key() == key) {
            Some(t) => t.clone(),
            None => {
                let t = Arc::new(p.precompute(&mut |_, _| {}));
                memo.push(t.clone());
                t
            }
        };
        *p = p.clone().with_tables(tables).map_err(|e| RenderError {
            message: format!("{}: {e}", spec.id),
        })?;
    }
    Ok(spec)
}

/// Rows of the relative and the absolute model sheet.
pub(super) fn models_sheet_sizes() -> (usize, usize) {
    let o = FigureOptions::default();
    (
        models_rows(&o, false).0.len(),
        models_rows(&o, true).0.len(),
    )
}

pub(super) fn models_spec(opts: &FigureOptions, absolute: bool) -> SheetSpec {
    let t = opts.models_turbidity;
    let al = opts.hosek_albedo;
    let (lo, hi) = opts.cie_dv_ev;
    let (rows, note) = models_rows(opts, absolute);
    let (id, stem, quantity, what) = if absolute {
        (
            "models-absolute",
            "models-absolute",
            Quantity::Luminance,
            "absolute luminance (cd/m^2)",
        )
    } else {
        (
            "models-relative",
            "models-relative",
            Quantity::RelativePercent,
            "relative luminance (percent of the zenith)",
        )
    };
    SheetSpec {
        id,
        stem,
        title: format!(
            "Preetham, Hosek-Wilkie, the physical sky, physical-fast and the CIE clear skies, {what}"
        ),
        caption: format!(
            "Beyond the review: the model that replaced Preetham's in rendering (Hosek & \
             Wilkie 2012, built to answer the review's findings; the CIE XYZ data of its \
             reference implementation v1.4a, luminance = 683 Y) and skylum's physically based spectral sky \
             (multiple scattering solved to convergence, its aerosol optical depth at 550 nm \
             (T - 1) times Rayleigh's, other parameters at their defaults, its tables \
             precomputed once for all suns) and physical-fast (the model fitted to it, the same \
             parameters) next to Preetham at the same turbidity T = {t} (option \
             --models-turbidity; ground albedo {al} for Hosek-Wilkie and the physical skies, \
             --hosek-albedo) and the CIE clear skies 12 and 13{}.{note}",
            if absolute {
                format!(" with Kittler & Darula eq. 12 at Dv/Ev = {lo}..{hi}")
            } else {
                String::new()
            }
        ),
        quantity,
        row_labels: rows.iter().map(|(l, _)| l.clone()).collect(),
        half_labels: ("whole".into(), String::new()),
        rows: rows.into_iter().map(|(_, m)| (m, None)).collect(),
    }
}
