//! The physical sky against answers known independently of its solver: the optically thin
//! limit, energy balance in the conservative case, convergence in every resolution, symmetry,
//! and the plumbing (spec, tables, bulk path).

use skylum::angles::{SkyDirection, Sun};
use skylum::field::{evaluate_rows, BulkSample, ZenithRows};
use skylum::models::physical::atmosphere::{AtmosphereParams, Optics, BANDS, N_BANDS};
use skylum::models::physical::solver::{
    fluxes, multiple_scattering, single_scattering, Beam, Resolution,
};
use skylum::models::physical::tables::Tables;
use skylum::models::physical::{Physical, PhysicalSky};
use skylum::models::{Model, Sky};
use std::io::Write as _;
use std::sync::Arc;

fn params(aod: f64, ssa: f64, ozone: f64, albedo: f64) -> AtmosphereParams {
    AtmosphereParams {
        aod,
        alpha: 1.3,
        ssa,
        g: 0.7,
        ozone,
        albedo,
        altitude: 0.0,
        aerosol_scale_height: 1200.0,
        solar_factor: 1.0,
    }
}

fn band(nm: f64) -> usize {
    BANDS.iter().position(|b| b.0 == nm).unwrap()
}

#[test]
fn optically_thin_limit_is_closed_form_single_scattering() {
    // Plane-parallel closed form in the thin limit: L = E0 (p_air tau_air + p_aer ssa tau_aer)
    // / mu_v (no attenuation, no multiple scattering). Views at 0 and 30 deg, where the
    // spherical path differs from tau / mu_v by < 0.05 %.
    let base = Optics::new(&params(0.2, 0.9, 300.0, 0.0));
    let sun = Sun::from_degrees(40.0, 0.0).unwrap();
    let res = Resolution::default();
    let scaled = |f: f64| {
        let mut o = base.clone();
        for k in o.k.iter_mut() {
            for v in k.iter_mut() {
                *v *= f;
            }
        }
        o
    };
    let (o1, o2) = (scaled(0.01), scaled(0.005));
    let (s1, s2) = (
        PhysicalSky::from_optics(o1.clone(), res, sun),
        PhysicalSky::from_optics(o2.clone(), res, sun),
    );
    let ts = 40f64.to_radians();
    for (vz, az) in [(0.0, 0.0), (30.0, 0.0), (30.0, 90.0), (30.0, 180.0)] {
        let d = SkyDirection::from_degrees(vz, az).unwrap();
        let (tv, pa) = (vz.to_radians(), az.to_radians());
        let cg = tv.cos() * ts.cos() + tv.sin() * ts.sin() * pa.cos();
        let (l1, l2) = (s1.spectral_radiance(&d), s2.spectral_radiance(&d));
        for nm in [360.0, 450.0, 550.0, 700.0] {
            let b = band(nm);
            let closed = |o: &Optics| {
                let c = o.vertical_columns(0.0, 60_000.0);
                let pr = skylum::models::physical::atmosphere::rayleigh_phase(cg);
                let pa = skylum::models::physical::atmosphere::hg_phase(0.7, cg);
                o.solar[b] * (pr * o.k[b][0] * c[0] + pa * 0.9 * o.k[b][1] * c[1]) / tv.cos()
            };
            let (r1, r2) = (l1[b] / closed(&o1), l2[b] / closed(&o2));
            let r0 = 2.0 * r2 - r1;
            assert!(
                (r0 - 1.0).abs() < 0.005,
                "{nm} nm at ({vz}, {az}): ratios {r1:.5} (1/100), {r2:.5} (1/200) -> {r0:.5}"
            );
        }
    }
}

#[test]
fn conservative_atmosphere_balances_energy() {
    // No absorption (ssa = 1, no ozone); plane-parallel beam so that the energy budget is
    // exactly that of the layers. Albedo 1: everything that comes in goes out at the top.
    // Albedo 0: what comes in leaves at the top or is absorbed by the ground.
    let res = Resolution::default();
    for (aod, mu_s) in [(0.0, 0.5), (0.3, 0.8), (0.5, 0.5)] {
        for nm in [360.0, 550.0] {
            let b = band(nm);
            let o = Optics::new(&params(aod, 1.0, 0.0, 1.0));
            let (up_top, _, _, _, inc) = fluxes(&o, &res, mu_s, b, Beam::PlaneParallel);
            assert!(
                (up_top / inc - 1.0).abs() < 0.005,
                "albedo 1, aod {aod}, mu_s {mu_s}, {nm}: up {up_top} vs in {inc}"
            );
            let o = Optics::new(&params(aod, 1.0, 0.0, 0.0));
            let (up_top, down, direct, up_bottom, inc) =
                fluxes(&o, &res, mu_s, b, Beam::PlaneParallel);
            assert_eq!(up_bottom, 0.0);
            let out = up_top + down + direct;
            assert!(
                (out / inc - 1.0).abs() < 0.005,
                "albedo 0, aod {aod}, mu_s {mu_s}, {nm}: {up_top} + {down} + {direct} vs {inc}"
            );
        }
    }
}

