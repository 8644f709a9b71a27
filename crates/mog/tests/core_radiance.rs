//! mogcheck against the real Radiance: what `oconv` warns about and drops
//! (non-planar vertex, zero area, illegal radii, zero radius) must be
//! exactly what mogcheck calls an error, case by case, including polygons
//! lifted just inside and just outside Radiance's planarity tolerance at
//! several distances from the origin.

use mog::read::Reader;
use mog::write::fmt_f64;
use std::collections::BTreeSet;

/// (MOG record text, Radiance primitive type and real arguments).
fn cases() -> Vec<(String, String)> {
    let mut v = Vec::new();
    let f = fmt_f64;
    // Squares in the plane z = h with one vertex lifted by d.
    for h in [0.0, 3e-6, 1e-3, 1.0, 10.0, 1e3, 1e6] {
        let tol = if h <= 1e-5 { 1e-5 } else { 1e-5 * h };
        for k in [0.3, 0.9, 1.1, 3.0] {
            let d = k * tol;
            let pts = [
                (0.0, 0.0, h),
                (1.0, 0.0, h),
                (1.0, 1.0, h + d),
                (0.0, 1.0, h),
            ];
            let mog = format!(
                "polygon 4\n{}",
                pts.iter()
                    .map(|p| format!("{} {} {}\n", f(p.0), f(p.1), f(p.2)))
                    .collect::<String>()
            );
            let rad = format!(
                "polygon 12 {}",
                pts.iter()
                    .map(|p| format!("{} {} {}", f(p.0), f(p.1), f(p.2)))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            v.push((mog, rad));
        }
    }
    // Tilted: the plane x + y + z = 3, one vertex pushed along the normal.
    for k in [0.5, 2.0] {
        let d = k * 1e-5 * 3.0 / 3f64.sqrt();
        let n = 1.0 / 3f64.sqrt();
        let p = [
            (3.0, 0.0, 0.0),
            (0.0, 3.0, 0.0),
            (0.0, 0.0, 3.0),
            (1.5 + d * n, 0.0 + d * n, 1.5 + d * n),
        ];
        let mog = format!(
            "polygon 4\n{}",
            p.iter()
                .map(|p| format!("{} {} {}\n", f(p.0), f(p.1), f(p.2)))
                .collect::<String>()
        );
        let rad = format!(
            "polygon 12 {}",
            p.iter()
                .map(|p| format!("{} {} {}", f(p.0), f(p.1), f(p.2)))
                .collect::<Vec<_>>()
                .join(" ")
        );
        v.push((mog, rad));
    }
    v.push((
        "polygon 3\n0 0 0\n1 0 0\n2 0 0\n".into(),
        "polygon 9 0 0 0 1 0 0 2 0 0".into(),
    ));
    v.push((
        "polygon 3\n0 0 0\n1 0 0\n0 1 0\n".into(),
        "polygon 9 0 0 0 1 0 0 0 1 0".into(),
    ));
    for r in [0.0, 5e-7, 1e-6, 1.1e-6, 1.0] {
        v.push((
            format!("sphere 0 0 0 {}\n", f(r)),
            format!("sphere 4 0 0 0 {}", f(r)),
        ));
        v.push((
            format!("cylinder 0 0 0 0 0 1 {}\n", f(r)),
            format!("cylinder 7 0 0 0 0 0 1 {}", f(r)),
        ));
        v.push((
            format!("reducer 0 0 0 {0} 0 0 1 {0}\n", f(r)),
            format!("cone 8 0 0 0 0 0 1 {0} {0}", f(r)),
        ));
        v.push((
            format!("reducer 0 0 0 0 0 0 1 {}\n", f(r)),
            format!("cone 8 0 0 0 0 0 1 0 {}", f(r)),
        ));
        v.push((
            format!("disc 0 0 0 0 0 1 {}\n", f(r)),
            format!("ring 8 0 0 0 0 0 1 0 {}", f(r)),
        ));
        v.push((
            format!("disc 0 0 0 0 0 1 {} {}\n", f(1.0 + r), f(1.0)),
            format!("ring 8 0 0 0 0 0 1 1 {}", f(1.0 + r)),
        ));
    }
    v.push((
        "cylinder 0 0 0 0 0 0 1\n".into(),
        "cylinder 7 0 0 0 0 0 0 1".into(),
    ));
    v
}

#[test]
fn mogcheck_errors_are_what_oconv_drops_or_warns_about() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let cases = cases();
    let mut mog = String::from("mog 1\n");
    let mut scene = String::from("void plastic m 0 0 5 .5 .5 .5 0 0\n");
    for (i, (m, r)) in cases.iter().enumerate() {
        mog.push_str(&format!("object c{i}\n{m}"));
        let (kind, args) = r.split_once(' ').unwrap();
        let (n, nums) = args.split_once(' ').unwrap();
        scene.push_str(&format!("m {kind} c{i} 0 0 {n} {nums}\n"));
    }
    let mut ours = BTreeSet::new();
    mog::check::check(Reader::new(mog.as_bytes(), "cases.mog"), |d| {
        if d.severity == mog::check::Severity::Error {
            ours.insert(d.object.clone());
        }
        Ok(())
    })
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cases.rad"), &scene).unwrap();
    let out = rad
        .cmd("oconv")
        .arg("cases.rad")
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    let theirs: BTreeSet<String> = stderr
        .lines()
        .filter(|l| l.contains("warning"))
        .filter_map(|l| {
            l.rsplit_once(" \"")
                .map(|(_, name)| name.trim_end_matches('"').to_string())
        })
        .collect();
    assert!(
        theirs.len() >= 10,
        "oconv found too little to compare: {stderr}"
    );
    assert_eq!(
        ours, theirs,
        "mogcheck errors vs oconv warnings\noconv said:\n{stderr}\nscene:\n{scene}"
    );
}
