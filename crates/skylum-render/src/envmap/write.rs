//! Writing a map in strips: OpenEXR (the header written by skylum, attributes in name order,
//! chunks in increasing y) and Radiance HDR (RGBE), with bounded memory.

use super::*;

/// Rows per task of the streaming writers (16, or one 32-line PIZ block).
pub(super) fn task_rows(lines_per_block: usize) -> usize {
    lines_per_block * (16 / lines_per_block).max(1)
}

/// Rows per strip: as many tasks as fit in [`STRIP_PIXELS`], at least one.
pub(super) fn strip_rows(width: usize, task_rows: usize) -> usize {
    task_rows * (STRIP_PIXELS / (width * task_rows)).max(1)
}

/// Bytes a pixel of a task in progress holds at most: the pixel (12), the sky's bulk value (32),
/// its planar copy for the encoder (12) and the compressor's working copy (12).
pub const TASK_BYTES_PER_PIXEL: u64 = 68;

/// The memory the streaming writers ([`write_exr`], [`write_hdr`] over an [`EnvMapRenderer`])
/// need for a map of `width x height`, bytes: the encoded bytes of one strip ([`STRIP_PIXELS`],
/// or 16-32 full rows when the map is wider; at most 12 bytes a pixel, the `exr` crate storing a
/// block uncompressed when compression would not make it smaller), the tasks in progress (one
/// per thread, [`TASK_BYTES_PER_PIXEL`]), the row angles and the offset table. It does not grow
/// with the height.
pub fn streaming_memory_bytes(width: usize, height: usize, compression: Compression) -> u64 {
    streaming_memory_bytes_spectral(width, height, compression, 0)
}

/// [`streaming_memory_bytes`] for a map with `bands` spectral channels besides its RGB: 4 more
/// bytes a pixel of a strip per band, and 12 more a pixel of a task in progress (the values, their
/// planar copy, the compressor's).
pub fn streaming_memory_bytes_spectral(
    width: usize,
    height: usize,
    compression: Compression,
    bands: usize,
) -> u64 {
    let task = task_rows(compression.lines_per_block());
    let rows = strip_rows(width.max(1), task).min(height);
    let threads = rayon::current_num_threads().min(rows.div_ceil(task)).max(1);
    let strip = (rows * width) as u64 * (12 + 4 * bands as u64);
    let tasks =
        (threads * task.min(height) * width) as u64 * (TASK_BYTES_PER_PIXEL + 12 * bands as u64);
    strip + tasks + 8 * (width + 2 * height) as u64 + (1 << 20)
}

/// Renders `src` in strips of about [`STRIP_PIXELS`] pixels, each strip cut into tasks of
/// `task_rows` rows done in parallel by `work(rows, pixels)`; the results come back in row order
/// to `sink`, strip by strip, so that memory stays bounded. `progress(rows done, height)` after
/// each strip.
pub(super) fn stream_rows<T: Send>(
    src: &dyn PixelRows,
    task_rows: usize,
    work: impl Fn(Range<usize>, &[[f32; 3]], &[f32]) -> Result<T, EnvMapError> + Sync,
    mut sink: impl FnMut(T) -> Result<(), EnvMapError>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let (w, h) = (src.width(), src.height());
    let tasks_per_strip = strip_rows(w, task_rows) / task_rows;
    let tasks: Vec<Range<usize>> = (0..h)
        .step_by(task_rows)
        .map(|j| j..(j + task_rows).min(h))
        .collect();
    let mut log = DiagnosticLog::new();
    for strip in tasks.chunks(tasks_per_strip) {
        let done: Vec<Result<(T, DiagnosticLog), EnvMapError>> = strip
            .par_iter()
            .map(|rows| {
                let mut px = vec![[0f32; 3]; rows.len() * w];
                let l = src.rows(rows.clone(), &mut px)?;
                let nb = src.spectral_channels().len();
                let mut spec = vec![0f32; rows.len() * w * nb];
                if nb > 0 {
                    src.spectral_rows(rows.clone(), &mut spec)?;
                }
                Ok((work(rows.clone(), &px, &spec)?, l))
            })
            .collect();
        for d in done {
            let (t, l) = d?;
            log.merge(l);
            sink(t)?;
        }
        progress(strip.last().map_or(h, |r| r.end), h);
    }
    Ok(log)
}

