//! How much memory a command may plan to use, checked before the work starts.
//!
//! Every command that allocates in proportion to a size the user chooses (`map --size`,
//! `envmap --size`, `compare --map-size`, the rows `eval` reads) estimates the bytes it will
//! need and calls [`check_memory`] first. Beyond the limit it ends with exit status 2 and a
//! message that names the option, the estimate, the limit and how to raise it, instead of
//! allocating until the machine aborts the run.
//!
//! The limit is [`DEFAULT_MEMORY_LIMIT`] (4 GiB), or the value of the global option
//! `--memory-limit SIZE`, or of the environment variable `SKYLUM_MEMORY_LIMIT` (the option wins).
//! SIZE is a byte count with an optional unit: `512M`, `8G`, `8GiB`, `16000000000`, or
//! `unlimited`. K/M/G/T are powers of 1024 (as are KiB/MiB/GiB/TiB); KB/MB/GB/TB are powers
//! of 1000.

use crate::cli_error::CliError;
use std::sync::OnceLock;

/// The default limit: 4 GiB.
pub const DEFAULT_MEMORY_LIMIT: u64 = 4 << 30;

/// The environment variable that sets the limit when `--memory-limit` is not given.
pub const MEMORY_LIMIT_ENV: &str = "SKYLUM_MEMORY_LIMIT";

/// The text `--help` shows for `--memory-limit`.
pub const MEMORY_LIMIT_HELP: &str = "Most memory a command may plan to use, e.g. 8G, 512MiB, \
     16000000000 or unlimited (K/M/G/T and KiB..TiB: powers of 1024; KB..TB: powers of 1000). \
     Sizes that need more are refused before any work, with exit status 2 [env: \
     SKYLUM_MEMORY_LIMIT] [default: 4GiB]";

static LIMIT: OnceLock<u64> = OnceLock::new();

/// Sets the limit for this run from `--memory-limit` (if given) or `SKYLUM_MEMORY_LIMIT`.
/// Called once by `main`; a bad value is an input error naming where it came from.
pub fn init(option: Option<&str>) -> Result<(), CliError> {
    let limit = match option {
        Some(text) => {
            parse_size(text).map_err(|e| CliError::input(format!("--memory-limit {text}: {e}")))?
        }
        None => match std::env::var(MEMORY_LIMIT_ENV) {
            Ok(text) if !text.trim().is_empty() => parse_size(&text)
                .map_err(|e| CliError::input(format!("{MEMORY_LIMIT_ENV}={text}: {e}")))?,
            _ => DEFAULT_MEMORY_LIMIT,
        },
    };
    let _ = LIMIT.set(limit);
    Ok(())
}

/// The limit in bytes for this run ([`DEFAULT_MEMORY_LIMIT`] when [`init`] was not called).
pub fn memory_limit() -> u64 {
    LIMIT.get().copied().unwrap_or(DEFAULT_MEMORY_LIMIT)
}

/// Parses a size: a non-negative number with an optional unit (see the module docs), or
/// `unlimited`.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    if t.eq_ignore_ascii_case("unlimited") || t.eq_ignore_ascii_case("none") {
        return Ok(u64::MAX);
    }
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || c == '+'))
        .unwrap_or(t.len());
    // "1e9" is a number; "8E" is not a unit we know, so the exponent form needs digits after e.
    let (num, unit) = t.split_at(split);
    let (num, unit) = match num.strip_suffix(['e', 'E']) {
        Some(n) if unit.is_empty() || !unit.starts_with(|c: char| c.is_ascii_digit()) => {
            (n, &t[n.len()..])
        }
        _ => (num, unit),
    };
    let value: f64 = num.parse().map_err(|_| {
        format!("'{text}' is not a size; expected a byte count such as 8G, 512MiB, 16000000000 or unlimited")
    })?;
    let scale: f64 = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kib" => 1024.0,
        "m" | "mib" => 1024f64.powi(2),
        "g" | "gib" => 1024f64.powi(3),
        "t" | "tib" => 1024f64.powi(4),
        "kb" => 1e3,
        "mb" => 1e6,
        "gb" => 1e9,
        "tb" => 1e12,
        u => {
            return Err(format!(
                "unknown unit '{u}'; expected B, K, M, G, T (powers of 1024, also KiB..TiB) or KB, MB, GB, TB (powers of 1000)"
            ))
        }
    };
    let bytes = value * scale;
    if !bytes.is_finite() || bytes < 1.0 {
        return Err(format!(
            "'{text}' is not a usable size; expected at least 1 byte"
        ));
    }
    Ok(if bytes >= u64::MAX as f64 {
        u64::MAX
    } else {
        bytes.round() as u64
    })
}

