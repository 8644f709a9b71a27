//! Helpers shared by the integration tests: running the binary, checking
//! an output with real `oconv`, reading primitives back.
#![allow(dead_code)] // each test binary uses a different part

use std::path::Path;
use std::process::Command;

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mog2rad"))
}

/// One Radiance primitive as read back: modifier, type, identifier, reals.
#[derive(Debug, Clone, PartialEq)]
pub struct Prim {
    pub modifier: String,
    pub typ: String,
    pub id: String,
    pub reals: Vec<f64>,
}

/// Reads the primitives of a Radiance file (no `!` commands), panicking on
/// anything malformed: the tests' own strict reader.
pub fn parse_prims(text: &str) -> Vec<Prim> {
    let toks: Vec<&str> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim_start().starts_with('!'))
        .flat_map(|l| l.split_whitespace())
        .collect();
    let mut i = 0;
    let mut out = Vec::new();
    let num = |t: &str| -> f64 {
        let x: f64 = t.parse().unwrap_or_else(|_| panic!("not a number: '{t}'"));
        assert!(x.is_finite(), "non-finite number '{t}'");
        x
    };
    while i < toks.len() {
        let (m, t, id) = (toks[i], toks[i + 1], toks[i + 2]);
        i += 3;
        if t == "alias" {
            i += 1;
            continue;
        }
        let ns: usize = toks[i].parse().unwrap();
        i += 1 + ns;
        let ni: usize = toks[i].parse().unwrap();
        i += 1 + ni;
        let nr: usize = toks[i].parse().unwrap();
        i += 1;
        let reals = toks[i..i + nr].iter().map(|t| num(t)).collect();
        i += nr;
        out.push(Prim {
            modifier: m.into(),
            typ: t.into(),
            id: id.into(),
            reals,
        });
    }
    out
}

/// Plastic definitions for every modifier a scene uses (that is not
/// defined by an alias in it), for checking scenes made without `-M`.
pub fn plastic_for(texts: &[&str]) -> String {
    let mut mods = std::collections::BTreeSet::new();
    let mut aliases = std::collections::BTreeSet::new();
    for text in texts {
        let toks: Vec<&str> = text
            .lines()
            .filter(|l| !l.trim_start().starts_with('#') && !l.trim_start().starts_with('!'))
            .flat_map(|l| l.split_whitespace())
            .collect();
        let mut i = 0;
        while i + 2 < toks.len() {
            if toks[i + 1] == "alias" {
                aliases.insert(toks[i + 2].to_string());
                mods.insert(toks[i + 3].to_string());
                i += 4;
                continue;
            }
            mods.insert(toks[i].to_string());
            i += 3;
            let ns: usize = toks[i].parse().unwrap();
            i += 1 + ns;
            let ni: usize = toks[i].parse().unwrap();
            i += 1 + ni;
            let nr: usize = toks[i].parse().unwrap();
            i += 1 + nr;
        }
    }
    let mut s = String::new();
    for m in mods.difference(&aliases) {
        if m != "void" {
            s.push_str(&format!("void plastic {m}\n0\n0\n5 .5 .5 .5 0 0\n"));
        }
    }
    s
}

/// Runs real `oconv` on `scene` (with `materials` before it) in `dir`,
/// asserting it succeeds with nothing on stderr. Returns false when real
/// Radiance is not installed (outside CI).
pub fn oconv_accepts(dir: &Path, materials: &str, scene: &str) -> bool {
    let Some(rad) = testkit::radiance() else {
        return false;
    };
    std::fs::write(dir.join("zz-materials.rad"), materials).unwrap();
    std::fs::write(dir.join("zz-scene.rad"), scene).unwrap();
    let out = rad
        .cmd("oconv")
        .current_dir(dir)
        .args(["zz-materials.rad", "zz-scene.rad"])
        .output()
        .expect("run oconv");
    assert!(
        out.status.success(),
        "oconv failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "oconv warned: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out.stdout.is_empty(), "oconv wrote no octree");
    true
}

/// `getbbox -h` of a scene, as [xmin, xmax, ymin, ymax, zmin, zmax].
pub fn getbbox(dir: &Path, scene: &str) -> Option<[f64; 6]> {
    let rad = testkit::radiance()?;
    std::fs::write(dir.join("zz-bbox.rad"), scene).unwrap();
    let out = rad
        .cmd("getbbox")
        .current_dir(dir)
        .args(["-h", "zz-bbox.rad"])
        .output()
        .expect("getbbox");
    assert!(
        out.status.success(),
        "getbbox failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Vec<f64> = String::from_utf8(out.stdout)
        .unwrap()
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    Some([v[0], v[1], v[2], v[3], v[4], v[5]])
}
