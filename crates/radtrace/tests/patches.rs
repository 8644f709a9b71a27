//! Sunlit patches: the beam of sun through the sunlit room's window is
//! found where it lands, all of it, and sampling it explicitly changes the
//! noise, not the expected value (the room tests against the converged
//! rtrace reference run with patches on, the default).

use radtrace::{Options, Renderer};
use std::path::PathBuf;

#[test]
fn the_sun_through_the_window_lands_on_the_floor_and_the_west_wall() {
    let f = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sunroom.rad");
    let r = Renderer::from_files(&[f], Options::default()).unwrap();
    let s = r.scene();
    let sun = glam::DVec3::new(0.373854, 0.381648, 0.845327).normalize();
    let names: Vec<&str> = s
        .patches
        .iter()
        .map(|p| s.surfaces[p.surf as usize].ident.as_str())
        .collect();
    assert_eq!(names, ["floor", "west_wall"]);
    // The beam's cross-section: the 2 x 2 m north window seen along the
    // sun; what lands on the two patches carries all of it.
    let beam: f64 = s
        .patches
        .iter()
        .map(|p| p.poly.area * p.poly.normal.dot(sun).abs())
        .sum();
    let window = 4.0 * sun.y;
    assert!(
        (beam - window).abs() < 1e-9 * window,
        "{beam} against {window}"
    );
    let off = Renderer::from_files(
        &[PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sunroom.rad")],
        Options {
            patches: false,
            ..Options::default()
        },
    )
    .unwrap();
    assert!(off.scene().patches.is_empty());
}

#[test]
fn a_triangulated_floor_gets_one_patch_per_lit_triangle_and_the_same_beam() {
    let f = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sunroom.rad");
    let text = std::fs::read_to_string(&f).unwrap();
    let floor = "floor_mat polygon floor\n0\n0\n12  0 0 0  0 4 0  4 4 0  4 0 0\n";
    assert!(text.contains(floor));
    let split = text.replace(
        floor,
        // Split along x + y = 4, which the beam crosses.
        "floor_mat polygon floor_a\n0\n0\n9  0 0 0  0 4 0  4 0 0\n\
         floor_mat polygon floor_b\n0\n0\n9  0 4 0  4 4 0  4 0 0\n",
    );
    let prims = radscene::parse_str(&split, "split.rad").unwrap();
    let r = Renderer::new(&prims, Options::default()).unwrap();
    let s = r.scene();
    let names: Vec<&str> = s
        .patches
        .iter()
        .map(|p| s.surfaces[p.surf as usize].ident.as_str())
        .collect();
    assert_eq!(names, ["floor_a", "floor_b", "west_wall"]);
    let sun = glam::DVec3::new(0.373854, 0.381648, 0.845327).normalize();
    let beam: f64 = s
        .patches
        .iter()
        .map(|p| p.poly.area * p.poly.normal.dot(sun).abs())
        .sum();
    assert!((beam - 4.0 * sun.y).abs() < 1e-9, "{beam}");
}
