//! Sunlight thrown by a planar mirror onto a wall, against real rtrace:
//! rtrace finds it as a virtual source (its default `-dr 1`), and so must
//! we; with `-dr 0` both see the wall lit by the sun alone. Deterministic in
//! both (`-ab 0`, the sun aimed at its centre), so the tolerance is 1 %.

use glam::DVec3;
use radtrace::run::Quantity;
use radtrace::trace::Options;
use std::path::Path;

mod common;

use common::compare;

fn ours(dir: &Path, scene: &str, rays: &str, q: Quantity, dr: u32) -> Vec<f64> {
    common::ours(
        dir,
        scene,
        rays,
        q,
        Options {
            dr,
            ..Options::default()
        },
    )
}

/// rtrace deterministic: no interreflection, the sun aimed at its centre.
fn theirs(rad: &testkit::Radiance, dir: &Path, scene: &str, rays: &str, args: &[&str]) -> Vec<f64> {
    let mut a: Vec<&str> = vec!["-ab", "0", "-dj", "0"];
    a.extend_from_slice(args);
    common::theirs(rad, dir, scene, rays, &a)
}

fn p3(v: DVec3) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

/// Sun, ground, a wall at x = 0 facing +x, and a tilted coloured mirror at
/// x = 4 that throws a patch of sun onto the wall about (0, 0, 0.7).
fn scene() -> String {
    let sun = DVec3::new(0.3, 0.1, 0.9).normalize();
    let out = DVec3::new(-1.0, 0.0, -0.2).normalize();
    let n = (sun + out).normalize();
    let u = n.cross(DVec3::Z).normalize() * 0.5;
    let v = n.cross(u).normalize() * 0.5;
    let c = DVec3::new(4.0, 0.0, 1.5);
    let m = [c - u - v, c + u - v, c + u + v, c - u + v];
    // Newell's normal of the outline is u x v, which is the mirror's front.
    assert!(u.cross(v).dot(n) > 0.0);
    format!(
        "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 {} 0.5\n\
         void plastic grey 0 0 5 .4 .4 .4 0 0\n\
         grey polygon ground 0 0 12 -1 -5 0  10 -5 0  10 5 0  -1 5 0\n\
         grey polygon wall 0 0 12 0 -5 0  0 5 0  0 5 3  0 -5 3\n\
         void mirror silver 0 0 3 .9 .8 .7\n\
         silver polygon glass 0 0 12 {}  {}  {}  {}\n",
        p3(sun),
        p3(m[0]),
        p3(m[1]),
        p3(m[2]),
        p3(m[3])
    )
}

// In the patch (two points), beside it on the wall, and on the ground in
// the sun and in the mirror's shadow (which falls near x = 3.5).
const SENSORS: &str = "0.001 0 0.7 1 0 0\n0.001 0.2 0.85 1 0 0\n0.001 3 2 1 0 0\n\
                       6 2 0.001 0 0 1\n3.5 0 0.001 0 0 1\n";

#[test]
fn sun_reflected_by_a_planar_mirror_matches_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();
    let a = ours(dir.path(), &scene, SENSORS, Quantity::Irradiance, 1);
    let b = theirs(&rad, dir.path(), &scene, SENSORS, &["-I"]);
    compare("-dr 1", &a, &b, 0.01, 1e-6);
    // The patch is really there: sun on the wall plus the mirror's share,
    // in the mirror's colour.
    assert!(a[0] > 2.0 * a[6] && a[3] > 2.0 * a[6], "{a:?}");
    let ratio = (a[0] - a[6]) / (a[1] - a[7]);
    assert!((ratio - 0.9 / 0.8).abs() < 1e-3, "{a:?}");
    let a0 = ours(dir.path(), &scene, SENSORS, Quantity::Irradiance, 0);
    let b0 = theirs(&rad, dir.path(), &scene, SENSORS, &["-I", "-dr", "0"]);
    compare("-dr 0", &a0, &b0, 0.01, 1e-6);
    // Without relays the patch points see only the sun, as the point beside.
    compare("no patch", &a0[0..3], &a0[6..9], 0.01, 1e-6);
    // And a view of the patch (radiance off the plastic wall).
    let view = "2 0 0.7 -1 0 0\n2 0.2 0.85 -1 0 0\n";
    let a = ours(dir.path(), &scene, view, Quantity::Radiance, 1);
    let b = theirs(&rad, dir.path(), &scene, view, &[]);
    compare("view", &a, &b, 0.01, 1e-6);
}