/// A byte count for people: `3.2 GB (3.0 GiB)`, `512 MiB`, `1200 bytes`.
pub fn format_bytes(bytes: u64) -> String {
    if bytes == u64::MAX {
        return "unlimited".into();
    }
    let b = bytes as f64;
    let gib = b / 1024f64.powi(3);
    if gib >= 1.0 {
        return format!("{:.1} GB ({gib:.1} GiB)", b / 1e9);
    }
    let mib = b / 1024f64.powi(2);
    if mib >= 1.0 {
        return format!("{:.0} MB ({mib:.0} MiB)", b / 1e6);
    }
    format!("{bytes} bytes")
}

/// `count * each`, saturating (an estimate never wraps around to a small number).
pub fn bytes_for(count: u64, each: u64) -> u64 {
    count.saturating_mul(each)
}

/// Refuses, before any work, a plan that needs more than the limit. `what` names the option and
/// value that set the size and what it makes, e.g. `"--size 8192: the map"`.
///
/// ```text
/// skylum: error: --size 8192: the map needs about 7.9 GB (7.4 GiB) of memory, above the limit
/// of 4.3 GB (4.0 GiB); choose a smaller size, or raise the limit with --memory-limit SIZE
/// (or SKYLUM_MEMORY_LIMIT=SIZE), e.g. --memory-limit 8G
/// ```
pub fn check_memory(what: &str, bytes: u64) -> Result<(), CliError> {
    check_memory_against(what, bytes, memory_limit())
}

/// [`check_memory`] against a given limit.
pub fn check_memory_against(what: &str, bytes: u64, limit: u64) -> Result<(), CliError> {
    if bytes <= limit {
        return Ok(());
    }
    let suggest = bytes.div_ceil(1 << 30).max(1);
    Err(CliError::input(format!(
        "{what} needs about {} of memory, above the limit of {}; choose a smaller size, or raise \
         the limit with --memory-limit SIZE (or {MEMORY_LIMIT_ENV}=SIZE), e.g. --memory-limit {suggest}G",
        format_bytes(bytes),
        format_bytes(limit)
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_units() {
        assert_eq!(parse_size("4096").unwrap(), 4096);
        assert_eq!(parse_size("8G").unwrap(), 8 << 30);
        assert_eq!(parse_size("8GiB").unwrap(), 8 << 30);
        assert_eq!(parse_size("8 gb").unwrap(), 8_000_000_000);
        assert_eq!(parse_size("512M").unwrap(), 512 << 20);
        assert_eq!(parse_size("1.5K").unwrap(), 1536);
        assert_eq!(parse_size("1e9").unwrap(), 1_000_000_000);
        assert_eq!(parse_size("2e3MB").unwrap(), 2_000_000_000);
        assert_eq!(parse_size("unlimited").unwrap(), u64::MAX);
        for bad in ["", "G", "-1G", "0", "8Q", "NaN", "inf"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn refusals_name_the_option_the_estimate_and_the_way_out() {
        assert!(check_memory_against("--size 10", 100, 100).is_ok());
        let e = check_memory_against("--size 8192: the map", 8_000_000_000, 4 << 30).unwrap_err();
        assert_eq!(e.status(), 2);
        let m = e.to_string();
        for needle in [
            "--size 8192: the map needs about 8.0 GB (7.5 GiB)",
            "limit of 4.3 GB (4.0 GiB)",
            "--memory-limit 8G",
            "SKYLUM_MEMORY_LIMIT",
        ] {
            assert!(m.contains(needle), "missing {needle:?} in {m}");
        }
        assert_eq!(bytes_for(u64::MAX, 3), u64::MAX);
        assert_eq!(format_bytes(1200), "1200 bytes");
    }
}
