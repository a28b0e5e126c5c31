//! Files a user can trust: how every skylum output reaches the disk.
//!
//! - [`write_atomically`]: one file, written under a temporary name that no other run can share
//!   and renamed over the target, so a reader (or a second run writing the same file) never sees
//!   a half-written file. A run killed before it could remove its temporary file (SIGKILL)
//!   leaves it; the next run writing into that folder removes it ([`remove_stale_temps`]).
//! - [`OutputSet`]: several files as one unit. Each is written to its temporary name; only
//!   [`OutputSet::commit`] renames them into place, in the order they were added (write an index
//!   last and it appears last), and a rename that fails puts back the previous versions of those
//!   already renamed. Dropped without a commit (an error, a panic), the set removes every
//!   temporary file it made: a failed run leaves nothing of itself behind.
//! - [`check_output`]: the checks that can be made before any expensive work (the folder exists
//!   and takes a new file, the name is a file name).
//! - [`CsvWriter`]: the one CSV writer (RFC 4180 quoting through the `csv` crate, every row the
//!   width of the header).
//! - [`format_number`]: how numbers are printed, at a stated [`Precision`], with non-finite
//!   values spelled out (`NaN`, `inf`, `-inf`) rather than hidden.

use crate::error::RenderError;
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The longest file name most file systems take (ext4, XFS, APFS, NTFS: 255 bytes).
const NAME_MAX: usize = 255;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The end of every temporary name [`temp_path_for`] makes.
const TEMP_SUFFIX: &str = ".skylum-tmp";

/// A fresh temporary path beside `path`: `.NAME.PID-N-T.skylum-tmp` (T: 8 hex digits), with NAME
/// shortened (on a character boundary) so that the whole name stays within 255 bytes. The file
/// is created empty with `create_new`, so the name is this process's alone even when several
/// runs share a folder. The first time a process writes into a folder, the temporary files that
/// killed runs left there are removed ([`remove_stale_temps`]).
pub fn temp_path_for(path: &Path) -> Result<PathBuf, RenderError> {
    let name = file_name(path)?;
    remove_stale_temps_once(path.parent().unwrap_or(Path::new("")));
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    for _ in 0..64 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let suffix = format!(".{}-{n}-{nanos:08x}{TEMP_SUFFIX}", std::process::id());
        let room = NAME_MAX.saturating_sub(suffix.len() + 1);
        let mut stem = name.as_str();
        while stem.len() > room {
            let mut cut = room.min(stem.len() - 1);
            while !stem.is_char_boundary(cut) {
                cut -= 1;
            }
            stem = &stem[..cut];
        }
        let tmp = path.with_file_name(format!(".{stem}{suffix}"));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(_) => return Ok(tmp),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(RenderError::at(path, format!("cannot write: {e}"))),
        }
    }
    Err(RenderError::at(
        path,
        "cannot write: no free temporary name beside it",
    ))
}

/// The process id in a temporary name of skylum's own, `.NAME.PID-N-T.skylum-tmp` with PID and
/// N decimal and T 8 hex digits (as [`temp_path_for`] makes them); `None` for any other name.
fn temp_name_pid(name: &str) -> Option<u32> {
    let body = name.strip_prefix('.')?.strip_suffix(TEMP_SUFFIX)?;
    let (stem, tag) = body.rsplit_once('.')?;
    let mut parts = tag.split('-');
    let (pid, n, t) = (parts.next()?, parts.next()?, parts.next()?);
    let decimal = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let hex = t.len() == 8 && t.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'));
    if stem.is_empty() || parts.next().is_some() || !decimal(pid) || !decimal(n) || !hex {
        return None;
    }
    pid.parse().ok()
}

