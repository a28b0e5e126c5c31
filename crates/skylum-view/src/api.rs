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

/// A refused request: status, message, and the query key (and spec key) it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// HTTP status.
    pub status: u16,
    /// The message (for bad input, the command line's).
    pub message: String,
    /// The query key at fault.
    pub param: Option<String>,
    /// The key inside a spec at fault (e.g. `T` of `preetham:T=0.5`).
    pub key: Option<String>,
}

impl ApiError {
    /// A 400 about `param`.
    pub fn bad(param: &str, message: impl Into<String>) -> Self {
        Self {
            status: 400,
            message: message.into(),
            param: Some(param.to_string()),
            key: None,
        }
    }

    fn status(status: u16, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
            param: None,
            key: None,
        }
    }

    /// As a JSON response.
    pub fn response(&self) -> Response {
        let mut v = json!({ "error": self.message });
        if let Some(p) = &self.param {
            v["param"] = json!(p);
        }
        if let Some(k) = &self.key {
            v["key"] = json!(k);
        }
        Response::json(self.status, &v)
    }

    /// A bad option, blamed on the query key that carries it.
    fn option(e: OptionError) -> Self {
        let param = match e.option {
            "--sun-zenith" => "sun_zenith",
            "--sun-azimuth" => "sun_azimuth",
            "--lat" => "lat",
            "--lon" => "lon",
            "--time" => "time",
            "--sun-algorithm" => "sun_algorithm",
            "--projection" => "projection",
            "--orientation" => "orientation",
            "--size" => "size",
            "--lower" => "lower",
            "--a" => "a",
            "--b" => "b",
            _ => "spec",
        };
        Self::bad(param, e.message)
    }

    fn superseded() -> Self {
        Self {
            status: 409,
            message: "superseded: a newer request of this client and slot arrived".into(),
            param: Some("seq".into()),
            key: None,
        }
    }
}

type ApiResult = Result<Response, ApiError>;

/// The decoded query of one request.
#[derive(Debug, Clone)]
pub struct Query {
    pairs: Vec<(String, String)>,
}

/// The endpoints whose answers are kept for repeated requests.
const CACHED: &[&str] = &[
    "sky",
    "map.png",
    "split.png",
    "ratio.png",
    "cut.json",
    "eval.json",
];

impl Query {
    /// The key of a response in the cache: the endpoint and every pair but the supersession
    /// ones, sorted.
    pub fn cache_key(&self, endpoint: &str) -> String {
        let mut pairs: Vec<&(String, String)> = self
            .pairs
            .iter()
            .filter(|(k, _)| !matches!(k.as_str(), "client" | "slot" | "seq"))
            .collect();
        pairs.sort();
        let mut key = endpoint.to_string();
        for (k, v) in pairs {
            key.push('\u{0}');
            key.push_str(k);
            key.push('=');
            key.push_str(v);
        }
        key
    }

    /// Decodes and checks the keys of a query string.
    pub fn parse(raw: &str) -> Result<Self, ApiError> {
        let pairs = crate::query::parse(raw).map_err(|e| ApiError::bad(&e.key, e.message))?;
        for (k, _) in &pairs {
            if !KEYS.contains(&k.as_str()) {
                return Err(ApiError::bad(
                    k,
                    format!("unknown parameter '{k}'; known: {}", KEYS.join(", ")),
                ));
            }
        }
        Ok(Self { pairs })
    }

