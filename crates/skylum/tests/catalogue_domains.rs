//! The catalogue's typed domains (what the viewer and Python build their forms from) agree with
//! what the spec parser accepts: at every bound of every numeric parameter of every model, a
//! value just inside is accepted (or refused only for another reason than this key's range) and
//! a value just outside is refused with an error naming the key; every choice is accepted.

use skylum::models::{catalogue, Domain, Model};

/// A spec of `model` in which `key` may be set alone: the parameters it must come with.
fn base(model: &str, key: &str) -> String {
    match (model, key) {
        ("perez", "epsilon" | "delta" | "Dv" | "clamps") => "perez:epsilon=3,delta=0.2".into(),
        ("perez", "dnv" | "dhv") => "perez:dnv=60000,dhv=20000,doy=172".into(),
        ("perez", _) => "perez:dni=600,dhi=150,doy=172".into(),
        ("cie", "zenith") => "cie:type=12,Dv=20000".into(),
        ("cie", "solar_constant") => "cie:type=12,DvEv=0.3".into(),
        ("cie", _) => "cie:type=12".into(),
        ("preetham" | "preetham-cie", _) => format!("{model}:T=3"),
        ("hosek", _) => "hosek:T=3,albedo=0.1".into(),
        _ => model.into(),
    }
}

/// `base` with `key=value` (replacing the key where the base gives it).
fn with(base: &str, key: &str, value: &str) -> String {
    let (name, rest) = base.split_once(':').unwrap_or((base, ""));
    let mut pairs: Vec<String> = rest
        .split(',')
        .filter(|p| !p.is_empty() && p.split('=').next() != Some(key))
        .map(String::from)
        .collect();
    // A physical sky takes T= or aod=, not both.
    if name == "physical" && (key == "T" || key == "aod") {
        pairs.retain(|p| !p.starts_with("aod=") && !p.starts_with("T="));
    }
    pairs.push(format!("{key}={value}"));
    format!("{name}:{}", pairs.join(","))
}

fn eps(v: f64) -> f64 {
    1e-6 * (1.0 + v.abs())
}

#[test]
fn typed_domains_agree_with_the_parser_at_every_bound() {
    let mut checked = 0;
    for m in catalogue() {
        for p in m.params {
            let b = base(m.name, p.key);
            match p.domain {
                Domain::Choice(choices) => {
                    for c in choices {
                        let s = with(&b, p.key, c);
                        assert!(Model::parse(&s).is_ok(), "{s}: {:?}", Model::parse(&s));
                        checked += 1;
                    }
                    let s = with(&b, p.key, "no-such-choice");
                    assert!(Model::parse(&s).is_err(), "{s}");
                }
                Domain::Number {
                    min,
                    min_open,
                    max,
                    max_open,
                    integer,
                } => {
                    let step = |v: f64| if integer { 1.0 } else { eps(v) };
                    let mut inside = Vec::new();
                    let mut outside = Vec::new();
                    if let Some(lo) = min {
                        inside.push(if min_open { lo + step(lo) } else { lo });
                        outside.push(if min_open { lo } else { lo - step(lo) });
                    }
                    if let Some(hi) = max {
                        inside.push(if max_open { hi - step(hi) } else { hi });
                        outside.push(if max_open { hi } else { hi + step(hi) });
                    }
                    if integer {
                        outside.push(min.unwrap_or(0.0) + 0.5);
                    }
                    outside.push(f64::NAN);
                    for v in inside {
                        assert!(p.domain.contains(v), "{} {}: {v}", m.name, p.key);
                        let s = with(&b, p.key, &format!("{v}"));
                        if let Err(e) = Model::parse(&s) {
                            panic!(
                                "{s}: inside the catalogue's domain of {}, refused: {e}",
                                p.key
                            );
                        }
                        checked += 1;
                    }
                    for v in outside {
                        assert!(!p.domain.contains(v), "{} {}: {v}", m.name, p.key);
                        let s = with(&b, p.key, &format!("{v}"));
                        match Model::parse(&s) {
                            Ok(_) => panic!("{s}: outside the domain of {}, accepted", p.key),
                            Err(e) => assert!(e.to_string().contains(p.key), "{s}: {e}"),
                        }
                        checked += 1;
                    }
                }
            }
            // A slider runs inside the domain.
            if let Some(sl) = p.slider {
                for v in [sl.min, sl.max] {
                    assert!(
                        p.domain.contains(v)
                            || matches!(p.domain, Domain::Number { min: Some(lo), min_open: true, .. } if v == lo),
                        "{} {}: slider end {v} outside the domain",
                        m.name,
                        p.key
                    );
                }
                assert!(sl.min < sl.max && (!sl.log || sl.min > 0.0));
            }
        }
    }
    assert!(checked > 60, "{checked} checks");
}

#[test]
fn required_parameters_have_no_default() {
    for m in catalogue() {
        for p in m.params.iter().filter(|p| p.required) {
            assert!(p.default.is_none(), "{} {}", m.name, p.key);
            // The model's example gives it.
            assert!(
                m.example.contains(&format!("{}=", p.key)),
                "{} {}",
                m.name,
                p.key
            );
        }
    }
}
