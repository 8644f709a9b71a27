//! Truth tests: scenes whose answer is known in closed form. Sample counts
//! are small (debug builds), so each tolerance is stated from the sampling
//! noise of the estimator it checks.

use glam::DVec3;
use radtrace::scene::{self, Scene};
use radtrace::shading::PatternFiles;
use radtrace::trace::{Options, Tracer};
use std::f64::consts::PI;

fn scene(text: &str) -> Scene {
    let prims = radscene::parse_str(text, "truth.rad").unwrap();
    scene::build(&prims, &PatternFiles::with_path(vec![])).unwrap()
}

fn lum(v: DVec3) -> f64 {
    radtrace::run::lux(v) / 179.0
}

#[test]
fn uniform_glow_sky_gives_pi_l_on_a_horizontal_sensor() {
    // Every hemisphere sample sees the same radiance, so the estimate is
    // exact whatever the sample count: the tolerance is rounding only.
    let s = scene("void glow g 0 0 4 20 20 20 0\ng source sky 0 0 4 0 0 1 180\n");
    for ad in [1, 16, 100] {
        let o = Options {
            ab: 1,
            ad,
            ..Options::default()
        };
        let e = Tracer::new(&s, &o).irradiance(DVec3::ZERO, DVec3::Z, 7);
        assert!(
            (e - DVec3::splat(20.0 * PI)).abs().max_element() < 1e-9,
            "ad {ad}: {e}"
        );
    }
    // -ab 0: the sky is seen only through interreflection, as in rtrace.
    let o = Options {
        ab: 0,
        av: DVec3::splat(0.5),
        ..Options::default()
    };
    let e = Tracer::new(&s, &o).irradiance(DVec3::ZERO, DVec3::Z, 7);
    assert!(
        (e - DVec3::splat(0.5 * PI)).abs().max_element() < 1e-12,
        "{e}"
    );
}

#[test]
fn half_sky_on_a_vertical_sensor_is_half_of_pi_l() {
    // A vertical sensor sees half its hemisphere above the horizon: E = pi L / 2.
    // 64x64 stratified samples: the error is the stratum boundary at the
    // horizon only, well under 0.5 %.
    let s = scene("void glow g 0 0 4 10 10 10 0\ng source sky 0 0 4 0 0 1 180\n");
    let o = Options {
        ab: 1,
        ad: 4096,
        ..Options::default()
    };
    let e = lum(Tracer::new(&s, &o).irradiance(DVec3::ZERO, DVec3::X, 1));
    assert!((e / (5.0 * PI) - 1.0).abs() < 0.005, "{e}");
}

#[test]
fn spherical_source_falls_off_with_inverse_square_and_cosine() {
    // Exact: a sphere of radius r and radiance L seen at distance d, fully
    // above the sensor's plane, gives E = pi L (r/d)^2 cos(theta).
    let s = scene("void light l 0 0 3 1000 1000 1000\nl sphere bulb 0 0 4 0 0 0 .05\n");
    let o = Options::default();
    let t = Tracer::new(&s, &o);
    let expect = |d: f64, cos: f64| PI * 1000.0 * (0.05 / d).powi(2) * cos;
    for (i, d) in [1.0, 2.0, 4.0].into_iter().enumerate() {
        let e = lum(t.irradiance(DVec3::new(0.0, 0.0, -d), DVec3::Z, i as u64));
        // The cone is sampled in strata; cos varies by (r/d)^2 across it.
        assert!(
            (e / expect(d, 1.0) - 1.0).abs() < 2e-3,
            "d {d}: {e} vs {}",
            expect(d, 1.0)
        );
    }
    let n = DVec3::new(1.0, 0.0, 1.0).normalize();
    // Tilted, the cosine varies by +-1.8 % across the lamp and one sample
    // is drawn per ray: the mean of 64 rays has a standard error near 0.15 %.
    let e = (0..64)
        .map(|i| lum(t.irradiance(DVec3::new(0.0, 0.0, -2.0), n, i)))
        .sum::<f64>()
        / 64.0;
    assert!((e / expect(2.0, n.z) - 1.0).abs() < 5e-3, "{e}");
    // Facing away: nothing.
    assert_eq!(
        lum(t.irradiance(DVec3::new(0.0, 0.0, -2.0), -DVec3::Z, 3)),
        0.0
    );
}

#[test]
fn polygon_source_matches_the_disk_formula_far_away() {
    // A small square lamp (0.1 m) 3 m above: E ~ L A / d^2 (to (s/d)^2 ~ 0.1 %).
    let s = scene("void light l 0 0 3 500 500 500\nl polygon lamp 0 0 12 -.05 -.05 3  -.05 .05 3  .05 .05 3  .05 -.05 3\n");
    let o = Options::default();
    let e = lum(Tracer::new(&s, &o).irradiance(DVec3::ZERO, DVec3::Z, 0));
    let expect = 500.0 * 0.01 / 9.0;
    assert!((e / expect - 1.0).abs() < 2e-3, "{e} vs {expect}");
}