/// Writes an OpenEXR file (single part, scan lines, increasing y): 32-bit float `B`, `G`, `R`
/// channels (and the spectral channels of [`PixelRows::spectral_channels`], with the attributes
/// `spectralLayoutVersion` and `emissiveUnits` of Fichet et al. 2021, [`Spectral`]), the
/// encoding's primaries in the standard `chromaticities` attribute, every metadata
/// entry as a `string` attribute `skylum.NAME`, pixel data with `compression`. Rows are rendered
/// and compressed in parallel, strip by strip ([`STRIP_PIXELS`]); `progress(rows, height)` after
/// each strip. Returns the findings about the directions (for an [`EnvMapRenderer`]).
///
/// Reproducible: the header is built here with its attributes in name order (the order the
/// OpenEXR library writes, its header being a sorted map) and the chunks in increasing y, so the
/// same map gives the same bytes. The file appears atomically ([`write_atomically`]); a map with
/// a non-finite pixel is refused and leaves nothing behind.
pub fn write_exr(
    src: &dyn PixelRows,
    path: &Path,
    compression: Compression,
    mut progress: impl FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let mut outcome: Option<Result<DiagnosticLog, EnvMapError>> = None;
    let written = write_atomically(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        match write_exr_to(src, &mut out, compression, &mut progress) {
            Ok(log) => {
                outcome = Some(Ok(log));
                Ok(())
            }
            Err(EnvMapError::Invalid(m)) => Err(m),
            Err(e) => {
                let m = e.to_string();
                outcome = Some(Err(e));
                Err(m)
            }
        }
    });
    finish(written, outcome)
}

