//! Query strings: `application/x-www-form-urlencoded` pairs (`+` is a space, `%XX` a byte),
//! decoded as UTF-8, every key one of the viewer's.

/// A decoding failure: the message, and the key it is about (empty when none).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QueryError {
    /// The query key.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

/// Percent-decodes one component (`+` as space).
pub fn decode(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                // Two hex digits exactly (RFC 3986 section 2.1): `from_str_radix` alone would
                // also take a sign, `%+1`.
                let hex = bytes
                    .get(i + 1..i + 3)
                    .filter(|h| h.iter().all(u8::is_ascii_hexdigit))
                    .and_then(|h| std::str::from_utf8(h).ok())
                    .and_then(|h| u8::from_str_radix(h, 16).ok());
                match hex {
                    Some(b) => {
                        out.push(b);
                        i += 2;
                    }
                    None => return Err(format!("bad percent escape in '{text}'")),
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8(out).map_err(|_| format!("'{text}' is not UTF-8 once decoded"))
}

/// The pairs of a query string, in order, decoded.
pub fn parse(query: &str) -> Result<Vec<(String, String)>, QueryError> {
    let mut out = Vec::new();
    for part in query.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = part.split_once('=').unwrap_or((part, ""));
        let key = decode(k).map_err(|m| QueryError {
            key: String::new(),
            message: m,
        })?;
        let value = decode(v).map_err(|m| QueryError {
            key: key.clone(),
            message: m,
        })?;
        out.push((key, value));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_percent_escape_is_two_hex_digits() {
        assert_eq!(super::decode("a%2Bb").unwrap(), "a+b");
        for bad in ["%+1", "%-1", "% 1", "%1", "%g0"] {
            assert!(super::decode(bad).is_err(), "{bad}");
        }
    }

    use super::*;

    #[test]
    fn pairs_decode() {
        assert_eq!(
            parse("spec=preetham%3AT%3D2.4&spec=cie:type=12&x=a+b&flag").unwrap(),
            vec![
                ("spec".into(), "preetham:T=2.4".into()),
                ("spec".into(), "cie:type=12".into()),
                ("x".into(), "a b".into()),
                ("flag".into(), "".into()),
            ]
        );
        assert!(parse("a=%zz").is_err());
        assert!(parse("a=%ff").is_err());
        assert_eq!(decode("%C3%A9").unwrap(), "é");
    }
}
