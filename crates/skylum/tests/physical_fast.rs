//! `physical-fast` against the physical sky it is fitted to, its spec and domain, its data.

use skylum::angles::{angle_between, SkyDirection, Sun};
use skylum::models::physical_fast::{data, grid::Grid, PhysicalFast};
use skylum::models::{Model, Sky};

/// A small, fixed draw of the accuracy check: atmospheres and suns at random over the
/// domain (not on the fitting grid), 300 random directions of the upper hemisphere each, against
/// `physical:` of the same parameters. The README gives the full check (2000 x 1000).
#[test]
fn matches_the_physical_sky_at_random_points_of_the_domain() {
    let mut state = 20u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut errs = Vec::new();
    let mut worst: f64 = 0.0;
    let mut chroma: f64 = 0.0;
    let mut band_sq = [0.0f64; 48];
    let mut band_n = 0usize;
    for _ in 0..5 {
        let spec = format!(
            "aod={},alpha={},ssa={},ozone={},albedo={}",
            rnd(),
            2.5 * rnd(),
            0.75 + 0.25 * rnd(),
            200.0 + 250.0 * rnd(),
            rnd()
        );
        // The sun up to 85 deg here (the test's worst bound; the README reports the horizon).
        let sun = Sun::from_degrees(85.0 * rnd(), 360.0 * rnd()).unwrap();
        let f = Model::parse(&format!("physical-fast:{spec}"))
            .unwrap()
            .sky(sun)
            .unwrap();
        let p = Model::parse(&format!("physical:{spec}"))
            .unwrap()
            .sky(sun)
            .unwrap();
        for k in 0..300 {
            let d = SkyDirection::from_degrees(rnd().acos().to_degrees(), 360.0 * rnd()).unwrap();
            let (a, b) = (f.sample(&d), p.sample(&d));
            let e = a.luminance.unwrap() / b.luminance.unwrap() - 1.0;
            errs.push(e);
            if angle_between(d.zenith(), d.azimuth(), sun.zenith(), sun.azimuth()).to_degrees()
                > 2.0
            {
                worst = worst.max(e.abs());
            }
            let (ca, cb) = (a.chromaticity.unwrap(), b.chromaticity.unwrap());
            chroma = chroma.max((ca[0] - cb[0]).abs()).max((ca[1] - cb[1]).abs());
            if k % 10 == 0 {
                let (Sky::PhysicalFast(fs), Sky::Physical(ps)) = (&f, &p) else {
                    unreachable!()
                };
                let (la, lb) = (fs.spectral_radiance(&d), ps.spectral_radiance(&d));
                for b in 0..48 {
                    band_sq[b] += (la[b] / lb[b] - 1.0).powi(2);
                }
                band_n += 1;
            }
        }
    }
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    let mut abs: Vec<f64> = errs.iter().map(|e| e.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let median = abs[abs.len() / 2];
    assert!(median <= 0.01, "median {median}");
    assert!(rms <= 0.02, "rms {rms}");
    assert!(worst <= 0.10, "worst {worst}");
    assert!(chroma <= 0.003, "chromaticity {chroma}");
    for (b, s) in band_sq.iter().enumerate() {
        let r = (s / band_n as f64).sqrt();
        assert!(r <= 0.03, "band {b}: rms {r}");
    }
}

/// At a node of the grid (sun 40 deg, aod 0.223 = tau node 3 with alpha 0, ssa 1, ozone 300)
/// the model is its fit alone: within 0.5 % of the physical sky everywhere.
#[test]
fn at_a_node_of_the_grid_it_is_the_fit_alone() {
    let g = Grid::get();
    let spec = format!("aod={},alpha=0,ssa=1,ozone=300,albedo=0", g.taus[3]);
    let sun = Sun::from_degrees(40.0, 0.0).unwrap();
    let f = Model::parse(&format!("physical-fast:{spec}"))
        .unwrap()
        .sky(sun)
        .unwrap();
    let Model::Physical(p) = Model::parse(&format!("physical:{spec}")).unwrap() else {
        unreachable!()
    };
    let p = Sky::Physical(p.at_exact(sun));
    for v in (0..=90).step_by(6) {
        for a in (0..360).step_by(17) {
            let d = SkyDirection::from_degrees(v as f64, a as f64).unwrap();
            let e = f.sample(&d).luminance.unwrap() / p.sample(&d).luminance.unwrap() - 1.0;
            assert!(e.abs() < 5e-3, "view {v} {a}: {e}");
        }
    }
}

/// The sun's beam is the physical sky's own, through the same atmosphere.
#[test]
fn the_sun_is_the_physical_skys_beam() {
    let sun = Sun::from_degrees(60.0, 100.0).unwrap();
    let spec = "aod=0.3,alpha=1.1,ssa=0.9,ozone=350,albedo=0.2";
    let Sky::PhysicalFast(f) = Model::parse(&format!("physical-fast:{spec}"))
        .unwrap()
        .sky(sun)
        .unwrap()
    else {
        unreachable!()
    };
    let Sky::Physical(p) = Model::parse(&format!("physical:{spec}"))
        .unwrap()
        .sky(sun)
        .unwrap()
    else {
        unreachable!()
    };
    assert_eq!(f.direct_normal(), p.direct_normal());
    // Sunlight: the same direct beam, the diffuse within 1 %.
    let (sf, sp) = (f.sunlight(), skylum::models::physical::sunlight(&p));
    for b in 0..48 {
        let e = sf.diffuse_horizontal[b] / sp.diffuse_horizontal[b] - 1.0;
        assert!(e.abs() < 0.01, "band {b}: diffuse {e}");
    }
}

/// The spec: the physical sky's keys and defaults, the domain refused with a pointer to
/// `physical:`, T= as the physical sky's.
#[test]
fn spec_domain_and_turbidity() {
    let m = Model::parse("physical-fast").unwrap();
    assert_eq!(
        m.spec(),
        "physical-fast:aod=0.1,alpha=1.3,ssa=0.95,ozone=300,albedo=0.1"
    );
    assert_eq!(Model::parse(&m.spec()).unwrap(), m);
    // The physical sky's fixed keys at their defaults are taken.
    assert!(Model::parse("physical-fast:g=0.7,altitude=0,aerosol_height=1200").is_ok());
    for bad in [
        "physical-fast:aod=1.5",
        "physical-fast:alpha=3",
        "physical-fast:ssa=0.6",
        "physical-fast:ozone=100",
        "physical-fast:g=0.5",
        "physical-fast:altitude=100",
        "physical-fast:T=15",
    ] {
        let e = Model::parse(bad).unwrap_err().to_string();
        assert!(e.contains("physical:"), "{bad}: {e}");
    }
    let Model::PhysicalFast(f) = Model::parse("physical-fast:T=3").unwrap() else {
        unreachable!()
    };
    let Model::Physical(p) = Model::parse("physical:T=3").unwrap() else {
        unreachable!()
    };
    assert_eq!(f.params().aod, p.params().aod);
    assert_eq!(f.physical(), p);
    // The sun at the horizon is in the domain (the sun below it is no `Sun`).
    let m = PhysicalFast::new(0.1, 1.3, 0.95, 300.0, 0.1).unwrap();
    let sky = m.at(Sun::from_degrees(90.0, 0.0).unwrap()).unwrap();
    let l = sky.sample(&SkyDirection::from_degrees(89.0, 0.0).unwrap());
    assert!(l.luminance.unwrap() > 0.0 && l.luminance.unwrap().is_finite());
}

/// The data built in: decoded, of this grid and physical sky, within the 20 MB.
#[test]
fn the_data_built_in() {
    let d = data().unwrap();
    assert_eq!(d.blocks.len(), Grid::get().sun_zeniths_deg.len());
    assert!(d.bytes <= 20_000_000, "{} bytes", d.bytes);
    assert!(d.header.contains("made by: skylum physical sweep --fast"));
    assert!(d.header.contains(&format!(
        "physics: {}",
        skylum::models::physical_fast::sweep::SweepBlock::physics_key()
    )));
    // A truncated or altered file is refused, naming what it is.
    let bytes = skylum::models::physical_fast::data_bytes();
    let e = data::FastData::decode(&bytes[..bytes.len() - 3], "the test's copy")
        .unwrap_err()
        .to_string();
    assert!(e.contains("the test's copy"), "{e}");
}

/// Fitted to a physical sky, the aod comes back (the atmosphere search, physical-fast's skies).
#[test]
fn fits_the_aod_of_a_physical_sky() {
    use skylum::fit::{fit_model, Measure, Search, Target};
    let sun = Sun::from_degrees(45.0, 0.0).unwrap();
    let sky = Model::parse("physical:aod=0.3").unwrap().sky(sun).unwrap();
    let target = Target::from_sky("physical aod 0.3", &sky, 10);
    let base = Model::fit_base("physical-fast").unwrap();
    let f = fit_model(&target, &base, Measure::Absolute, &Search::default()).unwrap();
    let Model::PhysicalFast(m) = &f.best.model else {
        panic!("{:?}", f.best.model)
    };
    assert!((m.params().aod - 0.3).abs() < 0.01, "{}", m.spec());
    assert!(f.best.score.error < 0.01, "{}", f.best.score.error);
}