/// [`write_exr`] into any seekable writer: a file, or memory (`std::io::Cursor<Vec<u8>>`, as
/// the viewer's download does), with the same bytes. Nothing is made atomic here: a caller
/// writing a file should use [`write_exr`].
pub fn write_exr_to<W: Write + Seek>(
    src: &dyn PixelRows,
    out: &mut W,
    compression: Compression,
    mut progress: impl FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let (w, h) = (src.width(), src.height());
    let lpb = compression.lines_per_block();
    let blocks = h.div_ceil(lpb);
    let header = exr_header(src, compression);
    let spectral = src.spectral_channels();
    let nb = spectral.len();
    let names: Vec<&str> = ["B", "G", "R"]
        .into_iter()
        .chain(spectral.iter().map(|c| c.0.as_str()))
        .collect();
    // The exr crate's description of the layer, for its compressors.
    let exr_header = exr::meta::header::Header::new(
        exr::meta::attribute::Text::from("skylum"),
        (w, h),
        names
            .iter()
            .map(|&n| {
                exr::meta::attribute::ChannelDescription::new(
                    n,
                    exr::meta::attribute::SampleType::F32,
                    false,
                )
            })
            .collect(),
    )
    .with_encoding(
        compression.exr(),
        exr::meta::BlockDescription::ScanLines,
        exr::meta::attribute::LineOrder::Increasing,
    );
    // A task: 16 (or 32) rows, one or more chunks.
    let task_rows = task_rows(lpb);
    type Uniform = Vec<(([u32; 3], usize), Arc<Vec<u8>>)>;
    let uniform: Mutex<Uniform> = Mutex::new(Vec::new());
    let io = |e: std::io::Error| EnvMapError::Invalid(e.to_string());
    out.write_all(&header).map_err(io)?;
    out.write_all(&vec![0u8; 8 * blocks]).map_err(io)?;
    let mut offsets: Vec<u64> = Vec::with_capacity(blocks);
    let mut pos = (header.len() + 8 * blocks) as u64;
    let log = stream_rows(
        src,
        task_rows,
        |rows, px, spec| {
            let mut chunks = Vec::new();
            for y0 in rows.clone().step_by(lpb) {
                let y1 = (y0 + lpb).min(rows.end);
                let part = &px[(y0 - rows.start) * w..(y1 - rows.start) * w];
                let spart = &spec[(y0 - rows.start) * w * nb..(y1 - rows.start) * w * nb];
                let encode = || -> Result<Arc<Vec<u8>>, EnvMapError> {
                    if nb > 0 {
                        let le = planar_spectral(part, spart, w, nb, false);
                        return Ok(Arc::new(match compression {
                            Compression::None => le,
                            c => {
                                let section = exr::meta::attribute::IntegerBounds::new(
                                    (0, y0 as i32),
                                    (w, y1 - y0),
                                );
                                c.exr()
                                    .compress_image_section_to_le(
                                        &exr_header,
                                        planar_spectral(part, spart, w, nb, true),
                                        section,
                                    )
                                    .map_err(|e| {
                                        EnvMapError::Invalid(format!("EXR compression: {e}"))
                                    })?
                            }
                        }));
                    }
                    Ok(Arc::new(match compression {
                        Compression::None => planar_le(part, w),
                        c => {
                            let section = exr::meta::attribute::IntegerBounds::new(
                                (0, y0 as i32),
                                (w, y1 - y0),
                            );
                            c.exr()
                                .compress_image_section_to_le(
                                    &exr_header,
                                    planar_native(part, w),
                                    section,
                                )
                                .map_err(|e| {
                                    EnvMapError::Invalid(format!("EXR compression: {e}"))
                                })?
                        }
                    }))
                };
                // A block of one value (the ground, a fisheye's corners) encodes to the
                // same bytes wherever it is: encoded once per value and height.
                let bits = part[0].map(f32::to_bits);
                let data = if nb == 0 && part.iter().all(|p| p.map(f32::to_bits) == bits) {
                    let key = (bits, y1 - y0);
                    let known = uniform
                        .lock()
                        .ok()
                        .and_then(|u| u.iter().find(|(k, _)| *k == key).map(|e| e.1.clone()));
                    match known {
                        Some(d) => d,
                        None => {
                            let d = encode()?;
                            if let Ok(mut u) = uniform.lock() {
                                u.push((key, d.clone()));
                            }
                            d
                        }
                    }
                } else {
                    encode()?
                };
                chunks.push((y0, data));
            }
            Ok(chunks)
        },
        |chunks| {
            for (y0, data) in chunks {
                offsets.push(pos);
                out.write_all(&(y0 as i32).to_le_bytes()).map_err(io)?;
                out.write_all(&(data.len() as i32).to_le_bytes())
                    .map_err(io)?;
                out.write_all(&data).map_err(io)?;
                pos += 8 + data.len() as u64;
            }
            Ok(())
        },
        &mut progress,
    )?;
    let mut table = Vec::with_capacity(8 * blocks);
    for o in &offsets {
        table.extend_from_slice(&o.to_le_bytes());
    }
    out.seek(SeekFrom::Start(header.len() as u64)).map_err(io)?;
    out.write_all(&table).map_err(io)?;
    out.flush().map_err(io)?;
    Ok(log)
}

/// The writers' result: a refusal found while rendering wins over the write error it caused.
pub(super) fn finish(
    written: Result<(), RenderError>,
    outcome: Option<Result<DiagnosticLog, EnvMapError>>,
) -> Result<DiagnosticLog, EnvMapError> {
    match (written, outcome) {
        (_, Some(Err(e))) => Err(e),
        (Err(e), _) => Err(EnvMapError::Write(e)),
        (Ok(()), Some(Ok(log))) => Ok(log),
        (Ok(()), None) => Ok(DiagnosticLog::new()),
    }
}

/// One block's pixels as OpenEXR lays them out: per line, all `B`, then all `G`, then all `R`
/// (channels in name order), native-endian `f32`.
pub(super) fn planar_native(px: &[[f32; 3]], w: usize) -> Vec<u8> {
    let mut v = Vec::with_capacity(px.len() * 12);
    for line in px.chunks(w) {
        for c in [2, 1, 0] {
            for p in line {
                v.extend_from_slice(&p[c].to_ne_bytes());
            }
        }
    }
    v
}

