//! Embeds every file under `assets/` into the binary: writes `$OUT_DIR/assets.rs`, a table of
//! (name, content type, bytes) that `src/assets.rs` serves. Nothing is read at run time.

// Cargo reads a build script's directives from its standard output.
#![allow(clippy::disallowed_macros)]

use std::fmt::Write as _;
use std::path::Path;

fn content_type(name: &str) -> &'static str {
    match name
        .rsplit_once('.')
        .map(|(_, e)| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("html") => "text/html; charset=utf-8",
        Some("js") | Some("mjs") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("svg") => "image/svg+xml",
        Some("png") => "image/png",
        Some("ttf") => "font/ttf",
        Some("woff2") => "font/woff2",
        Some("json") => "application/json",
        Some("txt") | Some("md") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn collect(dir: &Path, prefix: &str, out: &mut Vec<(String, std::path::PathBuf)>) {
    // A missing or unreadable folder is a broken checkout: fail the build rather than serve a
    // page without its files.
    let entries = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading the viewer's assets {}: {e}", dir.display()));
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let path = e.path();
        if path.is_dir() {
            collect(&path, &format!("{prefix}{name}/"), out);
        } else {
            out.push((format!("{prefix}{name}"), path));
        }
    }
}

fn main() {
    // The manifest folder as cargo gives it to this run (not as it was when the script was
    // compiled: a target folder moved to another checkout reuses the compiled script).
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let dir = Path::new(&manifest).join("assets");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files = Vec::new();
    collect(&dir, "", &mut files);
    files.sort();
    assert!(
        files.iter().any(|(n, _)| n == "index.html"),
        "the viewer's assets {} hold no index.html",
        dir.display()
    );
    let mut code = String::from("/// Every embedded asset: (name under /assets/, content type, bytes).\npub static FILES: &[(&str, &str, &[u8])] = &[\n");
    for (name, path) in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let _ = writeln!(
            code,
            "    ({name:?}, {:?}, include_bytes!({:?})),",
            content_type(name),
            path.display().to_string()
        );
    }
    code.push_str("];\n");
    let out = Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("assets.rs");
    std::fs::write(out, code).expect("writing assets.rs into OUT_DIR");
}
