//! Instances placed with `!xform` are the same scene as instances expanded:
//! real Radiance `xform` runs the scene's inline commands (as oconv does), and
//! what it writes must equal our own expansion, primitive by primitive.

mod common;

use common::Prim;

const SCENE: &str = "mog 1
units cm
define bolt
material steel
cylinder 0 0 0 0 0 4 0.5 capped
sphere 0 0 4 0.7
enddef
define bracket
object plate
polygon 4
0 0 0
10 0 0
10 5 0
0 5 0
instance bolt 1 0 0 2 0 1 0 2 0 0 1 0
instance bolt 0 1 0 8 -1 0 0 3 0 0 1 0
torus 5 2.5 0 0 1 0 1 0 0 3 0.5 90
enddef
material paint
object wall
instance bracket 1 0 0 100 0 1 0 0 0 0 1 50
instance bracket 0 0 2 0 0 2 0 -30 -2 0 0 10
instance bracket 0.8660254037844387 -0.5 0 7 0.5 0.8660254037844387 0 8 0 0 1 9
material red
instance bracket -1 0 0 0 0 1 0 0 0 0 1 0
";

fn convert(args: &[&str], dir: &std::path::Path) -> String {
    let out = testkit::run_with_stdin(
        common::bin().current_dir(dir).args(args).arg("-"),
        Some(SCENE.as_bytes()),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn key(p: &Prim) -> (String, String, Vec<i64>) {
    // Order-free comparison: modifier, type and reals rounded to 1e-9; a
    // ring's normal compared as a direction (xform scales it, Radiance
    // normalises it).
    let mut r = p.reals.clone();
    if p.typ == "ring" {
        let n = (r[3] * r[3] + r[4] * r[4] + r[5] * r[5]).sqrt();
        r[3..6].iter_mut().for_each(|x| *x /= n);
    }
    (
        p.modifier.clone(),
        p.typ.clone(),
        r.iter().map(|x| (x * 1e9).round() as i64).collect(),
    )
}

#[test]
fn xform_placements_equal_expansion() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let expanded = convert(&[], dir.path());
    let placed = convert(&["--defs", "d"], dir.path());
    assert!(placed.contains("# mog2rad: instances: 5 placed with !xform, 3 expanded (not rotation, uniform scale and translation)"), "{placed}");
    std::fs::write(dir.path().join("scene.rad"), &placed).unwrap();
    let out = rad
        .cmd("xform")
        .current_dir(dir.path())
        .arg("scene.rad")
        .output()
        .unwrap();
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let via_xform = String::from_utf8(out.stdout).unwrap();
    // Resolve the inherit aliases as oconv would: by the latest definition.
    let mut resolved = String::new();
    let mut alias = std::collections::BTreeMap::new();
    let toks: Vec<&str> = via_xform
        .lines()
        .filter(|l| !l.starts_with('#'))
        .flat_map(str::split_whitespace)
        .collect();
    let mut i = 0;
    while i < toks.len() {
        if toks[i + 1] == "alias" {
            alias.insert(toks[i + 2].to_string(), toks[i + 3].to_string());
            i += 4;
            continue;
        }
        let m = alias
            .get(toks[i])
            .cloned()
            .unwrap_or_else(|| toks[i].to_string());
        let nr_at = i + 3 + 2;
        let nr: usize = toks[nr_at].parse().unwrap();
        resolved.push_str(&format!(
            "{m} {} {} 0 0 {nr} {}\n",
            toks[i + 1],
            toks[i + 2],
            toks[nr_at + 1..nr_at + 1 + nr].join(" ")
        ));
        i = nr_at + 1 + nr;
    }
    let mut a: Vec<_> = common::parse_prims(&expanded).iter().map(key).collect();
    let mut b: Vec<_> = common::parse_prims(&resolved).iter().map(key).collect();
    a.sort();
    b.sort();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.0, &x.1), (&y.0, &y.1));
        for (p, q) in x.2.iter().zip(&y.2) {
            // xform prints 12 significant digits; coordinates here are below 2 m.
            assert!((p - q).abs() <= 10, "{x:?} vs {y:?}");
        }
    }
    let mats = common::plastic_for(&[&expanded]);
    common::oconv_accepts(dir.path(), &mats, &placed);
}
