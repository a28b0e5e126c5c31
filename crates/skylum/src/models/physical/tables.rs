//! The precomputed data of one atmosphere: the multiple-scattering radiance at the ground for a
//! grid of sun zenith angles, and its (de)serialisation.
//!
//! What depends on the sun only smoothly (light scattered two or more times) is solved once per
//! atmosphere at [`Tables::SUN_NODES`] sun zenith angles (0..=90 deg, evenly spaced) and
//! interpolated linearly in between; single scattering, which carries the sharp structure, is
//! computed for each sun exactly ([`super::solver::single_scattering`]). The core has no I/O:
//! [`Tables::to_bytes`] and [`Tables::from_bytes`] give a simple versioned binary form keyed by
//! every parameter (the model's canonical spec, the solver's resolution and
//! [`TABLE_VERSION`]); the command line keeps the files.
//!
//! Format (little-endian): the 8 bytes `SKYLUMPT`, `u32` version, `u32` key length, the key
//! (UTF-8), `u32` sun nodes, `u32` bands, `u32` view nodes, `u32` modes, `u32` max orders,
//! `u8` converged, then `f64` sun zenith angles (radians) and the values as `f32`,
//! `[sun][band][view][mode]`, and an FNV-1a 64 checksum of everything before it.

use super::atmosphere::{Optics, N_BANDS};
use super::solver::{multiple_scattering, GroundField, Resolution};
use crate::error::Error;

/// The version of the tables' content and format: raised whenever the solver, its defaults or
/// the format change, so that no stale cache is read.
pub const TABLE_VERSION: u32 = 1;

const MAGIC: &[u8; 8] = b"SKYLUMPT";

/// The multiple-scattering tables of one atmosphere.
#[derive(Debug, Clone, PartialEq)]
pub struct Tables {
    key: String,
    sun_zeniths: Vec<f64>,
    fields: Vec<GroundField>,
}

/// FNV-1a 64 of `bytes` (Fowler, Noll, Vo).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The interval `[z[i], z[i + 1]]` of the increasing nodes `z` (at least two) that a sun at
/// zenith angle `theta_s` is interpolated in: the first or last one beyond the ends.
fn interval(z: &[f64], theta_s: f64) -> usize {
    z[1..z.len() - 1]
        .iter()
        .take_while(|&&v| v <= theta_s)
        .count()
}

impl Tables {
    /// Sun zenith nodes of [`Tables::compute`].
    pub const SUN_NODES: usize = 19;

