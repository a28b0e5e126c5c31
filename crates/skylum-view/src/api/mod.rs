//! The endpoints (listed in `crates/skylum-view/API.md`): the checks every request passes
//! (method, `Host`, `Origin`, query keys, supersession), then one function per path.

use crate::assets;
use crate::fields::Fields;
use crate::http::{Handler, Request, Response};
use crate::supersede::{Supersession, Ticket, MAX_ID};
use serde_json::json;
use skylum::angles::Sun;
use skylum::grid::{GridField, PixelGrid};
use skylum::models::{AbsoluteScale, Model, Sky};
use skylum_render::json::{diagnostics_json, json_number, json_optional};
use skylum_render::measured_maps;
use skylum_render::options::{self, OptionError, SunOptions};
use skylum_render::output::{format_number, format_optional, Precision};
use skylum_render::scale::DecadeScale;
use skylum_render::skymap::{self, Quantity};
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Map sizes the viewer draws, pixels (the disc's diameter).
pub const MIN_SIZE: usize = 16;
/// Largest map size, pixels.
pub const MAX_SIZE: usize = 1024;
/// Default map size, pixels.
pub const DEFAULT_SIZE: usize = 512;
/// Most skies on one cut.
pub const MAX_SKIES: usize = 4;
/// Size of the grid over which `/api/sky` looks for findings in directions, pixels.
pub const SKY_CHECK_SIZE: usize = 128;
/// Largest map of `/api/map.csv`, pixels (about 16 MB of CSV).
pub const MAX_CSV_SIZE: usize = 512;
/// Largest width of `/api/envmap.exr` (equirectangular, height = width / 2).
pub const MAX_EXR_WIDTH: usize = 2048;
/// Default width of `/api/envmap.exr`.
pub const DEFAULT_EXR_WIDTH: usize = 1024;
/// Most bytes of responses kept.
const CACHE_BYTES: usize = 48 << 20;

/// The review's relative scale, 10^-1 .. 10^5 % of the zenith luminance.
pub const RELATIVE_SCALE: DecadeScale = DecadeScale { lo: -1, hi: 5 };
/// The review's absolute scale, 10^1 .. 10^6 cd/m^2.
pub const ABSOLUTE_SCALE: DecadeScale = DecadeScale { lo: 1, hi: 6 };

/// Every query key the API knows (a key not in this list is refused with 400, so that a typo
/// does not pass silently; a known key an endpoint does not use is ignored).
pub const KEYS: &[&str] = &[
    "spec",
    "upper",
    "lower",
    "a",
    "b",
    "sun_zenith",
    "sun_azimuth",
    "lat",
    "lon",
    "time",
    "sun_algorithm",
    "size",
    "projection",
    "orientation",
    "scale",
    "width",
    "model",
    "client",
    "slot",
    "seq",
    "precision",
    "spectral",
    "download",
    "bare",
    "zenith_deg",
    "azimuth_deg",
    "span",
];

mod endpoints;
mod request;

use endpoints::*;
pub use request::*;

/// The server's state: its own address (for the Host and Origin checks), the measured capture,
/// the supersession table.
pub struct App {
    addr: SocketAddr,
    measured: Option<skylum::measured::MeasuredSky>,
    slots: Supersession,
    cache: Mutex<VecDeque<(String, Response)>>,
    cache_entries: usize,
    fields: Fields,
    fits: Mutex<Vec<(String, serde_json::Value)>>,
}

impl App {
    /// The state of a server listening on `addr`.
    /// The state of a server listening on `addr`, keeping up to `cache_entries` responses for
    /// repeated requests.
    pub fn new(
        addr: SocketAddr,
        measured: Option<skylum::measured::MeasuredSky>,
        cache_entries: usize,
    ) -> Self {
        Self {
            addr,
            measured,
            slots: Supersession::default(),
            cache: Mutex::new(VecDeque::new()),
            cache_entries,
            fields: Fields::default(),
            fits: Mutex::new(Vec::new()),
        }
    }

    /// Whether `host` (a `Host` header, or the host of an `Origin`) names this server: its port,
    /// and `localhost`, a loopback address, or the bound address (any IP literal when bound to
    /// every interface). A name that is not an IP literal (but `localhost`) is refused: that is
    /// what DNS rebinding looks like.
    pub fn is_own_host(&self, host: &str) -> bool {
        let port = self.addr.port().to_string();
        let (name, p) = match host.rsplit_once(':') {
            Some((n, p)) if !n.is_empty() => (n, p),
            _ => return false,
        };
        if p != port {
            return false;
        }
        if name.eq_ignore_ascii_case("localhost") {
            return self.addr.ip().is_loopback() || self.addr.ip().is_unspecified();
        }
        let literal = name.trim_start_matches('[').trim_end_matches(']');
        match literal.parse::<std::net::IpAddr>() {
            Ok(ip) => {
                let bound = self.addr.ip();
                bound.is_unspecified() || ip == bound || (bound.is_loopback() && ip.is_loopback())
            }
            Err(_) => false,
        }
    }

    /// The refusal of a request from elsewhere (403), if it is one.
    fn foreign(&self, r: &Request) -> Option<ApiError> {
        let hosts = r.header_count("host");
        let host = r.header("host");
        if hosts != 1 || !host.is_some_and(|h| self.is_own_host(h)) {
            return Some(ApiError::status(
                403,
                format!(
                    "refused: Host {} is not this server's ({}); open {}",
                    host.unwrap_or("(none)"),
                    self.addr,
                    format_args!("http://127.0.0.1:{}/", self.addr.port())
                ),
            ));
        }
        if let Some(origin) = r.header("origin") {
            let own = origin
                .strip_prefix("http://")
                .is_some_and(|h| self.is_own_host(h));
            if !own || r.header_count("origin") != 1 {
                return Some(ApiError::status(
                    403,
                    format!("refused: Origin {origin} is not this server's"),
                ));
            }
        }
        None
    }

    fn route(&self, r: &Request) -> ApiResult {
        if r.method != "GET" && r.method != "HEAD" {
            return Err(ApiError::status(
                405,
                format!("method {} is not allowed: only GET and HEAD", r.method),
            ));
        }
        if let Some(e) = self.foreign(r) {
            return Err(e);
        }
        let path = r.path.as_str();
        if path == "/" || path == "/index.html" {
            return asset("index.html");
        }
        if path == "/favicon.ico" {
            return asset("favicon.svg");
        }
        if let Some(name) = path.strip_prefix("/assets/") {
            return asset(name);
        }
        let Some(endpoint) = path.strip_prefix("/api/") else {
            return Err(not_found(path));
        };
        let q = Query::parse(&r.query)?;
        let ticket = self.ticket(&q)?;
        let started = Instant::now();
        let key = q.cache_key(endpoint);
        let cacheable = CACHED.contains(&endpoint);
        if cacheable {
            if let Some(hit) = self.cached(&key) {
                let ms = started.elapsed().as_secs_f64() * 1e3;
                return Ok(hit.with_header("Cache-Control", "no-store").with_header(
                    "Server-Timing",
                    format!("cache;desc=hit, total;dur={ms:.1}"),
                ));
            }
        }
        let response = match endpoint {
            "models" => Ok(Response::json(200, &skylum_render::json::catalogue_json())),
            "info" => Ok(self.info()),
            "sun" => sun(&q),
            "sky" => sky(&q),
            "map.png" => map_png(&q, &ticket, false, &self.fields),
            "split.png" => map_png(&q, &ticket, true, &self.fields),
            "ratio.png" => ratio_png(&q, &ticket, &self.fields),
            "scale.json" => scale_json(&q),
            "cut.json" => cut(&q, self.measured.as_ref(), false),
            "cut.csv" => cut(&q, self.measured.as_ref(), true),
            "eval.json" => eval_json(&q),
            "map.csv" => map_csv(&q, &ticket),
            "envmap.exr" => envmap_exr(&q, &ticket),
            "measured.json" => Ok(self.measured_json()),
            "measured.png" => self.measured_png(&q),
            "fit.json" => self.fit(&q),
            _ => Err(not_found(path)),
        }?;
        if cacheable {
            self.keep(key, &response);
        }
        let ms = started.elapsed().as_secs_f64() * 1e3;
        Ok(response
            .with_header("Cache-Control", "no-store")
            .with_header("Server-Timing", format!("total;dur={ms:.1}")))
    }

    /// A kept response for `key`, moved to the front.
    fn cached(&self, key: &str) -> Option<Response> {
        let mut c = self.cache.lock().unwrap_or_else(|p| p.into_inner());
        let at = c.iter().position(|(k, _)| k == key)?;
        let entry = c.remove(at)?;
        let r = entry.1.clone();
        c.push_front(entry);
        Some(r)
    }

    /// Keeps a response for repeated requests (the oldest go past the server's number of
    /// entries or [`CACHE_BYTES`]).
    fn keep(&self, key: String, r: &Response) {
        if self.cache_entries == 0 || r.status != 200 || r.body.len() > CACHE_BYTES / 4 {
            return;
        }
        let mut c = self.cache.lock().unwrap_or_else(|p| p.into_inner());
        c.retain(|(k, _)| *k != key);
        c.push_front((key, r.clone()));
        while c.len() > self.cache_entries
            || c.iter().map(|(_, r)| r.body.len()).sum::<usize>() > CACHE_BYTES
        {
            c.pop_back();
        }
    }

    /// `/api/info`: the version, whether a measured capture is loaded, and the bounds.
    fn info(&self) -> Response {
        Response::json(
            200,
            &json!({
                "version": env!("CARGO_PKG_VERSION"),
                "measured": self.measured.is_some(),
                "limits": {
                    "size_min": MIN_SIZE,
                    "size_max": MAX_SIZE,
                    "size_default": DEFAULT_SIZE,
                    "skies_max": MAX_SKIES,
                    "csv_size_max": MAX_CSV_SIZE,
                    "exr_width_max": MAX_EXR_WIDTH,
                    "head_bytes_max": crate::http::MAX_HEAD,
                    "target_bytes_max": crate::http::MAX_TARGET,
                },
            }),
        )
    }

    /// `/api/measured.json`: the capture (`available: false` without one).
    fn measured_json(&self) -> Response {
        let Some(m) = &self.measured else {
            return Response::json(200, &json!({ "available": false }));
        };
        let pr = Precision::DEFAULT;
        Response::json(
            200,
            &json!({
                "available": true,
                "name": m.name,
                "samples": m.samples.len(),
                "bad": m.bad_count(),
                "sun_zenith_deg": json_optional(m.sun.map(|s| degrees(s.zenith())), pr),
                "sun_azimuth_deg": json_optional(m.sun.map(|s| degrees(s.azimuth())), pr),
                "time": m.time.map(|t| t.to_rfc3339()),
                "notes": m.notes,
            }),
        )
    }

    fn capture(&self) -> Result<&skylum::measured::MeasuredSky, ApiError> {
        self.measured.as_ref().ok_or_else(|| {
            ApiError::status(
                404,
                "no measured capture: start the server with skylum view --measured PATH",
            )
        })
    }

    /// `/api/measured.png?<map>[&download]`: the capture's samples as dots (as `skylum map
    /// --measured` draws them: its own decade scale of cd/m^2, the sun marked, bad samples
    /// hollow), oriented by its own sun.
    fn measured_png(&self, q: &Query) -> ApiResult {
        let m = self.capture()?;
        let grid = q.grid(m.sun.map(|s| s.azimuth()).unwrap_or(0.0))?;
        let dots = measured_maps::scan_dots(m);
        let (canvas, _) = measured_maps::measured_map(
            grid,
            &dots,
            false,
            m.sun.map(|s| (s.zenith(), s.azimuth())),
            &measured_maps::scan_title(m),
        );
        let download = q.flag("download")?;
        let png = canvas
            .png_bytes(!download)
            .map_err(|e| ApiError::status(500, format!("encoding the PNG: {e}")))?;
        let r = Response::new(200, "image/png", png);
        Ok(if download {
            r.with_header(
                "Content-Disposition",
                "attachment; filename=\"skylum-measured.png\"",
            )
        } else {
            r
        })
    }

    /// `/api/fit.json?model=NAME|all`: a model the catalogue declares fittable
    /// ([`skylum::models::fittable_names`]) fitted to the capture as `skylum fit --to CAPTURE
    /// --model NAME --format json` fits it (absolute and relative errors where the capture
    /// allows; `fits`, one per error); or `all`: every fittable model, each error's fits ranked
    /// (`fits`, one per error, each with `ranking` in rank order). Computed once per model.
    fn fit(&self, q: &Query) -> ApiResult {
        let m = self.capture()?;
        let names = skylum::models::fittable_names();
        let valid = format!("{}, all", names.join(", "));
        let name = q.need("model", &valid)?;
        let all = name == "all";
        if !all && !names.contains(&name) {
            return Err(ApiError::bad(
                "model",
                format!("--model {name}: not a model skylum fit fits; valid: {valid}"),
            ));
        }
        {
            let fits = self.fits.lock().unwrap_or_else(|p| p.into_inner());
            if let Some((_, v)) = fits.iter().find(|(n, _)| n == name) {
                return Ok(Response::json(200, v));
            }
        }
        let target = skylum::fit::Target::from_measured(m)
            .map_err(|e| ApiError::status(400, format!("--to {}: {e}", m.name)))?;
        let chosen: Vec<&'static str> = names
            .iter()
            .copied()
            .filter(|n| all || *n == name)
            .collect();
        let mut bases = Vec::new();
        for n in &chosen {
            let base = Model::fit_base(n)
                .map_err(|e| ApiError::status(500, format!("the fit base of {n}: {e}")))?;
            bases.push((*n, base));
        }
        let solved = !all
            && bases.iter().all(|(_, b)| {
                matches!(
                    b.info().fit.map(|f| f.level),
                    Some(skylum::models::FitLevel::Solved { .. })
                )
            });
        let measures = skylum::fit::usable_measures(
            &target,
            &[
                skylum::fit::Measure::Absolute,
                skylum::fit::Measure::Relative,
            ],
            solved,
        );
        let search = skylum::fit::Search::default();
        let mut fits = Vec::new();
        for measure in measures {
            let mut ranked = Vec::new();
            let mut failed = Vec::new();
            for (n, base) in &bases {
                // Every model as `skylum fit --model NAME` fits it (the physical sky's aod seeded
                // by physical-fast, `skylum::fit::physical`).
                let f = skylum::fit::fit_model(&target, base, measure, &search);
                match f {
                    Ok(f) => ranked.push((*n, f)),
                    Err(e) if all => failed.push((*n, e.to_string())),
                    Err(e) => return Err(ApiError::bad("model", format!("--model {n}: {e}"))),
                }
            }
            if !all {
                fits.extend(ranked.iter().map(|(_, f)| skylum_render::json::fit_json(f)));
                continue;
            }
            ranked.sort_by(|a, b| a.1.best.score.error.total_cmp(&b.1.best.score.error));
            let mut entries: Vec<serde_json::Value> = ranked
                .iter()
                .enumerate()
                .map(|(k, (n, f))| {
                    let mut v = skylum_render::json::fit_json(f);
                    v["rank"] = (k + 1).into();
                    v["model"] = (*n).into();
                    v
                })
                .collect();
            for (n, why) in failed {
                entries.push(json!({"model": n, "rank": null, "error": why}));
            }
            fits.push(json!({"measure": measure.name(), "ranking": entries}));
        }
        let v = json!({
            "model": name,
            "target": m.name,
            "sun_zenith_deg": degrees(target.sun.zenith()),
            "sun_azimuth_deg": degrees(target.sun.azimuth()),
            "samples": target.directions.len(),
            "excluded": target.excluded,
            "error_definition": "sqrt(sum w ln^2(L/(k M)) / sum w), w = solid angle; absolute k = 1, relative k free",
            "fits": fits,
        });
        self.fits
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push((name.to_string(), v.clone()));
        Ok(Response::json(200, &v))
    }

    /// The request's ticket: its place among the requests of its client and slot.
    fn ticket(&self, q: &Query) -> Result<Ticket, ApiError> {
        let (client, slot, seq) = (q.get("client")?, q.get("slot")?, q.get("seq")?);
        let client = client.unwrap_or("");
        let slot = slot.unwrap_or("");
        // Checked with or without `seq` (API.md: at most 64 bytes each).
        for (k, v) in [("client", client), ("slot", slot)] {
            if v.len() > MAX_ID {
                return Err(ApiError::bad(
                    k,
                    format!("{k}: {} bytes, at most {MAX_ID}", v.len()),
                ));
            }
        }
        let Some(seq) = seq else {
            return Ok(Ticket::always());
        };
        let seq: u64 = seq.parse().map_err(|_| {
            ApiError::bad(
                "seq",
                format!("seq {seq}: expected a whole number 0..=2^64-1"),
            )
        })?;
        self.slots
            .enter(client, slot, seq)
            .ok_or_else(ApiError::superseded)
    }
}

impl Handler for App {
    fn handle(&self, request: &Request) -> Response {
        match self.route(request) {
            Ok(r) => r,
            Err(e) => e.response().with_header("Cache-Control", "no-store"),
        }
    }
}

fn not_found(path: &str) -> ApiError {
    ApiError::status(404, format!("not found: {path}"))
}

/// An embedded asset.
fn asset(name: &str) -> ApiResult {
    let (ctype, bytes) = assets::get(name).ok_or_else(|| not_found(&format!("/assets/{name}")))?;
    Ok(Response::new(200, ctype, bytes.to_vec()).with_header("Cache-Control", "no-cache"))
}

#[cfg(test)]
mod tests;
