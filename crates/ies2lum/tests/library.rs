//! The luminaire library: every entry converts, its lumens are what the
//! index says (closed-form integrals for the IES fixtures), it loads in
//! real oconv without a word, and it lights a far point as the inverse
//! square law says, in real rtrace and in the bundled renderer; a placed
//! (rotated) fixture turns its light with it.

use ies2lum::library::{bundled_dir, LibError, Library};
use std::path::Path;

fn lib() -> Library {
    Library::open(bundled_dir()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn index_lists_globes_and_ies_fixtures() {
    let l = lib();
    let names: Vec<&str> = l.entries().iter().map(|e| e.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "globe-25w",
            "globe-40w",
            "globe-60w",
            "globe-75w",
            "globe-100w",
            "downlight-cosine",
            "batwing-linear",
            "spot-narrow",
            "uplight-cosine",
            "flood-cos2",
            "trias-2x36"
        ]
    );
}

#[test]
fn ies_fixtures_integrate_to_their_closed_form_lumens() {
    let l = lib();
    for e in l.entries() {
        let Some(p) = l.photometry(e).unwrap() else {
            continue;
        };
        assert!(p.warnings.is_empty(), "{}: {:?}", e.name, p.warnings);
        let t = lm63::totals(&p);
        assert!(
            (t.lumens / e.lumens - 1.0).abs() < 2e-3,
            "{}: {} lm integrated, {} lm in closed form",
            e.name,
            t.lumens,
            e.lumens
        );
        if e.name == "spot-narrow" {
            let beam = 2.0 * 0.5f64.powf(1.0 / 40.0).acos().to_degrees();
            assert!((t.spreads[0].beam.unwrap() - beam).abs() < 0.05);
        }
        if e.name == "batwing-linear" {
            // cos(theta) (4 - 3 cos^2 theta) peaks at cos = 2/3: 16/9 I0
            let i0 = 16000.0 / (7.0 * std::f64::consts::PI);
            assert!((t.peak_candela / (16.0 / 9.0 * i0) - 1.0).abs() < 2e-3);
        }
    }
}

#[test]
fn unknown_names_suggest_the_closest() {
    let e = lib().fixture("lum.globe-60").unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown luminaire 'lum.globe-60'; closest: lum.globe-60w, lum.globe-40w, lum.globe-100w"
    );
    let scaled = [2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0];
    assert!(matches!(
        lib().place("globe-60w", "g1", &scaled),
        Err(LibError::NotRigid { .. })
    ));
}

#[test]
fn definitions_for_models() {
    let l = lib();
    assert_eq!(
        l.mog_define("globe-60w").unwrap(),
        "define lum.globe-60w\nobject lum.globe-60w\nmaterial lum.globe-60w\nsphere 0 0 0 0.03\nenddef\n"
    );
    let s = l.eagle_submodel("downlight-cosine").unwrap();
    assert!(
        s.starts_with("SUBMODEL lum.downlight-cosine\nFACE\n"),
        "{s}"
    );
    assert!(s.contains("  PT -0.3 -0.3 0\n"), "{s}");
    assert!(l
        .eagle_submodel("spot-narrow")
        .unwrap()
        .contains("RADIUS 0.04\n"));
}

fn write_fixture(dir: &Path, l: &Library, name: &str, placed: &str) {
    let fx = l.fixture(name).unwrap();
    for (f, text) in &fx.data_files {
        std::fs::write(dir.join(f), text).unwrap();
    }
    std::fs::write(dir.join("scene.rad"), placed).unwrap();
}

fn rtrace_lux(rad: &testkit::Radiance, dir: &Path, rays: &str) -> Vec<f64> {
    rad.octree(dir, &["scene.rad"], "scene");
    let out = testkit::run_with_stdin(
        rad.cmd("rtrace").current_dir(dir).args([
            "-h",
            "-I",
            "-ab",
            "0",
            "-dj",
            "0",
            "-ov",
            "scene.oct",
        ]),
        Some(rays.as_bytes()),
    );
    assert!(
        out.status.success(),
        "rtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            179.0 * (0.265 * v[0] + 0.670 * v[1] + 0.065 * v[2])
        })
        .collect()
}

/// The bundled renderer with only the library folder on its path: our own
/// source.cal, no Radiance.
fn radtrace_lux(dir: &Path, rays: &str) -> Vec<f64> {
    let files = radtrace::shading::PatternFiles::with_path(vec![dir.to_path_buf(), bundled_dir()]);
    let prims = radscene::parse_files(&[dir.join("scene.rad")]).unwrap_or_else(|e| panic!("{e}"));
    let s = radtrace::Renderer::with_files(&prims, Default::default(), &files)
        .unwrap_or_else(|e| panic!("{e}"));
    let cfg = radtrace::run::Config {
        files: vec![],
        options: Default::default(),
        quantity: radtrace::run::Quantity::Lux,
        chunk: 64,
        threads: Some(1),
    };
    let mut out = Vec::new();
    radtrace::run::trace_stream(&s, &cfg, &mut rays.as_bytes(), "rays", &mut out, &|_| {}).unwrap();
    String::from_utf8(out)
        .unwrap()
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect()
}

