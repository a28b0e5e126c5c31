//! The API's unit tests.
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
