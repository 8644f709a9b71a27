//! The thesis's `texpict` (a picture bump map, 5.3.1) read natively by the
//! bundled renderer, against the `texdata` the material library writes for
//! real Radiance (docs/formats/libraries.md, "Bump maps as texdata"), in
//! real rtrace: the same radiance at sunlit points of a floor and of two
//! walls facing other ways (the mapping follows the surface).

use radtrace::run::Quantity;
use radtrace::trace::Options;
use std::fmt::Write as _;
use std::path::Path;

mod bundled;

use bundled::first_channel;

const NX: usize = 16;
const NY: usize = 8;

/// The bump picture's red, green and blue at pixel (i, j), j from the
/// bottom: smooth slopes in both directions, exact in RGBE (blue, the
/// largest, keeps the exponent at 0, so every channel is k / 256).
fn pixel(i: usize, j: usize) -> [u8; 3] {
    let t = std::f64::consts::TAU;
    let r =
        128.0 + 70.0 * (t * i as f64 / NX as f64).sin() + 20.0 * (t * j as f64 / NY as f64).cos();
    let g =
        128.0 + 60.0 * (t * j as f64 / NY as f64).sin() - 25.0 * (t * i as f64 / NX as f64).cos();
    [r.round() as u8, g.round() as u8, 250]
}

/// Radiance's decoding of an RGBE mantissa with exponent 128 (0).
fn decoded(m: u8) -> f64 {
    (f64::from(m) + 0.5) / 256.0
}

/// A flat (not run-length encoded) Radiance picture, top row first.
fn picture() -> Vec<u8> {
    let mut out = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {NY} +X {NX}\n").into_bytes();
    for j in (0..NY).rev() {
        for i in 0..NX {
            let [r, g, b] = pixel(i, j);
            out.extend([r, g, b, 128]);
        }
    }
    out
}

/// The data file of one channel, as radlib writes it: the channel at the
/// pixel centres, bottom row first, the first row and column repeated
/// after the last; the picture's extent is 2 x 1 (shorter side 1).
fn data_file(chan: usize) -> String {
    let (xe, ye) = (NX as f64 / NY as f64, 1.0);
    let mut t = String::from("2\n");
    let _ = writeln!(
        t,
        "{} {} {}",
        0.5 * ye / NY as f64,
        (NY as f64 + 0.5) * ye / NY as f64,
        NY + 1
    );
    let _ = writeln!(
        t,
        "{} {} {}",
        0.5 * xe / NX as f64,
        (NX as f64 + 0.5) * xe / NX as f64,
        NX + 1
    );
    for j in 0..=NY {
        let row: Vec<String> = (0..=NX)
            .map(|i| format!("{:.4}", decoded(pixel(i % NX, j % NY)[chan])))
            .collect();
        let _ = writeln!(t, "{}", row.join(" "));
    }
    t
}

/// The surfaces, lit by a low sun so that slopes show: a floor, a wall
/// facing south-east and one facing east, all of the bumped plastic,
/// placed so that none shadows another (rtrace's shadow cache then
/// carries no occluder from one ray to the next).
const GEOMETRY: &str = "void light solar 0 0 3 1e6 1e6 1e6\n\
    solar source sun 0 0 4 0.3 -0.8 0.52 0.5\n\
    bumped plastic paint 0 0 5 0.6 0.55 0.5 0.03 0.06\n\
    paint polygon floor 0 0 12 -3 -3 0  3 -3 0  3 3 0  -3 3 0\n\
    paint polygon wall_se 0 0 12 4 6 0  6 8 0  6 8 3  4 6 3\n\
    paint polygon wall_e 0 0 12 -4 -2 0  -4 2 0  -4 2 3  -4 -2 3\n";

/// Views of sunlit points: the floor from above at a slant, each wall from
/// in front of it. Short numbers: rtrace misreads a ray word as long as
/// `-0.0000000000000002220446049250313` (and traces nothing).
fn rays() -> String {
    let mut r = String::new();
    for k in 0..40 {
        let (x, y) = (-2.5 + 0.123 * k as f64, -2.2 + 0.111 * k as f64);
        let _ = writeln!(r, "{x:.4} {y:.4} 2 0.1 0.3 -1");
        let t = 0.05 + 0.022 * k as f64;
        let _ = writeln!(
            r,
            "{:.4} {:.4} {:.4} -0.7071 0.7071 0",
            4.0 + 2.0 * t + std::f64::consts::FRAC_1_SQRT_2,
            6.0 + 2.0 * t - std::f64::consts::FRAC_1_SQRT_2,
            0.2 + 0.06 * k as f64
        );
        let _ = writeln!(
            r,
            "-3 {:.4} {:.4} -1 0.1 0",
            -1.8 + 0.09 * k as f64,
            0.1 + 0.07 * k as f64
        );
    }
    r
}

