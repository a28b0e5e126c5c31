//! A physical sky gives the same bits with its tables attached (as from the on-disk cache) and
//! without them: without, the two nodes around its sun are solved and stored as the tables
//! store them, and interpolated the same way. (Before, a sky without tables solved its own sun
//! and differed from the cached one by about 2e-4: `skylum eval` printed another zenith
//! luminance once the cache held the atmosphere.)

use skylum::angles::{SkyDirection, Sun};
use skylum::models::{Model, Sky};
use std::sync::Arc;

fn physical(spec: &str) -> skylum::models::physical::Physical {
    match Model::parse(spec).unwrap() {
        Model::Physical(p) => p,
        _ => unreachable!(),
    }
}

#[test]
fn a_sky_with_and_without_tables_gives_the_same_bits() {
    let p = physical("physical:aod=0.2,alpha=1.1");
    let tables = Arc::new(p.precompute(&mut |_, _| {}));
    let with = p.clone().with_tables(tables).unwrap();
    let dirs: Vec<SkyDirection> = [
        (0.0, 0.0),
        (30.0, 180.0),
        (60.0, 37.0),
        (89.5, 300.0),
        (90.0, 0.0),
    ]
    .iter()
    .map(|&(z, a)| SkyDirection::from_degrees(z, a).unwrap())
    .collect();
    // Between nodes, on a node, at the zenith and the horizon.
    for sz in [37.0, 30.0, 0.0, 87.3, 90.0] {
        let sun = Sun::from_degrees(sz, 20.0).unwrap();
        let (a, b) = (
            Model::Physical(p.clone()).sky(sun).unwrap(),
            Model::Physical(with.clone()).sky(sun).unwrap(),
        );
        for d in &dirs {
            let (sa, sb) = (a.sample(d), b.sample(d));
            assert_eq!(
                sa.luminance.unwrap().to_bits(),
                sb.luminance.unwrap().to_bits(),
                "sun {sz}, {d:?}: {sa:?} vs {sb:?}"
            );
            assert_eq!(sa.chromaticity, sb.chromaticity, "sun {sz}, {d:?}");
            let nms = [450.0, 555.0, 700.0];
            assert_eq!(
                a.spectral_radiance(d, &nms).unwrap(),
                b.spectral_radiance(d, &nms).unwrap()
            );
        }
        if let (Sky::Physical(a), Sky::Physical(b)) = (&a, &b) {
            assert_eq!(a.direct_normal(), b.direct_normal());
        }
    }
}

#[test]
fn the_exact_solve_differs_only_by_the_interpolation() {
    let p = physical("physical:aod=0.2,alpha=1.1");
    let sun = Sun::from_degrees(37.0, 0.0).unwrap();
    let (a, e) = (p.at(sun), p.at_exact(sun));
    let z = SkyDirection::ZENITH;
    let r = a.sample(&z).luminance.unwrap() / e.sample(&z).luminance.unwrap() - 1.0;
    assert!(r.abs() < 1e-3 && r != 0.0, "{r}");
    // On a node the two agree to the f32 storage of the tables.
    let sun = Sun::from_degrees(30.0, 0.0).unwrap();
    let r = p.at(sun).sample(&z).luminance.unwrap() / p.at_exact(sun).sample(&z).luminance.unwrap()
        - 1.0;
    assert!(r.abs() < 1e-6, "{r}");
}