/// Removes from `dir` the temporary files of skylum runs that were killed before they could
/// remove them (SIGKILL, a power cut: `Drop` never ran). Only names of skylum's own pattern
/// ([`temp_path_for`]) whose process is gone are removed: on Linux, a PID other than this
/// process's with no `/proc/PID`. Where there is no `/proc` (macOS, Windows, a container without
/// it) nothing is removed, since whether the writer is alive cannot be known. A process of
/// another PID namespace sharing the folder looks gone; its temporary file would be removed and
/// its rename fail with an error (never a truncated output). Returns how many were removed.
pub fn remove_stale_temps(dir: &Path) -> usize {
    let proc = Path::new("/proc/self");
    if !cfg!(target_os = "linux") || !proc.exists() {
        return 0;
    }
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let me = std::process::id();
    let mut removed = 0;
    for e in entries.flatten() {
        let Some(pid) = e.file_name().to_str().and_then(temp_name_pid) else {
            continue;
        };
        let is_file = e.file_type().is_ok_and(|t| t.is_file());
        if pid != me && is_file && !Path::new("/proc").join(pid.to_string()).exists() {
            removed += usize::from(std::fs::remove_file(e.path()).is_ok());
        }
    }
    removed
}

/// [`remove_stale_temps`], at most once per folder and process (a run writing many files into
/// one folder reads it once).
fn remove_stale_temps_once(dir: &Path) {
    static SWEPT: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());
    {
        let mut swept = SWEPT.lock().unwrap_or_else(|p| p.into_inner());
        if swept.iter().any(|d| d == dir) {
            return;
        }
        swept.push(dir.to_path_buf());
    }
    remove_stale_temps(dir);
}

fn file_name(path: &Path) -> Result<String, RenderError> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| !n.is_empty() && n != "." && n != "..")
        .ok_or_else(|| RenderError::at(path, "not a file name"))
}

/// Writes a file through `write(tmp_path)` under a unique temporary name, then renames it over
/// `path`. On any failure the temporary file is removed and `path` is left as it was.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), RenderError> {
    let mut set = OutputSet::new();
    set.write(path, write)?;
    set.commit()
}

/// Writes text to a file atomically.
pub fn save_text(path: &Path, contents: &str) -> Result<(), RenderError> {
    write_atomically(path, |tmp| {
        std::fs::write(tmp, contents).map_err(|e| e.to_string())
    })
}

/// Writes bytes to a file atomically.
pub fn save_bytes(path: &Path, contents: &[u8]) -> Result<(), RenderError> {
    write_atomically(path, |tmp| {
        std::fs::write(tmp, contents).map_err(|e| e.to_string())
    })
}

/// Files written as one unit: all of them appear, or none.
///
/// ```
/// use skylum_render::output::OutputSet;
/// let dir = std::env::temp_dir().join(format!("skylum-doc-set-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let mut set = OutputSet::new();
/// set.text(&dir.join("data.csv"), "a,b\n1,2\n").unwrap();
/// set.text(&dir.join("index.html"), "<p>done</p>").unwrap();
/// assert!(!dir.join("data.csv").exists()); // nothing visible before the commit
/// set.commit().unwrap(); // data.csv, then index.html
/// assert!(dir.join("index.html").exists());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug, Default)]
pub struct OutputSet {
    /// (temporary, final) pairs in the order they were added.
    staged: Vec<(PathBuf, PathBuf)>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes `path`'s future contents through `write(tmp_path)`; the file becomes visible at
    /// [`commit`](Self::commit). Adding the same path twice replaces the earlier contents.
    ///
    /// A `path` that names a special file (`/dev/null`, `/dev/stdout`, a named pipe) is written
    /// in place at once (it cannot be renamed over, and must not be replaced by a regular file);
    /// a symbolic link to a file has its target replaced, not the link.
    pub fn write(
        &mut self,
        path: &Path,
        write: impl FnOnce(&Path) -> Result<(), String>,
    ) -> Result<(), RenderError> {
        if is_special(path) {
            return write(path).map_err(|e| RenderError::at(path, format!("cannot write: {e}")));
        }
        let resolved = resolve_link(path);
        let path = resolved.as_path();
        let tmp = temp_path_for(path)?;
        if let Err(e) = write(&tmp) {
            let _ = std::fs::remove_file(&tmp);
            return Err(RenderError::at(path, format!("cannot write: {e}")));
        }
        if let Some(i) = self.staged.iter().position(|(_, p)| p == path) {
            let (old, _) = self.staged.remove(i);
            let _ = std::fs::remove_file(old);
        }
        self.staged.push((tmp, path.to_path_buf()));
        Ok(())
    }