/// Parses `scene`, written to `dir/name`. radscene's parser (as real
/// oconv) does not know `texpict` yet, so it is read as a `texfunc` and
/// given its type back: the renderer is handed the same primitive.
fn parse(dir: &Path, name: &str, scene: &str) -> Vec<radscene::Primitive> {
    let f = dir.join(name);
    std::fs::write(&f, scene.replace(" texpict ", " texfunc ")).unwrap();
    let mut prims = radscene::parse_files(&[f]).unwrap_or_else(|e| panic!("{e}"));
    for p in &mut prims {
        if p.ptype == "texfunc" {
            p.ptype = "texpict".to_string();
        }
    }
    prims
}

fn ours(dir: &Path, scene: &str) -> Vec<f64> {
    let prims = parse(dir, "ours.rad", scene);
    let options = Options {
        dj: 0.0,
        ..Options::default()
    };
    bundled::trace(
        &prims,
        vec![dir.to_path_buf()],
        Quantity::Radiance,
        options,
        &rays(),
    )
}

const TEXPICT: &str =
    "void texpict bumped\n5 red grn blue bump.hdr texpict.cal\n0\n4 0.5 0.4 0.2 0.75\n";

const TEXDATA: &str = "void texdata bumped\n9 rl_bx rl_by rl_bz bump-u.dat bump-v.dat bump-u.dat radlib.cal rl_ty rl_tx\n0\n7 0.4 0.2 2 1 0.75 16 8\n";

fn setup(dir: &Path) {
    std::fs::write(dir.join("bump.hdr"), picture()).unwrap();
    std::fs::write(dir.join("bump-u.dat"), data_file(0)).unwrap();
    std::fs::write(dir.join("bump-v.dat"), data_file(1)).unwrap();
    std::fs::copy(
        testkit::workspace_root().join("libraries/radlib.cal"),
        dir.join("radlib.cal"),
    )
    .unwrap();
}

#[test]
fn texpict_in_radtrace_renders_as_its_texdata_in_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d);
    let native = ours(d, &format!("{TEXPICT}{GEOMETRY}"));
    let flat = ours(d, &GEOMETRY.replace("bumped plastic", "void plastic"));
    let via_texdata = ours(d, &format!("{TEXDATA}{GEOMETRY}"));
    for (k, (a, b)) in native.iter().zip(&via_texdata).enumerate() {
        assert!(
            (a - b).abs() <= 1e-3 * b.abs() + 1e-6,
            "ray {k}: texpict {a}, its texdata {b}, both in radtrace"
        );
    }
    std::fs::write(d.join("theirs.rad"), format!("{TEXDATA}{GEOMETRY}")).unwrap();
    rad.octree(d, &["theirs.rad"], "theirs");
    let out = testkit::run_with_stdin(
        rad.cmd("rtrace")
            .current_dir(d)
            .args(["-h", "-ab", "0", "-dj", "0", "-ov", "theirs.oct"]),
        Some(rays().as_bytes()),
    );
    assert!(
        out.status.success(),
        "rtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let theirs = first_channel(&out.stdout);
    assert_eq!(native.len(), theirs.len());
    let (mut worst, mut bumped, mut lit) = (0.0f64, 0, 0);
    for (k, ((o, t), f)) in native.iter().zip(&theirs).zip(&flat).enumerate() {
        // a bump tilted away from a grazing sun is dark in both
        if *t > 0.05 {
            lit += 1;
            worst = worst.max((o / t - 1.0).abs());
        }
        assert!(
            (o - t).abs() <= 0.005 * t + 1e-3,
            "ray {k}: texpict in radtrace {o}, its texdata in rtrace {t}"
        );
        bumped += usize::from((o / f - 1.0).abs() > 0.02);
    }
    assert!(lit > native.len() * 9 / 10, "only {lit} points sunlit");
    // the bumps must show: most points differ from the flat surface
    assert!(
        bumped > native.len() / 2,
        "only {bumped} of {} points bumped",
        native.len()
    );
    eprintln!(
        "texpict vs texdata in rtrace: {} points, largest difference {worst:.1e}",
        native.len()
    );
}

#[test]
fn texpict_arguments_are_checked_with_a_location() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d);
    let cases = [
        (
            "4 0.75 0.4 0.2 0.75",
            "tile aspect 0.75 does not match the picture's height / width 0.5",
        ),
        (
            "5 0.5 0.4 0.2 0.75 1",
            "expected 1 to 4 real arguments (aspect, x scale, y scale, multiplier), found 5",
        ),
        ("3 0.5 -1 1", "the real arguments must be positive"),
    ];
    for (reals, want) in cases {
        let scene = format!(
            "void texpict bumped\n5 red grn blue bump.hdr texpict.cal\n0\n{reals}\n{GEOMETRY}"
        );
        let prims = parse(d, "bad.rad", &scene);
        let files = radtrace::shading::PatternFiles::with_path(vec![d.to_path_buf()]);
        let e = radtrace::Renderer::with_files(&prims, Options::default(), &files)
            .err()
            .expect("a bad texpict must not build");
        let text = e.to_string();
        assert!(
            text.contains("bad.rad:1:1:")
                && text.contains("texpict 'bumped'")
                && text.contains(want),
            "{text}"
        );
    }
}