    /// Every value of `key`, in order.
    pub fn all(&self, key: &str) -> Vec<&str> {
        self.pairs
            .iter()
            .filter(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
            .collect()
    }

    /// The one value of `key`; given twice is an error.
    pub fn get(&self, key: &str) -> Result<Option<&str>, ApiError> {
        let v = self.all(key);
        match v.len() {
            0 => Ok(None),
            1 => Ok(Some(v[0])),
            _ => Err(ApiError::bad(
                key,
                format!("{key} is given {} times: give it once", v.len()),
            )),
        }
    }

    /// The value of `key`, required.
    pub fn need(&self, key: &str, what: &str) -> Result<&str, ApiError> {
        self.get(key)?
            .ok_or_else(|| ApiError::bad(key, format!("{key} is needed: {what}")))
    }

    /// A number (`flag` names it as the command line does, for the message).
    pub fn number(&self, key: &str, flag: &str) -> Result<Option<f64>, ApiError> {
        self.get(key)?
            .map(|v| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| ApiError::bad(key, format!("{flag} {v}: not a number")))
            })
            .transpose()
    }

    /// A whole number.
    pub fn integer(&self, key: &str, flag: &str) -> Result<Option<usize>, ApiError> {
        self.get(key)?
            .map(|v| {
                v.trim().parse::<usize>().map_err(|_| {
                    ApiError::bad(key, format!("{flag} {v}: not a whole number of pixels"))
                })
            })
            .transpose()
    }

    /// A yes/no flag: absent, `0`/`false` no; empty, `1`/`true` yes.
    pub fn flag(&self, key: &str) -> Result<bool, ApiError> {
        match self.get(key)? {
            None | Some("0") | Some("false") => Ok(false),
            Some("") | Some("1") | Some("true") => Ok(true),
            Some(v) => Err(ApiError::bad(key, format!("{key}={v}: expected 1 or 0"))),
        }
    }

    /// The sun options (`sun_zenith`, `sun_azimuth`, or `lat`, `lon`, `time`,
    /// `sun_algorithm`).
    pub fn sun_options(&self) -> Result<SunOptions, ApiError> {
        Ok(SunOptions {
            sun_zenith: self.number("sun_zenith", "--sun-zenith")?,
            sun_azimuth: self.number("sun_azimuth", "--sun-azimuth")?,
            lat: self.number("lat", "--lat")?,
            lon: self.number("lon", "--lon")?,
            time: self.get("time")?.map(str::to_string),
            sun_algorithm: self.get("sun_algorithm")?.unwrap_or("spa").to_string(),
        })
    }

    /// The sun, required.
    pub fn sun(&self) -> Result<Sun, ApiError> {
        self.sun_options()?.sun().map_err(ApiError::option)
    }

    /// The map's grid: `size`, `projection`, `orientation` (the sun's azimuth for sun-right).
    pub fn grid(&self, sun_azimuth: f64) -> Result<PixelGrid, ApiError> {
        let size = self.integer("size", "--size")?.unwrap_or(DEFAULT_SIZE);
        options::map_size("--size", size, MIN_SIZE, MAX_SIZE).map_err(ApiError::option)?;
        let projection = options::projection(
            "--projection",
            self.get("projection")?.unwrap_or("stereographic"),
        )
        .map_err(ApiError::option)?;
        let orientation = options::orientation(
            "--orientation",
            self.get("orientation")?.unwrap_or("sun-right"),
            sun_azimuth,
        )
        .map_err(ApiError::option)?;
        Ok(PixelGrid::sky_map(projection, orientation, size))
    }

    /// `scale`: `relative` (the default) or `absolute`.
    pub fn quantity(&self) -> Result<Quantity, ApiError> {
        match self.get("scale")?.unwrap_or("relative") {
            "relative" => Ok(Quantity::RelativePercent),
            "absolute" => Ok(Quantity::Luminance),
            s => Err(ApiError::bad(
                "scale",
                format!("scale {s}: unknown scale; valid: relative, absolute"),
            )),
        }
    }
}

/// The scale of a quantity.
pub fn scale_of(q: Quantity) -> DecadeScale {
    match q {
        Quantity::RelativePercent => RELATIVE_SCALE,
        Quantity::Luminance => ABSOLUTE_SCALE,
    }
}

/// A model from query key `key` (the command line's option `flag`), with the spec key at fault
/// when the library names one.
pub fn model(key: &str, flag: &'static str, spec: &str) -> Result<Model, ApiError> {
    options::model_cached(flag, spec).map_err(|e| {
        let mut err = ApiError::bad(key, e.message);
        err.key = spec_key(spec);
        err
    })
}