    /// Solves the atmosphere at [`Tables::SUN_NODES`] sun angles. `progress(done, total)` is
    /// called after each. The tables come back as [`Tables::to_bytes`] stores them (the values
    /// rounded to `f32`, about 6e-8 relative; the convergence of the whole set in each field),
    /// so that tables computed now and tables read from a cache give the same bits (a figure
    /// made with either is the same file).
    pub fn compute(
        key: String,
        optics: &Optics,
        res: &Resolution,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Self {
        let n = Self::SUN_NODES;
        let sun_zeniths: Vec<f64> = (0..n).map(Self::node).collect();
        let mut fields = Vec::with_capacity(n);
        for (i, &z) in sun_zeniths.iter().enumerate() {
            fields.push(multiple_scattering(optics, res, z.cos()));
            progress(i + 1, n);
        }
        let solved = Self {
            key,
            sun_zeniths,
            fields,
        };
        Self::from_bytes(&solved.to_bytes(), &solved.key).expect("a table's own bytes read back")
    }

    /// The sun zenith angle of node `i` of [`Tables::compute`] (radians): `pi/2 i / (n - 1)`.
    fn node(i: usize) -> f64 {
        std::f64::consts::FRAC_PI_2 * i as f64 / (Self::SUN_NODES - 1) as f64
    }

    /// The two nodes of [`Tables::compute`] around a sun at zenith angle `theta_s` (radians),
    /// solved and stored as the full tables store them (values rounded to `f32`), so that
    /// [`Tables::field_at`] of these two gives the same bits as that of the full tables: what
    /// a sky of an atmosphere whose tables are not at hand is made from, so that its numbers do
    /// not depend on what the cache holds. Two solves instead of one (about twice the time of
    /// a direct solve); the convergence is that of the two nodes (the full tables report that
    /// of all 19).
    pub fn bracketing(key: String, optics: &Optics, res: &Resolution, theta_s: f64) -> Self {
        let n = Self::SUN_NODES;
        let z: Vec<f64> = (0..n).map(Self::node).collect();
        let i = interval(&z, theta_s);
        let (za, zb) = (z[i], z[i + 1]);
        let (fa, fb) = std::thread::scope(|s| {
            let b = s.spawn(|| multiple_scattering(optics, res, zb.cos()));
            let a = multiple_scattering(optics, res, za.cos());
            (a, b.join().expect("a solve does not panic"))
        });
        let solved = Self {
            key,
            sun_zeniths: vec![za, zb],
            fields: vec![fa, fb],
        };
        Self::from_bytes(&solved.to_bytes(), &solved.key).expect("a table's own bytes read back")
    }

    /// Tables from fields solved at the given sun zenith angles (radians, increasing, at least
    /// two); for studies of the interpolation.
    pub fn from_fields(key: String, sun_zeniths: Vec<f64>, fields: Vec<GroundField>) -> Self {
        assert!(sun_zeniths.len() >= 2 && sun_zeniths.len() == fields.len());
        Self {
            key,
            sun_zeniths,
            fields,
        }
    }

    /// The sun zenith angles of the nodes (radians).
    pub fn sun_zeniths(&self) -> &[f64] {
        &self.sun_zeniths
    }

    /// The key these tables were computed for.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// Whether every solve converged; the most orders any needed.
    pub fn convergence(&self) -> (bool, usize) {
        (
            self.fields.iter().all(|f| f.converged),
            self.fields.iter().map(|f| f.orders).max().unwrap_or(0),
        )
    }

    /// The field for a sun at zenith angle `theta_s` (radians), linear between the nodes.
    pub fn field_at(&self, theta_s: f64) -> GroundField {
        let z = &self.sun_zeniths;
        let i = interval(z, theta_s);
        let t = ((theta_s - z[i]) / (z[i + 1] - z[i])).clamp(0.0, 1.0);
        let (a, b) = (&self.fields[i], &self.fields[i + 1]);
        GroundField {
            values: a
                .values
                .iter()
                .zip(&b.values)
                .map(|(x, y)| x + t * (y - x))
                .collect(),
            views: a.views,
            modes: a.modes,
            orders: a.orders.max(b.orders),
            converged: a.converged && b.converged,
        }
    }

    /// Size in bytes of [`Tables::to_bytes`].
    pub fn byte_len(&self) -> usize {
        self.to_bytes().len()
    }

    /// The binary form (see the module documentation).
    pub fn to_bytes(&self) -> Vec<u8> {
        let f0 = &self.fields[0];
        let mut out = Vec::new();
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&TABLE_VERSION.to_le_bytes());
        out.extend_from_slice(&(self.key.len() as u32).to_le_bytes());
        out.extend_from_slice(self.key.as_bytes());
        let (conv, orders) = self.convergence();
        for v in [self.sun_zeniths.len(), N_BANDS, f0.views, f0.modes, orders] {
            out.extend_from_slice(&(v as u32).to_le_bytes());
        }
        out.push(u8::from(conv));
        for z in &self.sun_zeniths {
            out.extend_from_slice(&z.to_le_bytes());
        }
        for f in &self.fields {
            for v in &f.values {
                out.extend_from_slice(&(*v as f32).to_le_bytes());
            }
        }
        let sum = fnv1a64(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    /// Reads [`Tables::to_bytes`]; refuses another version, another key, a wrong size or
    /// checksum (the error says which).
    pub fn from_bytes(bytes: &[u8], expected_key: &str) -> Result<Self, Error> {
        let bad = |what: String| Error::Invalid {
            parameter: "physical tables".into(),
            value: what,
            expected: format!("skylum physical tables version {TABLE_VERSION} for this key"),
        };
        if bytes.len() < 8 + 4 + 4 + 8 || &bytes[..8] != MAGIC {
            return Err(bad("not a skylum tables file".into()));
        }
        let body = &bytes[..bytes.len() - 8];
        let sum = u64::from_le_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
        if fnv1a64(body) != sum {
            return Err(bad("checksum mismatch (truncated or damaged)".into()));
        }
        let mut pos = 8;
        let u32_at = |pos: &mut usize| -> Result<u32, Error> {
            let s = body
                .get(*pos..*pos + 4)
                .ok_or_else(|| bad("truncated header".into()))?;
            *pos += 4;
            Ok(u32::from_le_bytes(s.try_into().expect("4 bytes")))
        };
        let version = u32_at(&mut pos)?;
        if version != TABLE_VERSION {
            return Err(bad(format!("version {version}")));
        }
        let klen = u32_at(&mut pos)? as usize;
        let key = body
            .get(pos..pos + klen)
            .and_then(|k| std::str::from_utf8(k).ok())
            .ok_or_else(|| bad("bad key".into()))?
            .to_string();
        pos += klen;
        if key != expected_key {
            return Err(bad(format!("tables for '{key}'")));
        }
        let nsun = u32_at(&mut pos)? as usize;
        let nb = u32_at(&mut pos)? as usize;
        let nv = u32_at(&mut pos)? as usize;
        let nm = u32_at(&mut pos)? as usize;
        let orders = u32_at(&mut pos)? as usize;
        let conv = *body
            .get(pos)
            .ok_or_else(|| bad("truncated header".into()))?
            == 1;
        pos += 1;
        if nb != N_BANDS || nsun < 2 {
            return Err(bad(format!("{nsun} suns x {nb} bands")));
        }
        let need = pos + nsun * 8 + nsun * nb * nv * nm * 4;
        if body.len() != need {
            return Err(bad(format!("{} bytes, expected {need}", body.len())));
        }
        let mut sun_zeniths = Vec::with_capacity(nsun);
        for _ in 0..nsun {
            sun_zeniths.push(f64::from_le_bytes(
                body[pos..pos + 8].try_into().expect("8 bytes"),
            ));
            pos += 8;
        }
        let mut fields = Vec::with_capacity(nsun);
        for _ in 0..nsun {
            let n = nb * nv * nm;
            let values = body[pos..pos + 4 * n]
                .chunks_exact(4)
                .map(|c| f64::from(f32::from_le_bytes(c.try_into().expect("4 bytes"))))
                .collect();
            pos += 4 * n;
            fields.push(GroundField {
                values,
                views: nv,
                modes: nm,
                orders,
                converged: conv,
            });
        }
        Ok(Self {
            key,
            sun_zeniths,
            fields,
        })
    }
}