/// Luminance and three spectral radiances in a set of directions.
fn probe(sky: &PhysicalSky) -> Vec<f64> {
    let mut out = Vec::new();
    // Off every grid of the default and the refined resolutions (so that interpolation shows).
    for (z, a) in [
        (0.0, 0.0),
        (31.3, 27.7),
        (50.6, 3.1),
        (61.7, 92.4),
        (74.4, 178.9),
        (75.2, 21.3),
        (85.5, 121.1),
    ] {
        let d = SkyDirection::from_degrees(z, a).unwrap();
        out.push(sky.sample(&d).luminance.unwrap());
        let l = sky.spectral_radiance(&d);
        for nm in [450.0, 550.0, 650.0] {
            out.push(l[band(nm)]);
        }
    }
    out
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x / y - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn halving_every_step_changes_radiance_by_less_than_half_a_percent() {
    let o = Optics::new(&params(0.2, 0.95, 300.0, 0.3));
    let sun = Sun::from_degrees(50.0, 0.0).unwrap();
    let r = Resolution::default();
    let reference = probe(&PhysicalSky::from_optics(o.clone(), r, sun));
    let refinements = [
        (
            "streams",
            Resolution {
                streams: 2 * r.streams,
                ..r
            },
        ),
        (
            "layers",
            Resolution {
                layers: 2 * r.layers,
                ..r
            },
        ),
        (
            "modes",
            Resolution {
                modes: 2 * r.modes,
                ..r
            },
        ),
        (
            "source_zeniths",
            Resolution {
                source_zeniths: 2 * r.source_zeniths - 1,
                ..r
            },
        ),
        (
            "path_steps",
            Resolution {
                path_steps: 2 * r.path_steps,
                ..r
            },
        ),
        (
            "view_zeniths",
            Resolution {
                view_zeniths: 2 * r.view_zeniths - 1,
                ..r
            },
        ),
        (
            "view_azimuths",
            Resolution {
                view_azimuths: 2 * r.view_azimuths - 1,
                ..r
            },
        ),
        (
            "tolerance",
            Resolution {
                tolerance: 0.5 * r.tolerance,
                ..r
            },
        ),
    ];
    for (name, fine) in refinements {
        let v = probe(&PhysicalSky::from_optics(o.clone(), fine, sun));
        let d = max_rel(&v, &reference);
        let _ = writeln!(std::io::stderr(), "{name}: {:.4} %", 100.0 * d);
        assert!(d < 0.005, "{name}: {:.3} %", 100.0 * d);
    }
}

#[test]
fn sun_angle_interpolation_converges() {
    // The tables' 5 deg sun step: the field interpolated at 37.5 deg from 35 and 40 deg
    // against the field solved at 37.5 deg.
    let o = Optics::new(&params(0.1, 0.95, 300.0, 0.1));
    let r = Resolution::default();
    let f = |deg: f64| multiple_scattering(&o, &r, deg.to_radians().cos());
    let t = Tables::from_fields(
        "test".into(),
        vec![35f64.to_radians(), 40f64.to_radians()],
        vec![f(35.0), f(40.0)],
    );
    let sun = Sun::from_degrees(37.5, 0.0).unwrap();
    let exact = PhysicalSky::from_field(o.clone(), r, sun, f(37.5));
    let interp = PhysicalSky::from_field(o.clone(), r, sun, t.field_at(37.5f64.to_radians()));
    let d = max_rel(&probe(&interp), &probe(&exact));
    assert!(d < 0.005, "{:.3} %", 100.0 * d);
}

#[test]
fn symmetric_about_the_solar_meridian() {
    // The single-scattering march of mirrored rays (the only part not built symmetric).
    let o = Optics::new(&params(0.2, 0.9, 300.0, 0.1));
    let table = skylum::models::physical::atmosphere::ColumnTable::new(&o);
    let ts = 55f64.to_radians();
    let sun = [ts.sin(), 0.0, ts.cos()];
    for (z, a) in [(40f64, 30f64), (80.0, 100.0), (89.0, 170.0)] {
        let (z, a) = (z.to_radians(), a.to_radians());
        let v = [z.sin() * a.cos(), z.sin() * a.sin(), z.cos()];
        let m = [v[0], -v[1], v[2]];
        let (p, q) = (
            single_scattering(&o, Some(&table), v, sun, 64),
            single_scattering(&o, Some(&table), m, sun, 64),
        );
        for b in 0..N_BANDS {
            for j in 0..2 {
                assert!((p[b][j] - q[b][j]).abs() <= 1e-12 * p[b][j].abs());
            }
        }
    }
    let sky = Model::parse("physical:aod=0.1")
        .unwrap()
        .sky(Sun::from_degrees(50.0, 200.0).unwrap())
        .unwrap();
    for d in [17.0, 60.0, 133.0] {
        let a = sky.sample(&SkyDirection::from_degrees(45.0, 200.0 + d).unwrap());
        let b = sky.sample(&SkyDirection::from_degrees(45.0, 200.0 - d).unwrap());
        assert!((a.luminance.unwrap() / b.luminance.unwrap() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn spec_tables_and_bulk_path() {
    // aod = 0, ozone = 0, albedo = 0: a pure Rayleigh sky is valid.
    let m = Model::parse("physical:aod=0,ozone=0,albedo=0").unwrap();
    assert_eq!(
        m.spec(),
        "physical:aod=0,alpha=1.3,ssa=0.95,g=0.7,ozone=0,albedo=0,altitude=0"
    );
    assert_eq!(Model::parse(&m.spec()).unwrap(), m);
    for bad in [
        "physical:aod=-1",
        "physical:g=0.99",
        "physical:albedo=1.5",
        "physical:aod=0.1,T=3",
        "physical:T=0.5",
        "physical:foo=1",
    ] {
        assert!(Model::parse(bad).is_err(), "{bad}");
    }
    // T = 2: aod = tau_Rayleigh(550 nm) = 0.0971.
    let Model::Physical(p) = Model::parse("physical:T=2").unwrap() else {
        panic!()
    };
    assert!(
        (p.params().aod / 0.0971 - 1.0).abs() < 2e-3,
        "{}",
        p.params().aod
    );

    // Tables: serialisation round trip, and refusals.
    let Model::Physical(p) = Model::parse("physical:aod=0.05").unwrap() else {
        panic!()
    };
    let r = *p.resolution();
    let o = p.optics();
    let f = |deg: f64| multiple_scattering(&o, &r, deg.to_radians().cos());
    let t = Tables::from_fields(
        p.table_key(),
        vec![0.0, 45f64.to_radians(), 90f64.to_radians()],
        vec![f(0.0), f(45.0), f(90.0)],
    );
    let bytes = t.to_bytes();
    let back = Tables::from_bytes(&bytes, &p.table_key()).unwrap();
    assert_eq!(back.sun_zeniths(), t.sun_zeniths());
    let (a, b) = (t.field_at(0.3), back.field_at(0.3));
    assert!(max_rel(&a.values[..1000], &b.values[..1000]) < 1e-6);
    assert!(Tables::from_bytes(&bytes, "another key").is_err());
    let mut damaged = bytes.clone();
    damaged[100] ^= 1;
    assert!(Tables::from_bytes(&damaged, &p.table_key()).is_err());
    assert!(Tables::from_bytes(&bytes[..bytes.len() - 9], &p.table_key()).is_err());
    let with = p.clone().with_tables(Arc::new(back)).unwrap();
    assert!(with.has_tables());
    assert!(Physical::new(0.2, 1.3, 0.95, 0.7, 300.0, 0.1, 0.0)
        .unwrap()
        .with_tables(Arc::new(t.clone()))
        .is_err());
    // At a node the tabled sky is the solved one (to f32 rounding).
    let sun = Sun::from_degrees(45.0, 10.0).unwrap();
    let (x, y) = (with.at(sun), p.at(sun));
    let d = SkyDirection::from_degrees(60.0, 100.0).unwrap();
    assert!((x.sample(&d).luminance.unwrap() / y.sample(&d).luminance.unwrap() - 1.0).abs() < 1e-5);

    // Bulk path equals the per-direction path; the table's XYZ equals the spectrum's.
    let sky = Sky::Physical(y);
    let rows = ZenithRows::new(vec![0.0, 0.4, 1.0, 1.5], vec![0.0, 0.7, 2.0, 3.5, 5.0]).unwrap();
    let mut out = vec![BulkSample::default(); rows.len()];
    evaluate_rows(&sky, &rows, &mut out);
    let Sky::Physical(ps) = &sky else { panic!() };
    for r in 0..4 {
        for c in 0..5 {
            let dir = rows.direction(r, c);
            let s = sky.sample(&dir);
            let b = &out[r * 5 + c];
            assert!((b.luminance / s.luminance.unwrap() - 1.0).abs() < 1e-12);
            let xyz = ps.spectrum_xyz(&ps.spectral_radiance(&dir));
            assert!(
                (xyz[1] / s.luminance.unwrap() - 1.0).abs() < 0.005,
                "{r} {c}: {} vs {}",
                xyz[1],
                s.luminance.unwrap()
            );
        }
    }
}

/// The solar disc of the physical sky (for envmaps): with the sun at the zenith, no aerosol and
/// no ozone, the beam at 550 nm is the G-173 band mean attenuated by Bodhaine's vertical
/// Rayleigh optical depth, `E0 exp(-0.0971)` (Beer-Lambert along the vertical, a closed form
/// independent of the path integration); the disc's normal illuminance is the direct normal
/// illuminance, `683 sum ybar E_n dlambda`.
#[test]
fn solar_disc_is_the_attenuated_beam() {
    let sky = |spec: &str, zenith: f64| match Model::parse(spec)
        .unwrap()
        .sky(Sun::from_degrees(zenith, 180.0).unwrap())
        .unwrap()
    {
        Sky::Physical(s) => s,
        _ => unreachable!(),
    };
    let s = sky("physical:aod=0,ozone=0", 0.0);
    let disc = s.sun_disc().unwrap();
    let e = disc.normal_spectral_irradiance();
    let b = band(550.0);
    let tau = -(e.at(550.0) / BANDS[b].1).ln();
    assert!(
        (tau - 0.0971).abs() < 2e-4,
        "tau_R(550) from the beam: {tau}"
    );
    // The disc carries the model's own bands and their XYZ.
    assert_eq!(e.values().len(), N_BANDS);
    let dn = s.direct_normal();
    for (k, v) in e.values().iter().enumerate() {
        assert!((v / dn[k] - 1.0).abs() < 1e-12, "band {k}");
    }
    let xyz_beam = s.spectrum_xyz(&dn);
    let ev = disc.normal_illuminance();
    assert!(
        (ev / xyz_beam[1] - 1.0).abs() < 1e-12,
        "{ev} vs {}",
        xyz_beam[1]
    );
    // A lower sun and more aerosol: a dimmer, redder disc.
    let low = sky("physical:aod=0.2", 70.0).sun_disc().unwrap();
    assert!(low.luminance() < 0.5 * disc.luminance());
    assert!(low.chromaticity()[0] > disc.chromaticity()[0]);
}

/// `fit --model physical`: a physical sky at a known aerosol optical depth is fitted back to it
/// (absolute and relative), the two measures share the solved skies, and a scan with one
/// minimum has no runner-up.
#[test]
fn fitting_a_physical_sky_recovers_its_aod() {
    use skylum::fit::physical::{AodSearch, AOD_SCAN};
    use skylum::fit::{Measure, Search, Target};
    // A coarse resolution keeps the ~30 solves of the test short; target and fit share it.
    let coarse = Resolution {
        streams: 8,
        layers: 24,
        modes: 12,
        source_zeniths: 16,
        path_steps: 32,
        view_zeniths: 46,
        view_azimuths: 31,
        ..Resolution::default()
    };
    let base = match Model::parse("physical").unwrap() {
        Model::Physical(p) => p.with_resolution(coarse),
        _ => unreachable!(),
    };
    let sky = Sky::Physical(
        base.clone()
            .with_aod(0.15)
            .unwrap()
            .at(Sun::from_degrees(40.0, 120.0).unwrap()),
    );
    let target = Target::from_sky("physical aod 0.15", &sky, 6);
    let none = Search {
        allow_invalid: false,
        on_evaluation: None,
    };
    let mut search = AodSearch::new(&target, &base);
    let aod = |f: &skylum::fit::Fit| match &f.best.model {
        Model::Physical(p) => p.params().aod,
        _ => unreachable!(),
    };
    let abs = search.fit(Measure::Absolute, &none).unwrap();
    assert!((aod(&abs) - 0.15).abs() < 2e-3, "{}", aod(&abs));
    assert!(abs.best.score.error < 1e-3, "{}", abs.best.score.error);
    assert!(abs.runner_up.is_none());
    let after_one = search.solves();
    let rel = search.fit(Measure::Relative, &none).unwrap();
    assert!((aod(&rel) - 0.15).abs() < 5e-3, "{}", aod(&rel));
    // The second fit reuses the scan: only its refinement is solved anew.
    assert!(search.solves() - after_one < after_one - AOD_SCAN.len() + 4);
    assert!(search.solves() < 2 * after_one - AOD_SCAN.len() + 4);
}

/// Tables computed now are the tables a cache file gives back, to the bit (so that a figure or a
/// fit is the same file whether the cache was warm or cold): `compute` returns them as
/// `to_bytes` stores them.
#[test]
fn computed_tables_are_their_own_stored_form() {
    let coarse = Resolution {
        streams: 4,
        layers: 12,
        modes: 6,
        source_zeniths: 8,
        path_steps: 16,
        view_zeniths: 21,
        view_azimuths: 13,
        ..Resolution::default()
    };
    let p = match Model::parse("physical:aod=0.15").unwrap() {
        Model::Physical(p) => p.with_resolution(coarse),
        _ => unreachable!(),
    };
    let t = p.precompute(&mut |_, _| {});
    let back = Tables::from_bytes(&t.to_bytes(), &p.table_key()).unwrap();
    assert!(back == t);
}

/// `fit --physical-fit aod,ssa`: the coordinate descent recovers both from a physical sky made
/// with them (at a coarse resolution, shared by target and fit, to keep the test short); an
/// unknown parameter name is refused with the list of those that can be freed.
#[test]
fn coordinate_descent_recovers_aod_and_ssa() {
    use skylum::fit::physical::AodSearch;
    use skylum::fit::{Measure, Search, Target};
    let coarse = Resolution {
        streams: 6,
        layers: 16,
        modes: 8,
        source_zeniths: 10,
        path_steps: 24,
        view_zeniths: 31,
        view_azimuths: 19,
        ..Resolution::default()
    };
    let base = match Model::parse("physical").unwrap() {
        Model::Physical(p) => p.with_resolution(coarse),
        _ => unreachable!(),
    };
    let truth = base
        .clone()
        .with_aod(0.2)
        .unwrap()
        .with_param("ssa", 0.82)
        .unwrap();
    let sky = Sky::Physical(truth.at(Sun::from_degrees(50.0, 120.0).unwrap()));
    let target = Target::from_sky("aod 0.2, ssa 0.82", &sky, 6);
    let none = Search {
        allow_invalid: false,
        on_evaluation: None,
    };
    assert!(AodSearch::with_free(&target, &base, &["g2"]).is_err());
    let mut search = AodSearch::with_free(&target, &base, &["ssa"]).unwrap();
    assert_eq!(search.free_keys(), ["aod", "ssa"]);
    let f = search.fit(Measure::Absolute, &none).unwrap();
    let Model::Physical(m) = &f.best.model else {
        unreachable!()
    };
    let (aod, ssa) = (m.param("aod").unwrap(), m.param("ssa").unwrap());
    assert!(
        (aod - 0.2).abs() < 0.01 && (ssa - 0.82).abs() < 0.02,
        "{}",
        m.spec()
    );
    assert!(f.best.score.error < 3e-3, "{}", f.best.score.error);
    assert!(f.runner_up.is_none());
    // Coordinate steps and pattern moves: 165 solves when written.
    assert!(search.solves() < 200, "{} solves", search.solves());
}

/// The aod fit of a base physical-fast covers starts from physical-fast's answer: a physical sky
/// solved for its sun at aod 0.15 is fitted back to it with a handful of solves of the physical
/// sky (three around physical-fast's minimum and the parabola's vertex), not the ~30 of the full
/// scan, and the answer is physical's own.
#[test]
fn the_seeded_aod_fit_recovers_the_aod_in_a_few_solves() {
    use skylum::fit::physical::AodSearch;
    use skylum::fit::{Measure, Search, Target};
    let Model::Physical(base) = Model::parse("physical").unwrap() else {
        unreachable!()
    };
    let truth = base.clone().with_aod(0.15).unwrap();
    let sky = Sky::Physical(truth.at_exact(Sun::from_degrees(40.0, 120.0).unwrap()));
    let target = Target::from_sky("physical aod 0.15", &sky, 8);
    let none = Search {
        allow_invalid: false,
        on_evaluation: None,
    };
    let mut search = AodSearch::new(&target, &base);
    assert!(search.is_seeded());
    let f = search.fit(Measure::Absolute, &none).unwrap();
    let Model::Physical(m) = &f.best.model else {
        unreachable!()
    };
    assert!((m.params().aod - 0.15).abs() < 5e-4, "{}", m.spec());
    assert!(f.best.score.error < 1e-3, "{}", f.best.score.error);
    assert!(search.solves() <= 6, "{} solves", search.solves());
    // A base physical-fast does not cover (another g) is searched by the full scan.
    let other = base.with_param("g", 0.8).unwrap();
    assert!(!AodSearch::new(&target, &other).is_seeded());
}
