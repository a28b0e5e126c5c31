//! The model spec grammar: `NAME[:key=value,...]`, e.g. `preetham:T=2.4,coefficients=code`.
//!
//! Parsing a spec only splits it; each model reads its own parameters through [`SpecParams`],
//! which refuses keys the model does not take and values it cannot read, naming them.

use crate::error::{Error, Range};

/// A spec split into its model name and `key=value` pairs (in order).
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The model name, e.g. `preetham`.
    pub name: String,
    /// The parameters as written.
    pub params: Vec<(String, String)>,
}

impl Spec {
    /// Splits `NAME[:key=value,...]`. Whitespace around names, keys and values is ignored.
    pub fn parse(text: &str) -> Result<Self, Error> {
        let text = text.trim();
        let (name, rest) = match text.split_once(':') {
            Some((n, r)) => (n.trim(), Some(r)),
            None => (text, None),
        };
        if name.is_empty() {
            return Err(Error::Invalid {
                parameter: "model spec".into(),
                value: text.into(),
                expected: "NAME[:key=value,...], e.g. preetham:T=2.4".into(),
            });
        }
        let mut params: Vec<(String, String)> = Vec::new();
        if let Some(rest) = rest {
            for item in rest.split(',') {
                let item = item.trim();
                if item.is_empty() {
                    continue;
                }
                let Some((k, v)) = item.split_once('=') else {
                    return Err(Error::Invalid {
                        parameter: format!("model spec '{text}'"),
                        value: item.into(),
                        expected: "key=value pairs separated by commas, e.g. preetham:T=2.4".into(),
                    });
                };
                let (k, v) = (k.trim(), v.trim());
                if params.iter().any(|(pk, _)| pk == k) {
                    return Err(Error::Invalid {
                        parameter: format!("model spec '{text}'"),
                        value: item.into(),
                        expected: format!("each parameter once; '{k}' is given twice"),
                    });
                }
                params.push((k.to_string(), v.to_string()));
            }
        }
        Ok(Spec {
            name: name.to_ascii_lowercase(),
            params,
        })
    }
}

pub use crate::error::spec_number;