/// One block's pixels with spectral channels, per line: all `B`, all `G`, all `R`, then each
/// spectral channel in name order (`spec` holds `nb` values a pixel in that order);
/// native-endian (`native`) for the compressors, else little-endian, the file's layout.
pub(super) fn planar_spectral(
    px: &[[f32; 3]],
    spec: &[f32],
    w: usize,
    nb: usize,
    native: bool,
) -> Vec<u8> {
    let bytes = |v: f32| {
        if native {
            v.to_ne_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    let mut v = Vec::with_capacity(px.len() * (12 + 4 * nb));
    for (y, line) in px.chunks(w).enumerate() {
        for c in [2, 1, 0] {
            for p in line {
                v.extend_from_slice(&bytes(p[c]));
            }
        }
        for b in 0..nb {
            for i in 0..w {
                v.extend_from_slice(&bytes(spec[(y * w + i) * nb + b]));
            }
        }
    }
    v
}

/// [`planar_native`] in little-endian bytes, the file's (uncompressed) layout.
pub(super) fn planar_le(px: &[[f32; 3]], w: usize) -> Vec<u8> {
    let mut v = Vec::with_capacity(px.len() * 12);
    for line in px.chunks(w) {
        for c in [2, 1, 0] {
            for p in line {
                v.extend_from_slice(&p[c].to_le_bytes());
            }
        }
    }
    v
}

/// The OpenEXR header: magic number, version 2 (single-part scan lines; the long-names flag if a
/// name exceeds 31 bytes), the attributes sorted by name, the terminating null byte (OpenEXR
/// file layout, "Header").
pub(super) fn exr_header(src: &dyn PixelRows, compression: Compression) -> Vec<u8> {
    let (w, h) = (src.width() as i32, src.height() as i32);
    let mut attrs: Vec<(String, &'static str, Vec<u8>)> = Vec::new();
    let mut channels = Vec::new();
    let spectral = src.spectral_channels();
    for name in ["B", "G", "R"]
        .into_iter()
        .chain(spectral.iter().map(|c| c.0.as_str()))
    {
        channels.extend_from_slice(name.as_bytes());
        channels.push(0);
        channels.extend_from_slice(&2i32.to_le_bytes()); // FLOAT
        channels.extend_from_slice(&[0, 0, 0, 0]); // pLinear, reserved
        channels.extend_from_slice(&1i32.to_le_bytes()); // xSampling
        channels.extend_from_slice(&1i32.to_le_bytes()); // ySampling
    }
    channels.push(0);
    attrs.push(("channels".into(), "chlist", channels));
    attrs.push((
        "compression".into(),
        "compression",
        vec![compression.code()],
    ));
    let window: Vec<u8> = [0, 0, w - 1, h - 1]
        .iter()
        .flat_map(|v: &i32| v.to_le_bytes())
        .collect();
    attrs.push(("dataWindow".into(), "box2i", window.clone()));
    attrs.push(("displayWindow".into(), "box2i", window));
    attrs.push(("lineOrder".into(), "lineOrder", vec![0])); // INCREASING_Y
    attrs.push((
        "pixelAspectRatio".into(),
        "float",
        1f32.to_le_bytes().to_vec(),
    ));
    attrs.push((
        "screenWindowCenter".into(),
        "v2f",
        [0f32, 0.0].iter().flat_map(|v| v.to_le_bytes()).collect(),
    ));
    attrs.push((
        "screenWindowWidth".into(),
        "float",
        1f32.to_le_bytes().to_vec(),
    ));
    if let Some((p, wh)) = src.chromaticities() {
        let v: Vec<u8> = [p[0], p[1], p[2], wh]
            .iter()
            .flat_map(|c| [c[0] as f32, c[1] as f32])
            .flat_map(|f| f.to_le_bytes())
            .collect();
        attrs.push(("chromaticities".into(), "chromaticities", v));
    }
    for (k, v) in src.metadata() {
        attrs.push((format!("skylum.{k}"), "string", v.as_bytes().to_vec()));
    }
    if !spectral.is_empty() {
        // Fichet et al. 2021, section 3: the layout's version, and the unit of the emissive
        // channels (the layout's name for radiance; the values are per nm, as
        // skylum.spectral says).
        attrs.push(("spectralLayoutVersion".into(), "string", b"1.0".to_vec()));
        attrs.push(("emissiveUnits".into(), "string", b"W.m^-2.sr^-1".to_vec()));
    }
    attrs.sort_by(|a, b| a.0.cmp(&b.0));
    attrs.dedup_by(|a, b| a.0 == b.0);
    let long = attrs.iter().any(|(n, t, _)| n.len() > 31 || t.len() > 31);
    let mut out = vec![0x76, 0x2f, 0x31, 0x01];
    let version: u32 = 2 | if long { 0x400 } else { 0 };
    out.extend_from_slice(&version.to_le_bytes());
    for (name, ty, value) in attrs {
        out.extend_from_slice(name.as_bytes());
        out.push(0);
        out.extend_from_slice(ty.as_bytes());
        out.push(0);
        out.extend_from_slice(&(value.len() as i32).to_le_bytes());
        out.extend_from_slice(&value);
    }
    out.push(0);
    out
}

/// Writes a Radiance HDR (RGBE) file: the `#?RADIANCE` header with `FORMAT=32-bit_rle_rgbe`,
/// `PRIMARIES=` for a colour encoding, one `SKYLUM_NAME=value` line per metadata entry (in the
/// map's order), then flat (not run-length encoded) scan lines from the top (`-Y H +X W`),
/// rendered strip by strip ([`STRIP_PIXELS`]). RGBE holds no negative values: those are written
/// as 0 (the EXR keeps them). Same input, same bytes.
pub fn write_hdr(
    src: &dyn PixelRows,
    path: &Path,
    mut progress: impl FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    if !src.spectral_channels().is_empty() {
        return Err(EnvMapError::Invalid(
            "a Radiance HDR file holds RGB only: write spectral channels to an OpenEXR file".into(),
        ));
    }
    let mut header = String::from("#?RADIANCE\n");
    header.push_str("FORMAT=32-bit_rle_rgbe\n");
    if let Some((p, w)) = src.chromaticities() {
        header.push_str(&format!(
            "PRIMARIES= {} {} {} {} {} {} {} {}\n",
            p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], w[0], w[1]
        ));
    }
    for (k, v) in src.metadata() {
        let v = v.replace('\n', " ");
        header.push_str(&format!("SKYLUM_{}={v}\n", k.to_ascii_uppercase()));
    }
    header.push_str(&format!("\n-Y {} +X {}\n", src.height(), src.width()));
    let mut outcome: Option<Result<DiagnosticLog, EnvMapError>> = None;
    let written = write_atomically(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        let io = |e: std::io::Error| EnvMapError::Invalid(e.to_string());
        let mut run = || -> Result<DiagnosticLog, EnvMapError> {
            out.write_all(header.as_bytes()).map_err(io)?;
            let log = stream_rows(
                src,
                task_rows(1),
                |_, px, _| Ok(px.iter().flat_map(|p| rgbe(*p)).collect::<Vec<u8>>()),
                |bytes| out.write_all(&bytes).map_err(io),
                &mut progress,
            )?;
            out.flush().map_err(io)?;
            Ok(log)
        };
        match run() {
            Ok(log) => {
                outcome = Some(Ok(log));
                Ok(())
            }
            Err(EnvMapError::Invalid(m)) => Err(m),
            Err(e) => {
                let m = e.to_string();
                outcome = Some(Err(e));
                Err(m)
            }
        }
    });
    finish(written, outcome)
}

/// Ward's RGBE: a shared exponent `e` with `max(r, g, b) = m 2^e`, `m` in `[0.5, 1)`, and each
/// channel as `c 256 / 2^e` (G. Ward, "Real pixels", Graphics Gems II, 1991).
pub(super) fn rgbe(p: [f32; 3]) -> [u8; 4] {
    let c = [p[0].max(0.0), p[1].max(0.0), p[2].max(0.0)];
    let v = c[0].max(c[1]).max(c[2]);
    if v.is_nan() || v < 1e-32 || !v.is_finite() {
        return [0; 4];
    }
    // frexp: v = m 2^e with m in [0.5, 1).
    let e = (v as f64).log2().floor() as i32 + 1;
    let scale = 256.0 / 2f64.powi(e);
    let q = |x: f32| ((x as f64 * scale) as u32).min(255) as u8;
    [q(c[0]), q(c[1]), q(c[2]), (e + 128).clamp(0, 255) as u8]
}