#[test]
fn every_fixture_lights_a_far_point_by_the_inverse_square_law() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let l = lib();
    let identity = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    for e in l.entries() {
        let dir = tempfile::tempdir().unwrap();
        let placed = l.place(&e.name, "f1", &identity).unwrap();
        write_fixture(dir.path(), &l, &e.name, &placed);
        let d = 5.0;
        // on the beam axis: below, or above an uplight
        let (want, rays) = match l.photometry(e).unwrap() {
            // a uniform globe: I = lumens / 4 pi in every direction
            None => (
                e.lumens / (4.0 * std::f64::consts::PI) / (d * d),
                format!("0 0 {} 0 0 1\n", -d),
            ),
            Some(p) if lm63::totals(&p).axis == lm63::Axis::Up => (
                p.candela[0][p.vertical.len() - 1] * p.candela_factor() / (d * d),
                format!("0 0 {d} 0 0 -1\n"),
            ),
            Some(p) => (
                p.candela[0][0] * p.candela_factor() / (d * d),
                format!("0 0 {} 0 0 1\n", -d),
            ),
        };
        let got = rtrace_lux(&rad, dir.path(), &rays)[0];
        let bundled = radtrace_lux(dir.path(), &rays)[0];
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{}: rtrace {got} lx, expected {want} lx",
            e.name
        );
        // radtrace samples the openings as rtrace does: the same law, and
        // rtrace's own reading to 0.5 %.
        assert!(
            (bundled / want - 1.0).abs() < 0.01 && (bundled / got - 1.0).abs() < 0.005,
            "{}: radtrace {bundled} lx, rtrace {got} lx, expected {want} lx",
            e.name
        );
    }
}

#[test]
fn a_placed_fixture_turns_its_light_with_it() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let l = lib();
    // the spot rotated 90 degrees about x (down becomes +y), moved to (1, 2, 3)
    let m = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 2.0, 0.0, 1.0, 0.0, 3.0];
    let placed = l.place("spot-narrow", "s1", &m).unwrap();
    assert!(placed.contains("-rx 90 -t 1 2 3"), "{placed}");
    let dir = tempfile::tempdir().unwrap();
    write_fixture(dir.path(), &l, "spot-narrow", &placed);
    let p = l
        .photometry(l.entry("spot-narrow").unwrap())
        .unwrap()
        .unwrap();
    let i0 = p.candela[0][0];
    // on the beam axis 6 m away, and 6 m away below the fixture (dark)
    let rays = "1 8 3 0 -1 0\n1 2 -3 0 0 1\n";
    let got = rtrace_lux(&rad, dir.path(), rays);
    let want = i0 / 36.0;
    assert!(
        (got[0] / want - 1.0).abs() < 0.01,
        "rtrace {} lx on axis, expected {want}",
        got[0]
    );
    assert!(
        got[1] < 1e-6 * want,
        "light below a spot aimed sideways: {}",
        got[1]
    );
    let bundled = radtrace_lux(dir.path(), rays);
    assert!(
        (bundled[0] / want - 1.0).abs() < 0.01,
        "radtrace {} lx",
        bundled[0]
    );
}

#[test]
fn a_millimetre_scene_gets_the_same_lux() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let l = lib();
    for name in ["globe-100w", "batwing-linear"] {
        let mut got = Vec::new();
        for k in [1.0, 1000.0] {
            let m = [
                1.0,
                0.0,
                0.0,
                0.3 * k,
                0.0,
                1.0,
                0.0,
                0.2 * k,
                0.0,
                0.0,
                1.0,
                2.5 * k,
            ];
            let placed = l.place_in_units(name, "f", &m, k).unwrap();
            let dir = tempfile::tempdir().unwrap();
            write_fixture(dir.path(), &l, name, &placed);
            let rays = format!(
                "{} {} 0 0 0 1\n{} 0 {} 0 0 1\n",
                1.5 * k,
                -0.5 * k,
                -2.0 * k,
                0.4 * k
            );
            got.push(rtrace_lux(&rad, dir.path(), &rays));
        }
        for (a, b) in got[0].iter().zip(&got[1]) {
            assert!(
                (a / b - 1.0).abs() < 1e-4,
                "{name}: {a} lx in metres, {b} lx in millimetres"
            );
        }
        assert!(got[0][0] > 1.0);
    }
}