/// A small lamp seen by the wall through the mirror (a local virtual
/// source), and the sun in two mirrors (relays 2, `-dr 2`).
#[test]
fn lamp_in_a_mirror_and_two_relays_match_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let lamp = "void light bulb 0 0 3 1250 1250 1250\nbulb sphere lamp 0 0 4 2 0 1 0.01\n\
                void plastic grey 0 0 5 .4 .4 .4 0 0\n\
                grey polygon wall 0 0 12 0 -5 0  0 5 0  0 5 3  0 -5 3\n\
                void mirror silver 0 0 3 .9 .8 .7\n\
                silver polygon m 0 0 12 4 -1 0.5  4 -1 2.5  4 1 2.5  4 1 0.5\n";
    let rays = "0.001 -2 1 1 0 0\n0.001 0 1 1 0 0\n0.001 1 2 1 0 0\n";
    let a = ours(dir.path(), lamp, rays, Quantity::Irradiance, 1);
    let b = theirs(&rad, dir.path(), lamp, rays, &["-I", "-ds", "0"]);
    compare("lamp", &a, &b, 0.01, 1e-6);
    let a0 = ours(dir.path(), lamp, rays, Quantity::Irradiance, 0);
    // The lamp itself stands in the way of the middle point's image.
    assert!(a[0] > 1.2 * a0[0] && a[3] == a0[3], "{a:?} {a0:?}");

    // Sun low from +x; mirror A on the floor sends it towards -x and up
    // to mirror B (x = -3, facing +x), which sends it up to the ceiling
    // about x = 6.3: there only with -dr 2. The point in front of B sees
    // the sun and its image in A.
    let two = "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 1 0 0.3 0.5\n\
               void plastic grey 0 0 5 .4 .4 .4 0 0\n\
               grey polygon ceiling 0 0 12 -5 -5 4  -5 5 4  10 5 4  10 -5 4\n\
               void mirror silver 0 0 3 .9 .8 .7\n\
               silver polygon a 0 0 12 0 -1 0  2 -1 0  2 1 0  0 1 0\n\
               silver polygon b 0 0 12 -3 -2 0  -3 2 0  -3 2 4  -3 -2 4\n";
    let rays = "6.3 0 3.999 0 0 -1\n6.3 3 3.999 0 0 -1\n0 0 3.999 0 0 -1\n-2.999 0 1.2 1 0 0\n";
    for dr in [1u32, 2] {
        let a = ours(dir.path(), two, rays, Quantity::Irradiance, dr);
        let d = dr.to_string();
        let b = theirs(&rad, dir.path(), two, rays, &["-I", "-dr", &d]);
        compare(&format!("-dr {dr}"), &a, &b, 0.01, 1e-6);
        // Twice reflected: the mirror's colour squared.
        assert_eq!(a[0] > 1.0, dr == 2, "{a:?}");
    }
}

/// Mirrors with alternate materials (`void`, glass, plastic, none): a
/// shadow ray to the sun passes them as their alternate, while each still
/// throws the sun's image up to a point above it.
#[test]
fn mirrors_with_alternates_match_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut scene = String::from(
        "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 -0.3 0.2 0.9327 0.5\n\
         void plastic grey 0 0 5 .4 .4 .4 0 0\nvoid glass gl 0 0 3 .9 .9 .9\n\
         grey polygon ground 0 0 12 -5 -5 0  10 -5 0  10 5 0  -5 5 0\n",
    );
    let mut rays = String::new();
    for (k, alt) in ["void", "gl", "grey", ""].iter().enumerate() {
        let x0 = 2.0 * k as f64;
        let nargs = if alt.is_empty() { 0 } else { 1 };
        scene.push_str(&format!(
            "void mirror m{k} {nargs} {alt} 0 3 .9 .8 .7\n\
             m{k} polygon p{k} 0 0 12 {x0} 0 2  {} 0 2  {} 1 2  {x0} 1 2\n",
            x0 + 1.0,
            x0 + 1.0
        ));
        // Below, where the sun is seen through the panel; above, facing
        // down, where its image is seen in it.
        rays.push_str(&format!(
            "{} 0.07 0.001 0 0 1\n{} 0.29 3 0 0 -1\n",
            x0 + 0.5 + 0.3 * 2.0 / 0.9327,
            x0 + 0.5 + 0.3 / 0.9327
        ));
    }
    let a = ours(dir.path(), &scene, &rays, Quantity::Irradiance, 1);
    let b = theirs(&rad, dir.path(), &scene, &rays, &["-I"]);
    compare("alternates", &a, &b, 0.01, 1e-6);
    // void passes the sun whole, glass most of it, plastic and a bare mirror none.
    assert!(
        a[0] > 50.0 && a[6] > 0.7 * a[0] && a[12] == 0.0 && a[18] == 0.0,
        "{a:?}"
    );
    // Every panel, whatever its alternate, relays the sun.
    for k in 0..4 {
        assert!(a[6 * k + 3] > 40.0, "{k}: {a:?}");
    }
}

/// A ring (disc) mirror relays the sun too; points beside its image see
/// nothing (there is no other surface).
#[test]
fn ring_mirror_matches_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 -0.3 0.2 0.9327 0.5\n\
                 void mirror silver 0 0 3 .9 .8 .7\nsilver ring disc 0 0 8 0 0 1  0 0 1  0 0.8\n";
    let rays = "0 0 3 0 0 -1\n-0.3 0.2 3 0 0 -1\n2 2 3 0 0 -1\n";
    let a = ours(dir.path(), scene, rays, Quantity::Irradiance, 1);
    let b = theirs(&rad, dir.path(), scene, rays, &["-I"]);
    compare("ring", &a, &b, 0.01, 1e-6);
    assert!(a[0] > 40.0 && a[6] == 0.0, "{a:?}");
}