    /// Adds a text file.
    pub fn text(&mut self, path: &Path, contents: &str) -> Result<(), RenderError> {
        self.write(path, |tmp| {
            std::fs::write(tmp, contents).map_err(|e| e.to_string())
        })
    }

    /// The final paths, in commit order.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.staged.iter().map(|(_, p)| p.as_path())
    }

    /// Number of files in the set.
    pub fn len(&self) -> usize {
        self.staged.len()
    }

    /// Whether the set holds no file.
    pub fn is_empty(&self) -> bool {
        self.staged.is_empty()
    }

    /// Renames every file into place, in the order added: all of them, or none.
    ///
    /// First the previous version of every target that exists is kept under a temporary name
    /// ([`temp_path_for`]'s pattern) by a hard link, or a copy where the file system has no
    /// links; a target that cannot be kept fails the commit before anything is replaced. Then
    /// each new file is renamed over its target (each rename atomic: a target is always either
    /// its old or its new version, even for a run killed here). A rename that fails stops the
    /// commit and rolls back: the targets already replaced get their previous version back (or
    /// are removed when they did not exist before), every temporary file is removed, and the
    /// error names the file (and any previous version that could not be put back, and where it
    /// is kept). On success the kept versions are removed.
    pub fn commit(mut self) -> Result<(), RenderError> {
        let staged = std::mem::take(&mut self.staged);
        let remove_all = |files: &mut dyn Iterator<Item = &PathBuf>| {
            for f in files {
                let _ = std::fs::remove_file(f);
            }
        };
        let mut kept: Vec<Option<PathBuf>> = Vec::with_capacity(staged.len());
        for (_, path) in &staged {
            match keep_previous(path) {
                Ok(k) => kept.push(k),
                Err(e) => {
                    remove_all(&mut kept.iter().flatten());
                    remove_all(&mut staged.iter().map(|(t, _)| t));
                    return Err(e);
                }
            }
        }
        for (k, (tmp, path)) in staged.iter().enumerate() {
            let Err(e) = std::fs::rename(tmp, path) else {
                continue;
            };
            // Roll back the targets already replaced, newest first.
            let mut lost = Vec::new();
            for ((_, done), previous) in staged[..k].iter().zip(&kept).rev() {
                let back = match previous {
                    Some(b) => std::fs::rename(b, done),
                    None => std::fs::remove_file(done),
                };
                if back.is_err() {
                    lost.push(match previous {
                        Some(b) => format!(
                            "the previous {} could not be put back: it is kept at {}",
                            done.display(),
                            b.display()
                        ),
                        None => format!("the new {} could not be removed", done.display()),
                    });
                }
            }
            remove_all(&mut staged[k..].iter().map(|(t, _)| t));
            remove_all(&mut kept[k..].iter().flatten());
            let mut message = format!("cannot write: {e}");
            if k > 0 {
                message.push_str(if lost.is_empty() {
                    "; the files written before it were rolled back"
                } else {
                    "; rolling back the files written before it failed: "
                });
                message.push_str(&lost.join("; "));
            }
            return Err(RenderError::at(path, message));
        }
        remove_all(&mut kept.iter().flatten());
        Ok(())
    }
}