/// The key of `spec` that the library's error is about, when it is one of the model's keys.
fn spec_key(spec: &str) -> Option<String> {
    let e = Model::parse(spec).err()?;
    let parameter = match &e {
        skylum::Error::OutOfRange { parameter, .. } | skylum::Error::Invalid { parameter, .. } => {
            parameter.clone()
        }
        _ => return None,
    };
    let name = spec.split(':').next().unwrap_or("").trim();
    let m = skylum::models::catalogue()
        .iter()
        .find(|m| m.name.eq_ignore_ascii_case(name))?;
    // The library names a key as `model:KEY` or `KEY`.
    let parameter = parameter
        .split_once(':')
        .map(|(_, k)| k.to_string())
        .unwrap_or(parameter);
    m.params
        .iter()
        .find(|p| p.key == parameter || parameter.starts_with(&format!("{} ", p.key)))
        .map(|p| p.key.to_string())
}

/// The sky of a model, blamed on `key`.
fn sky_of(key: &str, flag: &'static str, m: &Model, sun: Sun) -> Result<Sky, ApiError> {
    options::sky(flag, m, sun).map_err(|e| ApiError::bad(key, e.message))
}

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

    /// `/api/fit.json?model=preetham|preetham-cie|cie|physical`: the model fitted to the capture
    /// (as `skylum fit --to CAPTURE --model M --format json` fits it: absolute and relative
    /// errors where the capture allows), computed once per model.
    fn fit(&self, q: &Query) -> ApiResult {
        let m = self.capture()?;
        let name = q.need("model", "preetham, preetham-cie, cie or physical")?;
        if !["preetham", "preetham-cie", "cie", "physical"].contains(&name) {
            return Err(ApiError::bad(
                "model",
                format!(
                    "--model {name}: not a model skylum fit fits; valid: preetham, preetham-cie, cie, physical"
                ),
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
        let cie = name == "cie";
        let measures = skylum::fit::usable_measures(
            &target,
            &[
                skylum::fit::Measure::Absolute,
                skylum::fit::Measure::Relative,
            ],
            cie,
        );
        let search = skylum::fit::Search::default();
        let mut fits = Vec::new();
        // The physical sky as `skylum fit --model physical` fits it: one search per target,
        // sharing its solved skies between the measures.
        let base = match Model::parse("physical") {
            Ok(Model::Physical(p)) => p,
            _ => return Err(ApiError::status(500, "the physical model's defaults")),
        };
        let mut aod =
            (name == "physical").then(|| skylum::fit::physical::AodSearch::new(&target, &base));
        for measure in measures {
            let f = match (name, aod.as_mut()) {
                ("preetham", _) => skylum::fit::fit_preetham(
                    &target,
                    skylum::perez::PerezForm::Original,
                    measure,
                    &search,
                ),
                ("preetham-cie", _) => skylum::fit::fit_preetham(
                    &target,
                    skylum::perez::PerezForm::Cie2003,
                    measure,
                    &search,
                ),
                ("physical", Some(aod)) => aod.fit(measure, &search),
                _ => skylum::fit::fit_cie(&target, measure, &search),
            }
            .map_err(|e| ApiError::bad("model", format!("--model {name}: {e}")))?;
            fits.push(skylum_render::json::fit_json(&f));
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

/// `/api/sun?lat&lon&time[&sun_algorithm]`: as `skylum sun --format json` prints it.
fn sun(q: &Query) -> ApiResult {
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
fn sky(q: &Query) -> ApiResult {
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
fn sky_json(m: &Model, s: &Sky, field: &GridField) -> serde_json::Value {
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
fn degrees(rad: f64) -> f64 {
    (rad.to_degrees() * 1e9).round() / 1e9
}

/// Evaluates `sky` on `grid` (or takes it from another request of the same redraw), giving up
/// (409) when the request is superseded.
fn field(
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
fn models_of(q: &Query, keys: &[(&str, &'static str)]) -> Result<Vec<Model>, ApiError> {
    keys.iter()
        .map(|(key, flag)| {
            let spec = q.need(key, "a model spec such as preetham:T=2.4 (see /api/models)")?;
            model(key, flag, spec)
        })
        .collect()
}

/// `/api/map.png?spec&<sun>&<map>[&bare][&download]` and
/// `/api/split.png?upper&lower&<sun>&<map>[&bare][&download]`.
fn map_png(q: &Query, ticket: &Ticket, split: bool, shared: &Fields) -> ApiResult {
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
fn scale_json(q: &Query) -> ApiResult {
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
fn ratio_png(q: &Query, ticket: &Ticket, shared: &Fields) -> ApiResult {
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
fn plot_number(v: Option<f64>) -> serde_json::Value {
    match v {
        Some(v) if v.is_finite() => json_number(v, Precision::DEFAULT),
        _ => serde_json::Value::Null,
    }
}

/// The skies of `spec=` (1..=[`MAX_SKIES`]).
fn skies_of(q: &Query, sun: Sun) -> Result<Vec<(Model, Sky)>, ApiError> {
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
fn cut(q: &Query, measured: Option<&skylum::measured::MeasuredSky>, csv: bool) -> ApiResult {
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
fn eval_json(q: &Query) -> ApiResult {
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
fn map_csv(q: &Query, ticket: &Ticket) -> ApiResult {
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
fn envmap_exr(q: &Query, ticket: &Ticket) -> ApiResult {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_json_is_ascii_and_reads_back() {
        let v = json!({ "message": "θ_s ≤ 12.5° — \u{1F600}\n" });
        let a = ascii_json(&v);
        assert!(a.is_ascii() && !a.contains('\n'), "{a}");
        assert_eq!(serde_json::from_str::<serde_json::Value>(&a).unwrap(), v);
    }

    #[test]
    fn a_superseded_request_gives_up_its_map() {
        let slots = Supersession::default();
        let old = slots.enter("c", "a", 1).unwrap();
        let sun = Sun::from_degrees(50.0, 0.0).unwrap();
        let sky = Model::parse("cie:type=12").unwrap().sky(sun).unwrap();
        let grid = PixelGrid::sky_map(
            skylum::projection::Projection::Stereographic,
            skylum::projection::Orientation::sun_right(0.0),
            64,
        );
        let m = Model::parse("cie:type=12").unwrap();
        let shared = Fields::default();
        assert!(field(&shared, &m, &sky, grid, &old).is_ok());
        let _new = slots.enter("c", "a", 2).unwrap();
        assert_eq!(
            field(&Fields::default(), &m, &sky, grid, &old)
                .unwrap_err()
                .status,
            409
        );
    }

    #[test]
    fn own_hosts() {
        let app = App::new("127.0.0.1:8080".parse().unwrap(), None, 0);
        assert!(app.is_own_host("127.0.0.1:8080"));
        assert!(app.is_own_host("localhost:8080"));
        assert!(app.is_own_host("LOCALHOST:8080"));
        assert!(!app.is_own_host("127.0.0.1:8081"));
        assert!(!app.is_own_host("evil.example:8080"));
        assert!(!app.is_own_host("127.0.0.1"));
        assert!(!app.is_own_host(":8080"));
        assert!(!app.is_own_host("10.0.0.5:8080"));
        let any = App::new("0.0.0.0:8080".parse().unwrap(), None, 0);
        assert!(any.is_own_host("10.0.0.5:8080"));
        assert!(any.is_own_host("[::1]:8080"));
        assert!(!any.is_own_host("evil.example:8080"));
        let v6 = App::new("[::1]:8080".parse().unwrap(), None, 0);
        assert!(v6.is_own_host("[::1]:8080"));
        assert!(v6.is_own_host("localhost:8080"));
    }
}
