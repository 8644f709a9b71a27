//! Correctness measurement (1) of issue 12, kept as a test: the illuminance
//! at a desk point of the thesis's test room summed from a hemispherical
//! fisheye radiance picture (L cos theta d omega over its pixels) equals
//! the renderer's own irradiance at the point (radtrace -I) to 1 %.
//!
//! The picture at `-ab N` holds the radiance the point's hemisphere samples
//! at `-ab N+1` see, so the two must agree. Both are Monte Carlo: the
//! picture's noise averages over its thousands of pixels, the irradiance
//! estimate's is set by `-ad` (about 0.5 % at 8192 here), so 1 % holds
//! with room to spare; the release benchmark (scripts/bench/radpict.sh)
//! repeats it at full resolution and more bounces.

use radpict::view::View;
use radpict::Sampling;
use radtrace::{Options, Renderer};
use std::path::PathBuf;

fn renderer(name: &str, options: Options) -> Renderer {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../radtrace/tests/data")
        .join(name);
    // skybright.cal is bundled with the renderer
    Renderer::from_files(&[path], options).unwrap()
}

#[test]
fn fisheye_sum_equals_irradiance_in_the_test_room() {
    let point = glam::DVec3::new(2.0, 2.0, 0.85);
    let cam = View::parse("-vth -vp 2 2 0.85 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180")
        .unwrap()
        .setup()
        .unwrap();
    // picture at -ab 1 against irradiance at -ab 2
    let pic_opt = Options {
        ab: 1,
        ad: 16,
        ..Options::default()
    };
    let pic = renderer("testroom.rad", pic_opt);
    let s = Sampling {
        ps: 1,
        pj: 1.0,
        ..Sampling::default()
    };
    let (img, stats) = radpict::render(&pic, &cam, 100, 100, &s).unwrap();
    assert!(stats.outside > 0 && stats.traced == 100 * 100);
    let e_pic = radpict::fisheye::illuminance(&img, &cam).unwrap();
    let irr_opt = Options {
        ab: 2,
        ad: 8192,
        ..Options::default()
    };
    let irr = renderer("testroom.rad", irr_opt);
    let e_pt = radtrace::run::lux(irr.irradiance(point, glam::DVec3::Z, 7, 0).unwrap());
    let d = e_pic / e_pt - 1.0;
    eprintln!(
        "fisheye {e_pic:.2} lux, irradiance {e_pt:.2} lux: {:+.2} %",
        100.0 * d
    );
    assert!(e_pt > 100.0, "the desk is lit: {e_pt} lux");
    assert!(
        d.abs() < 0.01,
        "fisheye {e_pic:.2} lux, irradiance {e_pt:.2} lux: {:.2} %",
        100.0 * d
    );
}