/// Levenshtein distance between two short strings (parameter keys), by characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let subst = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = subst.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The known key a mistyped `key` most likely meant: the same key in another case, else the
/// nearest by edit distance when it is at most 2 (and less than the key's length, so a one-letter
/// key is not "corrected" into any other).
pub fn suggest_key(key: &str, known: &[&'static str]) -> Option<&'static str> {
    if let Some(k) = known.iter().find(|k| k.eq_ignore_ascii_case(key)) {
        return Some(k);
    }
    let lower = key.to_ascii_lowercase();
    known
        .iter()
        .map(|k| (edit_distance(&lower, &k.to_ascii_lowercase()), *k))
        .filter(|(d, _)| *d <= 2 && *d < key.chars().count())
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// A model's view of a spec's parameters: it takes the keys it knows and then calls
/// [`SpecParams::finish`], which refuses whatever is left.
#[derive(Debug)]
pub struct SpecParams {
    model: &'static str,
    known: Vec<&'static str>,
    params: Vec<(String, String, bool)>,
}

impl SpecParams {
    /// The parameters of `spec`, read by `model`, which takes the keys `known`.
    pub fn new(model: &'static str, known: &[&'static str], spec: &Spec) -> Self {
        Self {
            model,
            known: known.to_vec(),
            params: spec
                .params
                .iter()
                .map(|(k, v)| (k.clone(), v.clone(), false))
                .collect(),
        }
    }

    /// The model these parameters are for.
    pub fn model(&self) -> &'static str {
        self.model
    }

    fn take(&mut self, key: &str) -> Option<String> {
        self.params
            .iter_mut()
            .find(|(k, _, used)| !*used && k == key)
            .map(|(_, v, used)| {
                *used = true;
                v.clone()
            })
    }

    /// Whether `key` was given (without consuming it).
    pub fn has(&self, key: &str) -> bool {
        self.params.iter().any(|(k, _, _)| k == key)
    }

    /// A number, if given; must be finite and within `valid`.
    pub fn number(&mut self, key: &'static str, valid: &Range) -> Result<Option<f64>, Error> {
        let Some(text) = self.take(key) else {
            return Ok(None);
        };
        let v: f64 = text.parse().map_err(|_| Error::Invalid {
            parameter: format!("{}:{key}", self.model),
            value: text.clone(),
            expected: format!("a number, {valid}"),
        })?;
        if !valid.contains(v) {
            return Err(Error::out_of_range(
                format!("{}:{key}", self.model),
                v,
                valid.clone(),
            ));
        }
        Ok(Some(v))
    }

    /// A number that must be given. When it is missing but a key the model does not take was
    /// given in its place (`t=2.4` for `T`), the error is about that key, with the suggestion.
    pub fn required_number(&mut self, key: &'static str, valid: &Range) -> Result<f64, Error> {
        if let Some(v) = self.number(key, valid)? {
            return Ok(v);
        }
        self.unknown_key_error()?;
        Err(Error::MissingParameter {
            model: self.model,
            key,
            help: format!("give {key}=VALUE with VALUE {valid}"),
        })
    }

    /// An error for the first given key that the model does not take, if any.
    fn unknown_key_error(&self) -> Result<(), Error> {
        if let Some((k, _, _)) = self
            .params
            .iter()
            .find(|(k, _, used)| !*used && !self.known.contains(&k.as_str()))
        {
            return Err(Error::UnknownParameter {
                model: self.model,
                key: k.clone(),
                known: self.known.clone(),
                suggestion: suggest_key(k, &self.known),
            });
        }
        Ok(())
    }

    /// One of a fixed set of words, if given.
    pub fn choice(
        &mut self,
        key: &'static str,
        choices: &[&'static str],
    ) -> Result<Option<&'static str>, Error> {
        let Some(text) = self.take(key) else {
            return Ok(None);
        };
        choices
            .iter()
            .find(|c| c.eq_ignore_ascii_case(&text))
            .copied()
            .map(Some)
            .ok_or_else(|| Error::Invalid {
                parameter: format!("{}:{key}", self.model),
                value: text,
                expected: format!("one of {}", choices.join(", ")),
            })
    }

    /// Refuses any parameter no one took, suggesting the key it most likely meant.
    pub fn finish(self) -> Result<(), Error> {
        self.unknown_key_error()?;
        if let Some((k, _, _)) = self.params.iter().find(|(_, _, used)| !*used) {
            // A key the model knows but did not read here (it does not apply with the others).
            return Err(Error::UnknownParameter {
                model: self.model,
                key: k.clone(),
                known: self.known.clone(),
                suggestion: None,
            });
        }
        Ok(())
    }
}

/// `v` rounded to `n` significant digits (so that specs print short and read back the same:
/// a fitted `Lz` or `Dv`).
///
/// ```
/// assert_eq!(skylum::spec::round_sig(4321.0004, 6), 4321.0);
/// ```
pub fn round_sig(v: f64, n: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let p = n - 1 - v.abs().log10().floor() as i32;
    let s = 10f64.powi(p);
    (v * s).round() / s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_name_and_params() {
        let s = Spec::parse(" preetham : T=2.4, coefficients = code ").unwrap();
        assert_eq!(s.name, "preetham");
        assert_eq!(
            s.params,
            vec![
                ("T".to_string(), "2.4".to_string()),
                ("coefficients".to_string(), "code".to_string())
            ]
        );
        assert_eq!(Spec::parse("cie").unwrap().params, vec![]);
    }

    #[test]
    fn refuses_malformed() {
        assert!(Spec::parse("").is_err());
        assert!(Spec::parse(":T=1").is_err());
        assert!(Spec::parse("preetham:T").is_err());
        assert!(Spec::parse("preetham:T=1,T=2").is_err());
    }

    #[test]
    fn numbers_are_checked() {
        let s = Spec::parse("m:T=nan,U=abc,V=0.5,W=1").unwrap();
        let mut p = SpecParams::new("m", &["T", "U", "V"], &s);
        let r = Range::at_least(1.0, "");
        assert!(p.number("T", &r).is_err());
        let e = p.number("U", &r).unwrap_err().to_string();
        assert!(e.contains("m:U") && e.contains("abc"), "{e}");
        let e = p.number("V", &r).unwrap_err().to_string();
        assert!(e.contains(">= 1"), "{e}");
        let e = p.finish().unwrap_err().to_string();
        assert!(e.contains("'W'"), "{e}");
    }

    #[test]
    fn unknown_keys_get_a_suggestion() {
        assert_eq!(suggest_key("t", &["T", "coefficients"]), Some("T"));
        assert_eq!(
            suggest_key("coeficients", &["T", "coefficients"]),
            Some("coefficients")
        );
        assert_eq!(suggest_key("lz", &["type", "Lz", "Dv"]), Some("Lz"));
        assert_eq!(suggest_key("x", &["T", "coefficients"]), None);
        assert_eq!(suggest_key("turbidity", &["T", "coefficients"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        let s = Spec::parse("m:t=2.4").unwrap();
        let mut p = SpecParams::new("m", &["T"], &s);
        let e = p
            .required_number("T", &Range::at_least(1.0, ""))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "unknown parameter 't' (did you mean 'T'?) for model 'm': its parameters are T"
        );
    }
}
