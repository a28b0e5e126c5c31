//! A request as the API reads it: its query ([`Query`], keys checked, values parsed as the
//! command line parses them) and its refusal ([`ApiError`]: status, message, key).

use super::*;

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

    pub(super) fn status(status: u16, message: impl Into<String>) -> Self {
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
    pub(super) fn option(e: OptionError) -> Self {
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

    pub(super) fn superseded() -> Self {
        Self {
            status: 409,
            message: "superseded: a newer request of this client and slot arrived".into(),
            param: Some("seq".into()),
            key: None,
        }
    }
}

pub(super) type ApiResult = Result<Response, ApiError>;

/// The decoded query of one request.
#[derive(Debug, Clone)]
pub struct Query {
    pairs: Vec<(String, String)>,
}

/// The endpoints whose answers are kept for repeated requests.
pub(super) const CACHED: &[&str] = &[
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
pub(super) fn spec_key(spec: &str) -> Option<String> {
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
pub(super) fn sky_of(key: &str, flag: &'static str, m: &Model, sun: Sun) -> Result<Sky, ApiError> {
    options::sky(flag, m, sun).map_err(|e| ApiError::bad(key, e.message))
}
