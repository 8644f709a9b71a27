//! The thesis's torus (§5.4.1) against real Radiance `genworm`, at the
//! thesis's own placement and at several others: every primitive equal
//! within 1e-9 (genworm prints 12 significant digits).
//!
//! About the thesis's numbers: its text calls the pipe "diameter 0.1", but
//! the command passes 0.1 as genworm's `r(t)`, which genworm writes as the
//! cylinder and sphere *radius*. So the command makes a pipe of radius 0.1
//! (diameter 0.2); our MOG record carries a pipe radius, 0.1, to match it.

mod common;

use glam::{DMat3, DVec3};

fn ours(mog: &str, extra: &[&str]) -> String {
    let out = testkit::run_with_stdin(common::bin().args(extra).arg("-"), Some(mog.as_bytes()));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn torus_record(c: DVec3, axis: DVec3, start: DVec3, extra: &str) -> String {
    format!(
        "mog 1\nmaterial A\nobject B\ntorus {} {} {} {} {} {} {} {} {} 5 0.1 90{extra}\n",
        c.x, c.y, c.z, axis.x, axis.y, axis.z, start.x, start.y, start.z
    )
}

const X: &str = "sin((1-t)*PI/2)*5";
const Y: &str = "cos((1-t)*PI/2)*5";

#[test]
fn thesis_torus_equals_genworm() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    // Our first primitive is numbered 1, so genworm is asked for the name `B.1`.
    let reference = rad.run("genworm", &["A", "B.1", X, Y, "0", "0.1", "9"], None);
    let got = ours(&torus_record(DVec3::ZERO, DVec3::Z, DVec3::X, ""), &[]);
    assert_eq!(
        common::parse_prims(&got).len(),
        19,
        "9 cylinders and 10 spheres"
    );
    testkit::assert_numeric_eq(&reference, &got, testkit::Tol::new(0.0, 1e-9));
}

#[test]
fn placed_tori_equal_transformed_genworm() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let worm = rad.run("genworm", &["A", "B.1", X, Y, "0", "0.1", "9"], None);
    // (rx, ry, rz degrees, translation): xform's order, p' = Rz Ry Rx p + t.
    let placements = [
        (0.0, 0.0, 0.0, DVec3::new(10.0, -3.0, 2.5)),
        (0.0, 0.0, 1.0, DVec3::ZERO),
        (90.0, 0.0, 0.0, DVec3::ZERO),
        (0.0, -90.0, 30.0, DVec3::new(1.0, 2.0, 3.0)),
        (17.0, 41.0, -123.0, DVec3::new(-250.0, 1e3, 0.125)),
        (180.0, 0.0, 45.0, DVec3::new(0.0, 0.0, -7.0)),
    ];
    for (rx, ry, rz, t) in placements {
        let q = DMat3::from_rotation_z(f64::to_radians(rz))
            * DMat3::from_rotation_y(f64::to_radians(ry))
            * DMat3::from_rotation_x(f64::to_radians(rx));
        let args: Vec<String> = [
            "-rx",
            &rx.to_string(),
            "-ry",
            &ry.to_string(),
            "-rz",
            &rz.to_string(),
        ]
        .into_iter()
        .map(String::from)
        .chain([
            "-t".into(),
            t.x.to_string(),
            t.y.to_string(),
            t.z.to_string(),
        ])
        .collect();
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let reference = rad.run("xform", &argv, Some(worm.as_bytes()));
        let got = ours(&torus_record(t, q * DVec3::Z, q * DVec3::X, ""), &[]);
        if let Some(d) = testkit::numeric_diff(&reference, &got, testkit::Tol::new(0.0, 1e-9), true)
        {
            panic!("placement rx {rx} ry {ry} rz {rz} t {t}: {d}");
        }
    }
}

#[test]
fn start_direction_need_not_be_square_to_the_axis() {
    // Only the part of `start` across the axis counts.
    let a = ours(&torus_record(DVec3::ZERO, DVec3::Z, DVec3::X, ""), &[]);
    let b = ours(
        &torus_record(
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, 2.0),
            DVec3::new(3.0, 0.0, 5.0),
            "",
        ),
        &[],
    );
    testkit::assert_numeric_eq(&a, &b, testkit::Tol::new(0.0, 1e-12));
}