/// Keeps the previous version of `path`, when there is one, under a fresh temporary name beside
/// it: a hard link (no copy of the data), or a copy where links are not supported. `None` when
/// there is no previous version (nothing, or a folder, which no rename can replace).
fn keep_previous(path: &Path) -> Result<Option<PathBuf>, RenderError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.is_dir() => {}
        _ => return Ok(None),
    }
    let backup = temp_path_for(path)?;
    // The name is this process's (PID and counter); the empty file made to claim it goes.
    let _ = std::fs::remove_file(&backup);
    let linked = std::fs::hard_link(path, &backup);
    let kept = linked.or_else(|_| std::fs::copy(path, &backup).map(|_| ()));
    match kept {
        Ok(()) => Ok(Some(backup)),
        Err(e) => {
            let _ = std::fs::remove_file(&backup);
            Err(RenderError::at(
                path,
                format!(
                    "cannot keep the previous version to roll back to (nothing was replaced): {e}"
                ),
            ))
        }
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for (tmp, _) in self.staged.drain(..) {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Whether `path` exists and is neither a regular file nor a folder (a device such as
/// `/dev/null`, a named pipe, a socket): such a file is written in place, never renamed over.
pub fn is_special(path: &Path) -> bool {
    std::fs::metadata(path)
        .map(|m| {
            let t = m.file_type();
            !t.is_file() && !t.is_dir()
        })
        .unwrap_or(false)
}

/// The file a symbolic link points to (so that writing through the link replaces the target
/// and keeps the link); any other path as it is.
fn resolve_link(path: &Path) -> PathBuf {
    let is_link = std::fs::symlink_metadata(path)
        .map(|m| m.file_type().is_symlink())
        .unwrap_or(false);
    if is_link {
        if let Ok(target) = std::fs::canonicalize(path) {
            return target;
        }
    }
    path.to_path_buf()
}

/// Checks, before any work, that `path` can become an output file: it has a file name, it is not
/// a folder, its folder exists, and a new file can be made there (tried with a temporary file
/// that is removed at once). The message starts with `flag` (e.g. `-o`).
pub fn check_output(flag: &str, path: &Path) -> Result<(), String> {
    let name = file_name(path)
        .map_err(|_| format!("{flag} {}: give a file name, not a folder", path.display()))?;
    if path.is_dir() {
        return Err(format!(
            "{flag} {}: is a folder; give a file name",
            path.display()
        ));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !parent.is_dir() {
        return Err(format!(
            "{flag} {}: the folder {} does not exist",
            path.display(),
            parent.display()
        ));
    }
    if is_special(path) {
        // Written in place: it must open for writing (without truncating it now).
        return std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map(|_| ())
            .map_err(|e| format!("{flag} {}: cannot write: {e}", path.display()));
    }
    let tmp = temp_path_for(&resolve_link(path)).map_err(|e| format!("{flag} {}", e.message))?;
    let _ = std::fs::remove_file(tmp);
    let _ = name;
    Ok(())
}

/// Checks that `path` ends in one of `extensions` (compared case-insensitively, without the dot).
pub fn check_extension(flag: &str, path: &Path, extensions: &[&str]) -> Result<(), String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if extensions.iter().any(|e| e.eq_ignore_ascii_case(&ext)) {
        Ok(())
    } else {
        let list: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
        Err(format!(
            "{flag} {}: give a file name ending in {}",
            path.display(),
            list.join(" or ")
        ))
    }
}

/// A path with `suffix` added to its file name (before nothing: `a.png` + `.part` = `a.png.part`).
pub fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name: OsString = path.file_name().map(|n| n.to_owned()).unwrap_or_default();
    name.push(suffix);
    path.with_file_name(name)
}

/// How many digits a number is printed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// Rounded to this many significant digits (the default, [`Precision::DEFAULT`]).
    Significant(u8),
    /// The shortest decimal that reads back as the same `f64` (round trip).
    Full,
}

impl Precision {
    /// skylum's default: 8 significant digits, more than any model or measurement here carries
    /// (Preetham's coefficients have 4-5, f32 data such as Hosek-Wilkie about 7).
    pub const DEFAULT: Precision = Precision::Significant(8);
}

impl Default for Precision {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A number as text: rounded to `precision`, plain decimal notation for magnitudes from 1e-5 to
/// 1e16 and exponent notation (`1.5e-7`) outside, `NaN`, `inf` and `-inf` for non-finite values
/// (the spellings numpy, pandas and Python's `float()` read back).
///
/// ```
/// use skylum_render::output::{format_number, Precision};
/// assert_eq!(format_number(59.99999999999999, Precision::DEFAULT), "60");
/// assert_eq!(format_number(59.99999999999999, Precision::Full), "59.99999999999999");
/// assert_eq!(format_number(1.25e-7, Precision::DEFAULT), "1.25e-7");
/// assert_eq!(format_number(f64::NEG_INFINITY, Precision::DEFAULT), "-inf");
/// ```
pub fn format_number(v: f64, precision: Precision) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.into();
    }
    let r = match precision {
        Precision::Full => v,
        Precision::Significant(n) => {
            let n = n.clamp(1, 17) as usize;
            format!("{:.*e}", n - 1, v).parse::<f64>().unwrap_or(v)
        }
    };
    let a = r.abs();
    if r == 0.0 {
        "0".into()
    } else if (1e-5..1e16).contains(&a) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

/// The columns of `skylum eval`'s output (and of the viewer's `map.csv`).
pub const EVAL_COLUMNS: [&str; 7] = [
    "zenith_deg",
    "azimuth_deg",
    "gamma_deg",
    "luminance",
    "relative",
    "x",
    "y",
];

/// One row of `skylum eval`'s output: the direction as given (`zenith_deg`, `azimuth_deg` at
/// full precision: the user's own numbers), the angle to the sun, then the sample at
/// `precision` (empty where a value is not available).
pub fn eval_row(
    sun: skylum::angles::Sun,
    zenith_deg: f64,
    azimuth_deg: f64,
    direction: &skylum::angles::SkyDirection,
    s: &skylum::sample::SkySample,
    precision: Precision,
) -> [String; 7] {
    let gamma = sun.gamma_to(direction).0.to_degrees();
    [
        format_number(zenith_deg, Precision::Full),
        format_number(azimuth_deg, Precision::Full),
        format_number(gamma, precision),
        format_optional(s.luminance, precision),
        format_number(s.relative, precision),
        format_optional(s.chromaticity.map(|c| c[0]), precision),
        format_optional(s.chromaticity.map(|c| c[1]), precision),
    ]
}

/// An optional number: empty text when not available.
pub fn format_optional(v: Option<f64>, precision: Precision) -> String {
    v.map(|v| format_number(v, precision)).unwrap_or_default()
}

/// The one CSV writer of skylum: a header, then rows of exactly as many fields, quoted as
/// RFC 4180 needs (a spec such as `cie:type=12,Lz=5000` becomes one quoted field).
pub struct CsvWriter<W: Write> {
    inner: csv::Writer<W>,
    width: usize,
    rows: usize,
}

impl<W: Write> CsvWriter<W> {
    /// Starts a table with its header.
    pub fn new<S: AsRef<str>>(out: W, header: &[S]) -> std::io::Result<Self> {
        let mut inner = csv::WriterBuilder::new()
            .flexible(false)
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(out);
        inner
            .write_record(header.iter().map(|h| h.as_ref()))
            .map_err(csv_io)?;
        Ok(Self {
            inner,
            width: header.len(),
            rows: 0,
        })
    }

    /// Writes one row; a row of another width than the header is refused.
    pub fn row<I, S>(&mut self, fields: I) -> std::io::Result<()>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u8]>,
    {
        let record: csv::ByteRecord = fields.into_iter().collect();
        if record.len() != self.width {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "CSV row {} has {} fields where the header has {}",
                    self.rows + 1,
                    record.len(),
                    self.width
                ),
            ));
        }
        self.inner.write_byte_record(&record).map_err(csv_io)?;
        self.rows += 1;
        Ok(())
    }

    /// Flushes and returns the underlying writer.
    pub fn finish(self) -> std::io::Result<W> {
        self.inner
            .into_inner()
            .map_err(|e| std::io::Error::other(e.to_string()))
    }
}

