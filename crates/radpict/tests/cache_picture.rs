//! A picture through the irradiance cache: the same for any thread count,
//! and, in a furnace, as far from the exact value as rpict's own cache.

use radpict::view::View;
use radpict::{render, Sampling};

/// A closed 4 x 4 x 3 m box, every wall diffuse with reflectance 0.5, no
/// light: with the ambient value 1 after three bounces every wall's
/// radiance is 0.5^4 = 0.0625 wherever it is seen.
const BOX: &str = testkit::CLOSED_BOX;

const VIEW: &str = "-vtv -vp 2 0.3 1.5 -vd 0 1 -0.3 -vu 0 0 1 -vh 80 -vv 60";
const EXACT: f64 = 0.0625;

fn picture(aa: f64, threads: usize) -> Vec<f64> {
    let prims = radscene::parse_str(BOX, "box.rad").unwrap();
    let r = radtrace::Renderer::new(
        &prims,
        radtrace::Options {
            ab: 3,
            ad: 64,
            as_: 16,
            aa,
            av: glam::DVec3::ONE,
            ..radtrace::Options::default()
        },
    )
    .unwrap();
    let cam = View::parse(VIEW).unwrap().setup().unwrap();
    let s = Sampling {
        ps: 1,
        pj: 0.0,
        ..Sampling::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let (img, _) = pool.install(|| render(&r, &cam, 24, 18, &s)).unwrap();
    img.pixels.iter().map(|p| f64::from(p[1])).collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn a_cached_picture_is_the_same_for_any_thread_count() {
    let a = picture(0.2, 1);
    assert!(a == picture(0.2, 2), "1 and 2 threads differ");
    assert!(a == picture(0.2, 3), "1 and 3 threads differ");
}

/// Pure Monte Carlo gets the furnace exact; the cache is biased low, as
/// Radiance's is (its gradients extrapolate from hemispheres that do not
/// quite reach the horizon, bounce after bounce): rpict's picture at these
/// settings is 18 % dark on average. Ours must be within 4 % of rpict's.
#[test]
fn the_furnace_picture_is_rpict_s() {
    for v in picture(0.0, 2) {
        assert!((v / EXACT - 1.0).abs() < 1e-5, "Monte Carlo {v}");
    }
    let ours = mean(&picture(0.2, 2)) / EXACT;
    assert!(ours > 0.75 && ours < 1.0, "cached mean {ours}");
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("box.rad");
    std::fs::write(&scene, BOX).unwrap();
    let oct = testkit::run_with_stdin(rad.cmd("oconv").arg(&scene), None).stdout;
    let octp = dir.path().join("box.oct");
    std::fs::write(&octp, oct).unwrap();
    let mut c = rad.cmd("rpict");
    c.args(["-x", "24", "-y", "18", "-pa", "0", "-ps", "1", "-pj", "0"]);
    c.args(["-ab", "3", "-ad", "64", "-as", "16", "-aa", "0.2"]);
    c.args(["-av", "1", "1", "1"]);
    c.args(VIEW.split_whitespace());
    c.arg(&octp);
    let out = testkit::run_with_stdin(&mut c, None);
    assert!(out.status.success());
    let (img, _) = radimage::hdr::read(&out.stdout[..], "rpict").unwrap();
    assert_eq!((img.width, img.height), (24, 18));
    let theirs: Vec<f64> = img.pixels.iter().map(|p| f64::from(p[1])).collect();
    let theirs = mean(&theirs) / EXACT;
    assert!(
        (ours / theirs - 1.0).abs() < 0.04,
        "cached furnace mean {ours:.3} against rpict's {theirs:.3} (exact 1)"
    );
}
