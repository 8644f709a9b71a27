//! The real `.cal` files shipped with Radiance, loaded unchanged and
//! evaluated against the real `rcalc` on the same inputs.

use radcal::{RayEnv, Scratch, Session};

/// Evaluate `exprs` from `file` (in its own context, as rtrace does) for
/// each direction, with the given real arguments.
fn ours(
    path: Vec<std::path::PathBuf>,
    file: &str,
    exprs: &[&str],
    args: &[f64],
    rays: &[[f64; 3]],
) -> Vec<Vec<f64>> {
    let mut s = Session::new(path).expect("session");
    let ctx = s.use_file(file).expect("load");
    let origin = radcal::Loc {
        file: "test.rad".into(),
        line: 1,
        col: 1,
    };
    let entries: Vec<_> = exprs
        .iter()
        .map(|e| s.parse_expr(e, &ctx, &origin).expect("parse"))
        .collect();
    let (prog, warnings) = s.compile(&entries).expect("compile");
    assert!(warnings.is_empty(), "{warnings:?}");
    let mut scratch = Scratch::new();
    rays.iter()
        .map(|d| {
            let mut env = RayEnv {
                args: args.to_vec(),
                ..Default::default()
            };
            env.chan[0..3].copy_from_slice(d);
            env.chan[3..6].copy_from_slice(&[0.2, -0.3, 0.93]);
            env.chan[6..9].copy_from_slice(&[2.0 * d[0], 2.0 * d[1] + 1.0, 2.0 * d[2]]);
            env.chan[10] = -d[2];
            let mut ev = prog.evaluator(&env, &mut scratch);
            (0..entries.len())
                .map(|i| ev.eval(i).expect("eval"))
                .collect()
        })
        .collect()
}

fn rcalc(
    rad: &testkit::Radiance,
    file: &str,
    exprs: &[&str],
    args: &[f64],
    rays: &[[f64; 3]],
) -> Vec<Vec<f64>> {
    let mut defs: Vec<String> = args
        .iter()
        .enumerate()
        .map(|(i, a)| format!("A{}={a:e};", i + 1))
        .collect();
    defs.push(format!("AC={};", args.len()));
    let outs: Vec<String> = exprs
        .iter()
        .enumerate()
        .map(|(i, e)| format!("${}={e};", i + 1))
        .collect();
    let input: String = rays
        .iter()
        .map(|d| format!("{:e} {:e} {:e}\n", d[0], d[1], d[2]))
        .collect();
    let text = rad.run(
        "rcalc",
        &[
            "-f",
            "rayinit.cal",
            "-f",
            file,
            "-e",
            &defs.concat(),
            "-e",
            "Dx=$1;Dy=$2;Dz=$3;Rdot=-Dz;Nx=0.2;Ny=-0.3;Nz=0.93;Px=2*Dx;Py=2*Dy+1;Pz=2*Dz;",
            "-e",
            &outs.concat(),
        ],
        Some(input.as_bytes()),
    );
    text.lines()
        .map(|l| {
            l.split_whitespace()
                .map(|w| w.parse().expect("number"))
                .collect()
        })
        .collect()
}

fn directions() -> Vec<[f64; 3]> {
    let mut v = Vec::new();
    for i in 0..12 {
        for j in 0..6 {
            let az = i as f64 * 30.0_f64.to_radians() + 0.1;
            let alt = (j as f64 * 17.0 - 10.0).to_radians();
            v.push([alt.cos() * az.cos(), alt.cos() * az.sin(), alt.sin()]);
        }
    }
    v.push([0.0, 0.0, 1.0]);
    v
}

fn compare(file: &str, exprs: &[&str], args: &[f64]) {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let rays = directions();
    let b = rcalc(&rad, file, exprs, args, &rays);
    // With Radiance's own rayinit.cal from the library path ...
    let a = ours(vec![rad.lib.clone()], file, exprs, args, &rays);
    check(file, &rays, &a, &b);
    // ... and with the built-in prelude standing in for it.
    let dir = tempfile::tempdir().expect("tempdir");
    let copy = if file == "rayinit.cal" {
        "rayinit_copy.cal"
    } else {
        file
    };
    std::fs::copy(rad.lib.join(file), dir.path().join(copy)).expect("copy");
    let a = ours(vec![dir.path().to_path_buf()], copy, exprs, args, &rays);
    check(file, &rays, &a, &b);
}

fn check(file: &str, rays: &[[f64; 3]], a: &[Vec<f64>], b: &[Vec<f64>]) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        for (u, v) in x.iter().zip(y) {
            // rcalc prints 9 significant digits (%.9g)
            let tol = 2e-8 * v.abs().max(1e-6);
            assert!(
                (u - v).abs() <= tol,
                "{file} ray {:?} ({k}): ours {u} rcalc {v}",
                rays[k]
            );
        }
    }
}

#[test]
fn skybright_cie_clear_matches_rcalc() {
    // gensky 3 4 11 -a -31.95 -o -115.86 -m -120 +s
    compare(
        "skybright.cal",
        &["skybr", "gamma", "sunnysky"],
        &[1.0, 14.06, 25.74, 0.8441, 0.373648, 0.380788, 0.845806],
    );
}

#[test]
fn skybright_every_sky_type_matches_rcalc() {
    for t in [2.0, 3.0, 4.0] {
        compare(
            "skybright.cal",
            &["skybr"],
            &[t, 9.5, 3.1, 1.2, -0.3, 0.6, 0.74],
        );
    }
}

#[test]
fn perezlum_matches_rcalc() {
    // Perez coefficients as gendaylit writes them.
    compare(
        "perezlum.cal",
        &["skybright", "intersky"],
        &[2.1, 3.4, -1.05, -0.32, 8.9, -2.8, 0.49, 0.37, 0.38, 0.846],
    );
}

#[test]
fn source_cal_functions_match_rcalc() {
    compare(
        "source.cal",
        &[
            "src_theta",
            "src_phi",
            "src_phi2",
            "src_phi4",
            "srcB_vert",
            "srcB_horiz2",
            "flatcorr(2.5)",
            "boxcorr(1)",
            "cylcorr(3)",
        ],
        &[1.5, 0.3, 0.4, 0.2],
    );
}

#[test]
fn rayinit_helpers_match_rcalc() {
    compare(
        "rayinit.cal",
        &[
            "dot(D,N)",
            "cross(2,D,P)",
            "tri(Dx*7,2)",
            "mod(Dy*13,3)",
            "hermite(1,2,3,4,Dz)",
            "bezier(1,2,3,4,Dx)",
            "bspline(1,2,3,4,Dy)",
            "nrand(Dx*100)",
            "rand(Dy)",
            "clipgrey(Dx,Dy,Dz)",
            "sgn(Dx)",
            "inside(-.2,Dz,.5)",
            "xor(Dx,Dy)",
            "Exp(Dz*200)",
            "Sqrt(Dz)",
            "fade(1,2,Dx*20)",
        ],
        &[0.5],
    );
}