#[test]
fn closed_diffuse_sphere_reaches_the_interreflection_series() {
    // An integrating sphere (bubble of reflectance rho, radius 1) round a
    // small lamp: direct E0 = pi L r^2 everywhere on the wall, and each
    // bounce adds rho times the last, so with -ab N, E = E0 (1 + rho + ...
    // + rho^N). The lamp hides (r/R)^2 = 0.04 % of the view. The bounce
    // paths are noisy only through the lamp sampling; 400 divisions keep
    // the standard error under 0.3 %.
    let rho: f64 = 0.5;
    let r = 0.02;
    let text = format!(
        "void plastic wall 0 0 5 {rho} {rho} {rho} 0 0\nwall bubble inside 0 0 4 0 0 0 1\n\
         void light l 0 0 3 1000 1000 1000\nl sphere lamp 0 0 4 0 0 0 {r}\n"
    );
    let s = scene(&text);
    let e0 = PI * 1000.0 * r * r;
    for ab in [0u32, 1, 4] {
        let o = Options {
            ab,
            ad: 400,
            ..Options::default()
        };
        let t = Tracer::new(&s, &o);
        let p = DVec3::new(0.0, 0.0, -0.999);
        let e = lum(t.irradiance(p, DVec3::Z, 11));
        let series: f64 = (0..=ab).map(|k| rho.powi(k as i32)).sum();
        // The sensor at 0.999 sees the lamp at 0.999 m, not 1 m.
        let expect = e0 / 0.999f64.powi(2) + e0 * (series - 1.0);
        assert!((e / expect - 1.0).abs() < 0.01, "ab {ab}: {e} vs {expect}");
    }
}

#[test]
fn glass_passes_sky_and_sun_as_radiance_does() {
    // A horizontal pane of 0.96-transmissivity glass over a sensor under a
    // uniform sky: E = integral of L T(theta) cos over the hemisphere, where
    // T at normal incidence is 0.8815 for transmissivity 0.96 (Radiance's
    // "88 % glass"); check the sun at normal incidence.
    let s = scene(
        "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 0 0 1 0.5\n\
         void glass g 0 0 3 .96 .96 .96\ng polygon pane 0 0 12 -10 -10 1  10 -10 1  10 10 1  -10 10 1\n",
    );
    let o = Options::default();
    let e = lum(Tracer::new(&s, &o).irradiance(DVec3::ZERO, DVec3::Z, 0));
    let omega = 2.0 * PI * (1.0 - (0.25f64).to_radians().cos());
    let expect = 1e6 * omega * 0.881459785;
    assert!((e / expect - 1.0).abs() < 1e-3, "{e} vs {expect}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let text = "void glow g 0 0 4 5 5 5 0\ng source sky 0 0 4 0 0 1 180\n\
                void plastic p 0 0 5 .5 .5 .5 0 0\np polygon roof 0 0 12 -1 -1 2  1 -1 2  1 1 2  -1 1 2\n";
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("s.rad");
    std::fs::write(&f, text).unwrap();
    let rays: String = (0..40)
        .map(|i| format!("{} 0 0 0 0 1\n", i as f64 * 0.1))
        .collect();
    let mut outs = Vec::new();
    for threads in [1, 2, 3] {
        let cfg = radtrace::run::Config {
            files: vec![f.clone()],
            options: Options {
                ab: 2,
                ad: 16,
                ..Options::default()
            },
            quantity: radtrace::run::Quantity::Irradiance,
            chunk: 7,
            threads: Some(threads),
        };
        let mut out = Vec::new();
        radtrace::run::run(&cfg, &mut rays.as_bytes(), "rays", &mut out).unwrap();
        outs.push(String::from_utf8(out).unwrap());
    }
    assert_eq!(outs[0].lines().count(), 40);
    assert_eq!(outs[0], outs[1]);
    assert_eq!(outs[0], outs[2]);
}

#[test]
fn window_sampling_keeps_the_expected_value() {
    // A closed 2 m box with a 1 m glazed skylight under a uniform sky: the
    // window-aimed estimator (default) and plain cosine sampling must agree.
    // Cosine sampling with 65536 samples has a standard error of about
    // 0.4 % at -ab 1 here (the skylight fills ~10 % of the view) and about
    // 1 % at -ab 2 over 16 sensors; window sampling far less.
    let text = "void glow g 0 0 4 100 100 100 0\ng source sky 0 0 4 0 0 1 180\n\
        void plastic w 0 0 5 .5 .5 .5 0 0\nvoid glass gl 0 0 3 .96 .96 .96\n\
        w polygon floor 0 0 12 0 0 0  0 2 0  2 2 0  2 0 0\n\
        w polygon n 0 0 12 0 2 0  0 2 2  2 2 2  2 2 0\nw polygon s 0 0 12 0 0 0  2 0 0  2 0 2  0 0 2\n\
        w polygon e 0 0 12 2 0 0  2 2 0  2 2 2  2 0 2\nw polygon wst 0 0 12 0 0 0  0 0 2  0 2 2  0 2 0\n\
        w polygon r1 0 0 12 0 0 2  2 0 2  2 .5 2  0 .5 2\nw polygon r2 0 0 12 0 1.5 2  2 1.5 2  2 2 2  0 2 2\n\
        w polygon r3 0 0 12 0 .5 2  .5 .5 2  .5 1.5 2  0 1.5 2\nw polygon r4 0 0 12 1.5 .5 2  2 .5 2  2 1.5 2  1.5 1.5 2\n\
        gl polygon sky_light 0 0 12 .5 .5 2  1.5 .5 2  1.5 1.5 2  .5 1.5 2\n";
    let s = scene(text);
    assert_eq!(s.portals.len(), 1);
    let p = DVec3::new(0.7, 1.1, 0.5);
    for (ab, tol) in [(1u32, 0.012), (2, 0.03)] {
        let with = Options {
            ab,
            ad: 4096,
            ..Options::default()
        };
        let without = Options {
            ab,
            ad: 65536,
            portals: false,
            ..Options::default()
        };
        let a = lum(Tracer::new(&s, &with).irradiance(p, DVec3::Z, 1));
        let b = lum(Tracer::new(&s, &without).irradiance(p, DVec3::Z, 2));
        assert!(
            (a / b - 1.0).abs() < tol,
            "ab {ab}: windows sampled {a}, cosine only {b}"
        );
    }
}
