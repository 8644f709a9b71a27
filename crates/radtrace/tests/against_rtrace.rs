//! Our tracer against real rtrace (pyradiance 1.3.1) on the same scene
//! files, where rtrace's answer is deterministic: direct light from a sun
//! (rtrace aims at the sun's centre; we sample its 0.5 degree disc, which
//! changes these values by well under 0.1 %) and pure specular paths. So the
//! material formulas themselves are checked: plastic, metal and trans with
//! the Gaussian specular lobe, glass, dielectric, mirror, trans shadows.

use radtrace::run::Quantity;
use radtrace::trace::Options;

mod common;

use common::{compare, ours, theirs};

const SUN: &str =
    "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 -0.3 0.2 0.9327 0.5\n";

#[test]
fn direct_sun_on_rough_and_smooth_materials_matches_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = format!(
        "{SUN}void plastic pl 0 0 5 .5 .4 .3 .04 .08\nvoid plastic shiny 0 0 5 .2 .2 .2 .06 0\n\
         void metal me 0 0 5 .8 .7 .5 .9 .12\nvoid trans tr 0 0 7 .6 .6 .6 .03 .1 .5 .4\n\
         pl polygon a 0 0 12 0 0 0  1 0 0  1 1 0  0 1 0\nshiny polygon b 0 0 12 2 0 0  3 0 0  3 1 0  2 1 0\n\
         me polygon c 0 0 12 4 0 0  5 0 0  5 1 0  4 1 0\ntr polygon d 0 0 12 6 0 0  7 0 0  7 1 0  6 1 0\n"
    );
    // Views of each patch: near the sun's mirror direction (inside the
    // lobe) and well away from it; and from below for trans.
    let mut rays = String::new();
    for x in [0.5, 2.5, 4.5, 6.5] {
        // The mirror direction of the sun is (0.3, -0.2, 0.9327) reversed.
        rays.push_str(&format!(
            "{} {} 2 {} {} -0.9327\n",
            x - 0.3 * 2.0 / 0.9327 + 0.05,
            0.5 + 0.2 * 2.0 / 0.9327,
            0.3 - 0.05,
            -0.2
        ));
        rays.push_str(&format!("{} 0.5 2 0 0 -1\n", x));
        rays.push_str(&format!("{} -1.5 2 0 1 -1\n", x));
    }
    rays.push_str("6.5 0.5 -1 0 0 1\n6.6 0.4 -1 0.3 -0.2 1\n");
    let a = ours(
        dir.path(),
        &scene,
        &rays,
        Quantity::Radiance,
        Options {
            ds: 0.0,
            ..Options::default()
        },
    );
    let b = theirs(&rad, dir.path(), &scene, &rays, &["-ab", "0", "-dj", "0"]);
    compare("direct", &a, &b, 0.01, 1e-3);
}

#[test]
fn irradiance_under_sun_through_glass_and_trans_matches_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = format!(
        "{SUN}void glass clear 0 0 3 .96 .96 .96\nvoid glass tinted 0 0 4 .5 .6 .7 1.6\n\
         void trans frost 0 0 7 .8 .8 .8 0 0 .6 .7\n\
         clear polygon w1 0 0 12 -10 -10 1  10 -10 1  10 0 1  -10 0 1\n\
         tinted polygon w2 0 0 12 -10 0 1  10 0 1  10 10 1  -10 10 1\n\
         frost polygon w3 0 0 12 -10 -10 3  10 -10 3  10 0 3  -10 0 3\n"
    );
    let rays =
        "0 -5 0 0 0 1\n0 5 0 0 0 1\n0 -5 0 -0.3 0.2 0.9327\n2 5 0 0.5 0 0.866\n0 5 2 0 0 1\n";
    let a = ours(
        dir.path(),
        &scene,
        rays,
        Quantity::Irradiance,
        Options {
            ds: 0.0,
            ..Options::default()
        },
    );
    let b = theirs(
        &rad,
        dir.path(),
        &scene,
        rays,
        &["-I", "-ab", "0", "-dj", "0"],
    );
    compare("irradiance", &a, &b, 0.005, 1e-6);
}

#[test]
fn pure_specular_paths_match_rtrace() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = "void glow skyg 0 0 4 2 3 4 0\nskyg source sky 0 0 4 0 0 1 180\n\
                 void glow floorg 0 0 4 .5 .5 .5 0\nfloorg polygon ground 0 0 12 -50 -50 -5  50 -50 -5  50 50 -5  -50 50 -5\n\
                 void mirror mir 0 0 3 .9 .8 .7\nmir polygon m 0 0 12 0 0 0  1 0 0  1 1 0  0 1 0\n\
                 void glass gl 0 0 3 .9 .9 .9\ngl polygon g 0 0 12 2 0 0  3 0 0  3 1 0  2 1 0\n\
                 void dielectric water 0 0 5 .95 .95 .95 1.33 0\nwater sphere drop 0 0 4 4.5 0.5 0 .4\n";
    let rays = "0.5 0.5 2 0 0 -1\n0.2 0.5 2 0.3 0 -1\n2.5 0.5 2 0 0 -1\n2.5 0.5 2 0.5 0.1 -1\n\
                4.5 0.5 2 0 0 -1\n4.6 0.5 2 0 0 -1\n4.5 0.2 2 0.02 0.1 -1\n";
    let a = ours(
        dir.path(),
        scene,
        rays,
        Quantity::Radiance,
        Options::default(),
    );
    let b = theirs(&rad, dir.path(), scene, rays, &["-ab", "0"]);
    compare("specular", &a, &b, 0.002, 1e-6);
}

#[test]
fn patterns_in_modifier_chains_match_rtrace() {
    // A colorfunc sky seen in a mirror whose normal a texfunc perturbs, and
    // a brightfunc-dimmed plastic under the sun: deterministic in both.
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let cal = dir.path().join("p.cal");
    std::fs::write(
        &cal,
        "skr = 1 + Dz; skg = 2 - Dy; skb = 1 + Dx*Dx;\n\
         xp = 0.05*sin(Py*7); yp = 0.03*cos(Px*5); zp = 0;\n\
         dim = if(Px - 3, 0.25, 1);\n",
    )
    .unwrap();
    let c = cal.display();
    let scene = format!(
        "{SUN}void colorfunc skyc 4 skr skg skb {c} 0 0\nskyc glow skyg 0 0 4 1 1 1 0\nskyg source sky 0 0 4 0 0 1 180\n\
         void texfunc wavy 4 xp yp zp {c} 0 0\nwavy mirror mir 0 0 3 .9 .9 .9\n\
         mir polygon m 0 0 12 0 0 0  2 0 0  2 2 0  0 2 0\n\
         void brightfunc dimmer 2 dim {c} 0 0\ndimmer plastic pl 0 0 5 .6 .5 .4 0 0\n\
         pl polygon f 0 0 12 2 0 0  5 0 0  5 2 0  2 2 0\n"
    );
    let rays = "0.5 0.5 2 0 0 -1\n1.3 1.1 2 0.2 0.1 -1\n2.5 1 2 0 0 -1\n4 1 2 0 0 -1\n";
    let a = ours(
        dir.path(),
        &scene,
        rays,
        Quantity::Radiance,
        Options::default(),
    );
    let b = theirs(&rad, dir.path(), &scene, rays, &["-ab", "0"]);
    compare("patterns", &a, &b, 0.002, 1e-6);
}