fn csv_io(e: csv::Error) -> std::io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => std::io::Error::other(format!("{other:?}")),
    }
}

/// A whole CSV table as text, through [`CsvWriter`].
///
/// ```
/// let t = skylum_render::output::csv_table(&["model", "ratio"], [["cie:type=12,Lz=5000", "1.5"]])
///     .unwrap();
/// assert_eq!(t, "model,ratio\n\"cie:type=12,Lz=5000\",1.5\n");
/// ```
pub fn csv_table<H, R, I, S>(header: &[H], rows: R) -> std::io::Result<String>
where
    H: AsRef<str>,
    R: IntoIterator<Item = I>,
    I: IntoIterator<Item = S>,
    S: AsRef<[u8]>,
{
    let mut w = CsvWriter::new(Vec::new(), header)?;
    for r in rows {
        w.row(r)?;
    }
    String::from_utf8(w.finish()?).map_err(|e| std::io::Error::other(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "skylum-output-{name}-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// `-o /dev/null` (even as root, who may create files in /dev) writes into the device and
    /// leaves it a device; a symbolic link keeps being a link and its target gets the contents.
    #[cfg(unix)]
    #[test]
    fn special_files_are_written_in_place_and_links_kept() {
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        check_output("-o", null).unwrap();
        save_text(null, "discarded\n").unwrap();
        let t = std::fs::metadata(null).unwrap().file_type();
        assert!(t.is_char_device(), "/dev/null is still a device");
        assert!(is_special(null));

        let d = scratch("link");
        let target = d.join("target.csv");
        std::fs::write(&target, "old").unwrap();
        let link = d.join("link.csv");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        check_output("-o", &link).unwrap();
        save_text(&link, "new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert!(!is_special(&target));
        std::fs::remove_dir_all(&d).unwrap();
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn temporary_names_are_unique_and_cleaned_up() {
        let d = scratch("tmp");
        let p = d.join("a.png");
        let a = temp_path_for(&p).unwrap();
        let b = temp_path_for(&p).unwrap();
        assert_ne!(a, b);
        std::fs::remove_file(a).unwrap();
        std::fs::remove_file(b).unwrap();
        save_text(&p, "x").unwrap();
        assert_eq!(entries(&d), ["a.png"]);
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn concurrent_writers_of_one_file_all_succeed() {
        let d = scratch("race");
        let p = d.join("same.txt");
        let threads: Vec<_> = (0..8)
            .map(|i| {
                let p = p.clone();
                std::thread::spawn(move || {
                    for _ in 0..20 {
                        save_text(&p, &format!("writer {i}\n")).unwrap();
                    }
                })
            })
            .collect();
        for t in threads {
            t.join().unwrap();
        }
        assert!(std::fs::read_to_string(&p).unwrap().starts_with("writer "));
        assert_eq!(entries(&d), ["same.txt"]);
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn temporary_names_read_back_their_pid() {
        let d = scratch("pid");
        let t = temp_path_for(&d.join("k.mtx")).unwrap();
        let name = t.file_name().unwrap().to_str().unwrap();
        assert_eq!(temp_name_pid(name), Some(std::process::id()), "{name}");
        let long = temp_path_for(&d.join(format!("{}.mtx", "é".repeat(125)))).unwrap();
        let name = long.file_name().unwrap().to_str().unwrap();
        assert_eq!(temp_name_pid(name), Some(std::process::id()), "{name}");
        for other in [
            "k.mtx.12-0-0000abcd.skylum-tmp",
            ".k.mtx.12-0-0000abcd.skylum-tmp.bak",
            "..12-0-0000abcd.skylum-tmp",
            ".k.mtx.12-0-abcd.skylum-tmp",
            ".k.mtx.12-0-0000ABCD.skylum-tmp",
            ".k.mtx.x12-0-0000abcd.skylum-tmp",
            ".k.mtx.12-0-0000abcd-1.skylum-tmp",
            ".k.mtx.skylum-tmp",
        ] {
            assert_eq!(temp_name_pid(other), None, "{other}");
        }
        std::fs::remove_dir_all(d).unwrap();
    }

    /// Issue 24, item 8: a killed run's temporary file is removed by the next run writing into
    /// the same folder; live writers' files and other names are kept.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_killed_runs_temporary_file_is_removed_by_the_next_write() {
        let d = scratch("stale");
        // 4294967 is above any Linux pid_max (at most 2^22): that process cannot be alive.
        let stale = ".k.mtx.4294967-3-0badf00d.skylum-tmp";
        let stale_other = ".other.png.4294967-0-00000000.skylum-tmp";
        let alive = ".k.mtx.1-0-0000abcd.skylum-tmp"; // pid 1 is always alive
        let own = format!(".k.mtx.{}-999-0000abcd.skylum-tmp", std::process::id());
        let foreign = [
            ".k.mtx.4294967-3-zz.skylum-tmp",
            "k.mtx.4294967-3-0badf00d.skylum-tmp",
        ];
        for n in [stale, stale_other, alive, own.as_str()]
            .iter()
            .chain(foreign.iter())
        {
            std::fs::write(d.join(n), "partial").unwrap();
        }
        // A folder of that name is not a temporary file of ours: kept.
        std::fs::create_dir(d.join(".dir.4294967-3-0badf00d.skylum-tmp")).unwrap();
        save_text(&d.join("k.mtx"), "done").unwrap();
        let mut want = vec![
            ".dir.4294967-3-0badf00d.skylum-tmp".to_string(),
            alive.to_string(),
            own.clone(),
            foreign[0].to_string(),
            foreign[1].to_string(),
            "k.mtx".to_string(),
        ];
        want.sort();
        assert_eq!(entries(&d), want);
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_name_near_the_255_byte_limit_still_works() {
        let d = scratch("long");
        let name = format!("{}.png", "é".repeat(125)); // 250 + 4 bytes
        assert_eq!(name.len(), 254);
        let p = d.join(&name);
        save_text(&p, "x").unwrap();
        assert_eq!(entries(&d), [name]);
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_set_is_all_or_nothing() {
        let d = scratch("set");
        std::fs::write(d.join("old.txt"), "old").unwrap();
        {
            let mut set = OutputSet::new();
            set.text(&d.join("one.txt"), "1").unwrap();
            set.text(&d.join("old.txt"), "new").unwrap();
            assert!(set
                .write(&d.join("three.txt"), |_| Err("late failure".into()))
                .is_err());
            // dropped without commit
        }
        assert_eq!(entries(&d), ["old.txt"]);
        assert_eq!(std::fs::read_to_string(d.join("old.txt")).unwrap(), "old");
        let mut set = OutputSet::new();
        set.text(&d.join("one.txt"), "1").unwrap();
        set.text(&d.join("old.txt"), "new").unwrap();
        assert_eq!(set.len(), 2);
        set.commit().unwrap();
        assert_eq!(entries(&d), ["old.txt", "one.txt"]);
        assert_eq!(std::fs::read_to_string(d.join("old.txt")).unwrap(), "new");
        std::fs::remove_dir_all(d).unwrap();
    }

    /// Issue 24, item 10: a rename that fails after others succeeded puts the previous
    /// versions back (and removes the files that did not exist before).
    #[test]
    fn a_failing_rename_rolls_back_the_files_already_renamed() {
        let d = scratch("rollback");
        std::fs::write(d.join("a.txt"), "old a").unwrap();
        std::fs::write(d.join("c.txt"), "old c").unwrap();
        let mut set = OutputSet::new();
        set.text(&d.join("a.txt"), "new a").unwrap();
        set.text(&d.join("new.txt"), "new").unwrap();
        set.text(&d.join("b.txt"), "new b").unwrap();
        set.text(&d.join("c.txt"), "new c").unwrap();
        // A folder in the way of the third rename (a file cannot replace a non-empty folder).
        std::fs::create_dir_all(d.join("b.txt/inside")).unwrap();
        let e = set.commit().unwrap_err().to_string();
        assert_eq!(std::fs::read_to_string(d.join("a.txt")).unwrap(), "old a");
        assert_eq!(std::fs::read_to_string(d.join("c.txt")).unwrap(), "old c");
        assert_eq!(entries(&d), ["a.txt", "b.txt", "c.txt"]);
        assert!(e.contains("b.txt") && e.contains("rolled back"), "{e}");
        // Without the folder the same set commits, and no kept version stays behind.
        std::fs::remove_dir_all(d.join("b.txt")).unwrap();
        let mut set = OutputSet::new();
        set.text(&d.join("a.txt"), "new a").unwrap();
        set.text(&d.join("b.txt"), "new b").unwrap();
        set.commit().unwrap();
        assert_eq!(entries(&d), ["a.txt", "b.txt", "c.txt"]);
        assert_eq!(std::fs::read_to_string(d.join("a.txt")).unwrap(), "new a");
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn outputs_are_checked_before_work() {
        let d = scratch("check");
        assert!(check_output("-o", &d.join("x.png")).is_ok());
        let e = check_output("-o", &d.join("missing/x.png")).unwrap_err();
        assert!(e.contains("does not exist"), "{e}");
        let e = check_output("-o", &d).unwrap_err();
        assert!(e.contains("folder"), "{e}");
        assert_eq!(entries(&d), Vec::<String>::new());
        assert!(check_extension("-o", Path::new("a.EXR"), &["exr", "hdr"]).is_ok());
        let e = check_extension("-o", Path::new("a.tif"), &["exr", "hdr"]).unwrap_err();
        assert!(e.ends_with(".exr or .hdr"), "{e}");
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn numbers_at_stated_precision() {
        let p = Precision::DEFAULT;
        assert_eq!(format_number(0.0, p), "0");
        assert_eq!(format_number(-0.5, p), "-0.5");
        assert_eq!(format_number(12345.678901234, p), "12345.679");
        assert_eq!(format_number(1e300, p), "1e300");
        assert_eq!(format_number(f64::NAN, p), "NaN");
        assert_eq!(format_number(f64::INFINITY, Precision::Full), "inf");
        for v in [0.1 + 0.2, 1.0 / 3.0, 6.02214076e23, 1e-300, -2.5e-8] {
            let s = format_number(v, Precision::Full);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
        assert_eq!(format_optional(None, p), "");
    }

    #[test]
    fn csv_quotes_and_checks_width() {
        let t = csv_table(&["a", "b"], [["x,y", "say \"hi\""]]).unwrap();
        assert_eq!(t, "a,b\n\"x,y\",\"say \"\"hi\"\"\"\n");
        let mut w = CsvWriter::new(Vec::new(), &["a", "b"]).unwrap();
        let e = w.row(["1"]).unwrap_err();
        assert!(e.to_string().contains("1 fields where the header has 2"));
        let mut r = csv::ReaderBuilder::new()
            .flexible(false)
            .from_reader(t.as_bytes());
        let rec = r.records().next().unwrap().unwrap();
        assert_eq!(&rec[0], "x,y");
    }
}
