//! The library checker: every entry is put on a test surface, parsed by
//! real `oconv` (which must say nothing), rendered by every renderer
//! given (real `rtrace`, the bundled renderer) at test points, and its
//! data-sheet quantities are read back from the renders.
//!
//! The read-back is a furnace: a sky of radiance 1 over the upper
//! hemisphere (a `glow` on a 180-degree `source`) and black below. Seen
//! from above, a surface under it returns its total reflectance (diffuse
//! plus specular); seen from below, a window or a translucent sheet
//! returns its total transmittance; a light returns its radiance. With
//! one ambient bounce the hemisphere samples all see radiance 1, so the
//! read-back of a plain material is exact to rounding, not to noise.
//! Entries with pictures are read back as the mean over one picture tile
//! (pictures average 1). Pictures and bumps are also lit by a sun at
//! 40 degrees, deterministic direct light, where the renderers must
//! agree point by point. Backgrounds are looked at in several directions
//! under a uniform `skyfunc`: the picture's colour with grey 1 comes back.

use crate::convert::{self, grey};
use crate::error::{Error, Loc};
use crate::index::{Kind, Material};
use crate::resolve::{num, Library};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// One renderer's run of a set of rays.
#[derive(Debug, Clone)]
pub struct TraceRequest<'a> {
    /// Directory with the scene files (and first on the search path).
    pub dir: &'a Path,
    /// Scene files, in order.
    pub files: &'a [PathBuf],
    /// The library root (second on the search path).
    pub library: &'a Path,
    /// Rays: origin and direction.
    pub rays: &'a [[f64; 6]],
    /// Ambient bounces (`-ab`); hemisphere samples `-ad` are set high.
    pub ab: u32,
}

/// A renderer the checker can run: rtrace's rules, radiance per ray.
pub trait Renderer {
    /// Its name in reports.
    fn name(&self) -> &str;
    /// Radiance r g b along each ray, or a message.
    fn trace(&self, req: &TraceRequest) -> Result<Vec<[f64; 3]>, String>;
}

/// Real Radiance: `oconv` (whose every word on stderr is a failure), then
/// `rtrace -h`.
#[derive(Debug, Clone)]
pub struct Rtrace {
    /// Directory of the Radiance programs.
    pub bin: PathBuf,
    /// Radiance's own library directory (rayinit.cal).
    pub lib: PathBuf,
}

/// Hemisphere samples: the furnace's sky is uniform, so every sample of a
/// flat surface sees radiance 1 and a few suffice; these are for the
/// rough specular lobes near the horizon.
pub const AMBIENT_DIVISIONS: u32 = 256;

impl Renderer for Rtrace {
    fn name(&self) -> &str {
        "rtrace"
    }

    fn trace(&self, req: &TraceRequest) -> Result<Vec<[f64; 3]>, String> {
        let raypath = format!(
            "{}:{}:{}",
            req.dir.display(),
            req.library.display(),
            self.lib.display()
        );
        let oct = req.dir.join("check.oct");
        let out = Command::new(self.bin.join("oconv"))
            .args(req.files)
            .env("RAYPATH", &raypath)
            .current_dir(req.dir)
            .output()
            .map_err(|e| format!("cannot run oconv: {e}"))?;
        let warn = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() || !warn.trim().is_empty() {
            return Err(format!("oconv: {}", warn.trim()));
        }
        std::fs::write(&oct, &out.stdout)
            .map_err(|e| format!("cannot write {}: {e}", oct.display()))?;
        let ad = AMBIENT_DIVISIONS.to_string();
        let ab = req.ab.to_string();
        let mut child = Command::new(self.bin.join("rtrace"))
            .args([
                "-h", "-ab", &ab, "-ad", &ad, "-aa", "0", "-as", "0", "-lw", "1e-5", "-dj", "0",
                "-ds", "0", "-st", "0",
            ])
            .arg(&oct)
            .env("RAYPATH", &raypath)
            .current_dir(req.dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot run rtrace: {e}"))?;
        let input = rays_text(req.rays);
        let mut stdin = child.stdin.take().ok_or("rtrace: no stdin")?;
        let writer = std::thread::spawn(move || {
            use std::io::Write;
            let _ = stdin.write_all(input.as_bytes());
        });
        let out = child
            .wait_with_output()
            .map_err(|e| format!("rtrace: {e}"))?;
        let _ = writer.join();
        let warn = String::from_utf8_lossy(&out.stderr);
        // A sky of glows alone (the background check) is no light source
        // for rtrace's direct calculation, and it says so; that is all it may say.
        let warn: Vec<&str> = warn
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.contains("warning - no light sources found"))
            .collect();
        if !out.status.success() || !warn.is_empty() {
            return Err(warn.join("; "));
        }
        parse_values(&String::from_utf8_lossy(&out.stdout), req.rays.len())
    }
}

/// Rays as rtrace reads them.
pub fn rays_text(rays: &[[f64; 6]]) -> String {
    let mut s = String::new();
    for r in rays {
        let _ = writeln!(
            s,
            "{} {} {} {} {} {}",
            num(r[0]),
            num(r[1]),
            num(r[2]),
            num(r[3]),
            num(r[4]),
            num(r[5])
        );
    }
    s
}

/// `r g b` lines to values; exactly `n` are expected.
pub fn parse_values(text: &str, n: usize) -> Result<Vec<[f64; 3]>, String> {
    let v: Vec<f64> = text
        .split_whitespace()
        .map(|w| {
            w.parse::<f64>()
                .map_err(|e| format!("bad value '{w}': {e}"))
        })
        .collect::<Result<_, _>>()?;
    if v.len() != 3 * n {
        return Err(format!("{} values for {n} rays", v.len()));
    }
    Ok(v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// One check of one entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// What was checked, e.g. `reflectance (furnace, from above)`.
    pub what: String,
    /// The data-sheet value, when there is one.
    pub expected: Option<[f64; 3]>,
    /// Each renderer's value (a mean over the test points).
    pub values: Vec<(String, [f64; 3])>,
    /// Largest difference between renderers point by point, relative.
    pub spread: f64,
    /// Whether the check passed.
    pub ok: bool,
}

/// The checks of one entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Code or background name.
    pub entry: String,
    /// Where it is in the index.
    pub loc: Loc,
    /// The checks, or a failure to render at all.
    pub findings: Result<Vec<Finding>, String>,
}

impl Report {
    /// Whether every check passed.
    pub fn ok(&self) -> bool {
        matches!(&self.findings, Ok(f) if f.iter().all(|f| f.ok))
    }

    /// One line per check.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        match &self.findings {
            Err(e) => {
                let _ = writeln!(s, "{}: {}: FAIL: {e}", self.loc, self.entry);
            }
            Ok(fs) => {
                for f in fs {
                    let _ = write!(
                        s,
                        "{} {}: {}",
                        if f.ok { "ok  " } else { "FAIL" },
                        self.entry,
                        f.what
                    );
                    if let Some(e) = f.expected {
                        let _ = write!(s, ": expected {}", rgb(e));
                    }
                    for (n, v) in &f.values {
                        let _ = write!(s, ", {n} {}", rgb(*v));
                    }
                    let _ = writeln!(s, " (renderers within {:.2} %)", 100.0 * f.spread);
                }
            }
        }
        s
    }
}

fn rgb(v: [f64; 3]) -> String {
    format!("{:.4} {:.4} {:.4}", v[0], v[1], v[2])
}

/// Tolerances: (relative, absolute) for the read-back of plain materials,
/// of rough specular ones (sampled lobes), and of pictures (a mean over
/// 400 points of a picture that averages 1), and between renderers.
const TOL_EXACT: (f64, f64) = (0.005, 2e-4);
const TOL_ROUGH: (f64, f64) = (0.02, 2e-3);
const TOL_PICTURE: (f64, f64) = (0.04, 2e-3);
const TOL_RENDERERS: (f64, f64) = (0.02, 2e-3);

const FURNACE: &str = "void glow furnace_glow\n0\n0\n4 1 1 1 0\n\nfurnace_glow source furnace_sky\n0\n0\n4 0 0 1 180\n\n";
const SUN: &str = "void light sun_light\n0\n0\n3 1e6 1e6 1e6\n\nsun_light source sun\n0\n0\n4 0.5 0.4 0.766 0.5\n\n";

fn within(a: f64, b: f64, tol: (f64, f64)) -> bool {
    (a - b).abs() <= tol.1 + tol.0 * a.abs().max(b.abs())
}

fn mean(v: &[[f64; 3]]) -> [f64; 3] {
    let n = v.len().max(1) as f64;
    let mut m = [0.0; 3];
    for x in v {
        for c in 0..3 {
            m[c] += x[c] / n;
        }
    }
    m
}

/// Each renderer's name and values.
type Runs = Vec<(String, Vec<[f64; 3]>)>;

/// Runs every renderer on the rays and compares them point by point.
fn run_all(renderers: &[&dyn Renderer], req: &TraceRequest) -> Result<(Runs, f64, bool), String> {
    let mut all = Vec::new();
    for r in renderers {
        let v = r.trace(req).map_err(|e| format!("{}: {e}", r.name()))?;
        all.push((r.name().to_string(), v));
    }
    let mut spread: f64 = 0.0;
    let mut agree = true;
    if let Some((_, first)) = all.first() {
        for (_, other) in &all[1..] {
            for (a, b) in first.iter().zip(other) {
                for c in 0..3 {
                    let d = (a[c] - b[c]).abs() / a[c].abs().max(b[c].abs()).max(1e-9);
                    if !within(a[c], b[c], TOL_RENDERERS) {
                        agree = false;
                    }
                    if a[c].abs().max(b[c].abs()) > 1e-3 {
                        spread = spread.max(d);
                    }
                }
            }
        }
    }
    Ok((all, spread, agree))
}

/// An r g b triple.
pub type Rgb = [f64; 3];

/// What the furnace must read back for a material, from above and from
/// below (None: no read-back that way), and the tolerance.
pub fn expected(k: &Kind) -> (Option<Rgb>, Option<Rgb>, (f64, f64)) {
    match k {
        Kind::Plastic {
            diffuse,
            specularity,
            roughness,
        } => (
            Some(diffuse.map(|d| d + specularity)),
            Some([0.0; 3]),
            if *roughness > 0.0 && *specularity > 0.0 {
                TOL_ROUGH
            } else {
                TOL_EXACT
            },
        ),
        Kind::Metal {
            reflectance,
            roughness,
            ..
        } => (
            Some(*reflectance),
            Some([0.0; 3]),
            if *roughness > 0.0 {
                TOL_ROUGH
            } else {
                TOL_EXACT
            },
        ),
        Kind::Mirror { reflectance } => (Some(*reflectance), None, TOL_EXACT),
        Kind::Glass {
            transmittance,
            index,
        } => {
            let tn = transmittance.map(convert::glass_transmissivity);
            let refl = if index.is_none() {
                Some(tn.map(convert::glass_reflectance))
            } else {
                None
            };
            (
                refl,
                if index.is_none() {
                    Some(*transmittance)
                } else {
                    None
                },
                TOL_EXACT,
            )
        }
        Kind::Trans {
            diffuse,
            specularity,
            roughness,
            diffuse_transmittance,
            specular_transmittance,
            tint,
        } => (
            Some(tint.map(|t| t * diffuse + specularity)),
            Some(tint.map(|t| t * (diffuse_transmittance + specular_transmittance))),
            if *roughness > 0.0 && *specularity > 0.0 {
                TOL_ROUGH
            } else {
                TOL_EXACT
            },
        ),
        Kind::Light { radiance }
        | Kind::Glow { radiance, .. }
        | Kind::Spotlight { radiance, .. } => (Some(*radiance), None, TOL_EXACT),
    }
}

/// The test surface: a 10 m square at z = 0 facing `n` (up, or the
/// spotlight's aim).
fn surface(code: &str, n: [f64; 3]) -> String {
    // two tangents of n
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let n = n.map(|v| v / l);
    let a = if n[2].abs() < 0.9 {
        [0.0, 0.0, 1.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let cross = |p: [f64; 3], q: [f64; 3]| {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    };
    let u = cross(a, n);
    let ul = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = u.map(|v| v / ul);
    let v = cross(n, u);
    let mut s = format!("{code} polygon test_surface\n0\n0\n12");
    for (su, sv) in [(-5.0, -5.0), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)] {
        for c in 0..3 {
            let _ = write!(s, " {}", num(su * u[c] + sv * v[c]));
        }
    }
    s.push('\n');
    s
}

/// Checks one material of the library with the renderers given, in a
/// scratch directory `dir`.
pub fn check_material(
    lib: &Library,
    m: &Material,
    renderers: &[&dyn Renderer],
    dir: &Path,
) -> Report {
    let findings = check_material_inner(lib, m, renderers, dir);
    Report {
        entry: m.code.clone(),
        loc: m.loc.clone(),
        findings,
    }
}

fn check_material_inner(
    lib: &Library,
    m: &Material,
    renderers: &[&dyn Renderer],
    dir: &Path,
) -> Result<Vec<Finding>, String> {
    let text_of = |m: &Material| -> Result<String, String> {
        let (defs, _) = lib.definitions(m).map_err(|e| e.to_string())?;
        Ok(defs.iter().map(|d| d.to_text() + "\n").collect())
    };
    let defs_text = text_of(m)?;
    // The furnace reads back the data sheet: without the bump, which only
    // tilts normals (a tilted normal sees some of the black ground), and
    // with the picture, which averages 1 over a tile.
    let mut flat = m.clone();
    flat.bump = None;
    let flat_text = text_of(&flat)?;
    let spot = if let Kind::Spotlight { direction, .. } = &m.kind {
        Some(*direction)
    } else {
        None
    };
    let normal = spot.unwrap_or([0.0, 0.0, 1.0]);
    let scene = dir.join("scene.rad");
    let write = |text: &str| {
        std::fs::write(&scene, text).map_err(|e| format!("cannot write {}: {e}", scene.display()))
    };
    let files = vec![scene.clone()];
    let textured = m.picture.is_some() || m.bump.is_some();
    let n_side = if textured { 20 } else { 1 };
    // test points: one for a plain material, a 20 x 20 grid over one tile
    // of the largest picture otherwise
    let tile = [
        &m.picture.as_ref().map(|p| p.size),
        &m.bump.as_ref().map(|b| b.size),
    ]
    .iter()
    .filter_map(|s| **s)
    .fold([0.0f64, 0.0f64], |a, s| [a[0].max(s[0]), a[1].max(s[1])]);
    let points: Vec<(f64, f64)> = if textured {
        let mut p = Vec::new();
        for j in 0..n_side {
            for i in 0..n_side {
                let s = n_side as f64;
                p.push((
                    -tile[0] / 2.0 + (i as f64 + 0.37) / s * tile[0],
                    -tile[1] / 2.0 + (j as f64 + 0.61) / s * tile[1],
                ));
            }
        }
        p
    } else {
        vec![(0.13, 0.27), (-1.1, 0.6)]
    };
    let (above, below, tol) = expected(&m.kind);
    let tol = if textured { TOL_PICTURE } else { tol };
    let mut findings = Vec::new();
    let nl = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
    let n = normal.map(|v| v / nl);
    let rays = |side: f64| -> Vec<[f64; 6]> {
        points
            .iter()
            .map(|(x, y)| {
                // a point on the surface: for the up-facing square, (x, y, 0)
                let p = if spot.is_some() {
                    [0.0, 0.0, 0.0]
                } else {
                    [*x, *y, 0.0]
                };
                [
                    p[0] + side * n[0],
                    p[1] + side * n[1],
                    p[2] + side * n[2],
                    -side * n[0],
                    -side * n[1],
                    -side * n[2],
                ]
            })
            .collect()
    };
    write(&format!(
        "# radlib check: {}\n{FURNACE}{flat_text}{}",
        m.code,
        surface(&m.code, normal)
    ))?;
    for (side, want, what) in [
        (
            1.0,
            above,
            if m.kind.is_emitter() {
                "radiance (seen from the front)"
            } else {
                "reflectance (furnace, seen from above)"
            },
        ),
        (-1.0, below, "transmittance (furnace, seen from below)"),
    ] {
        let Some(want) = want else { continue };
        let rays = rays(side);
        let req = TraceRequest {
            dir,
            files: &files,
            library: &lib.root,
            rays: &rays,
            ab: 1,
        };
        let (all, spread, agree) = run_all(renderers, &req)?;
        let values: Vec<(String, [f64; 3])> =
            all.iter().map(|(n, v)| (n.clone(), mean(v))).collect();
        let ok = agree
            && values
                .iter()
                .all(|(_, v)| (0..3).all(|c| within(v[c], want[c], tol)));
        findings.push(Finding {
            what: what.to_string(),
            expected: Some(want),
            values,
            spread,
            ok,
        });
    }
    if textured && !m.kind.is_emitter() {
        write(&format!(
            "# radlib check: {} in sunlight\n{SUN}{defs_text}{}",
            m.code,
            surface(&m.code, normal)
        ))?;
        let rays = rays(1.0);
        let req = TraceRequest {
            dir,
            files: &files,
            library: &lib.root,
            rays: &rays,
            ab: 0,
        };
        let (all, spread, agree) = run_all(renderers, &req)?;
        let values: Vec<(String, [f64; 3])> =
            all.iter().map(|(n, v)| (n.clone(), mean(v))).collect();
        // the pattern must show: the points differ
        let varies = all.first().is_some_and(|(_, v)| {
            let g: Vec<f64> = v.iter().map(|c| grey(*c)).collect();
            let (lo, hi) = g
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
            hi > lo * 1.02
        });
        findings.push(Finding {
            what: "picture and bump in sunlight (400 points agree)".into(),
            expected: None,
            values,
            spread,
            ok: agree && varies,
        });
    }
    Ok(findings)
}

/// Checks a background: under a uniform `skyfunc` of 1 the sky must show
/// the picture's colour at grey 1 in every direction, alike in every renderer.
pub fn check_background(
    lib: &Library,
    name: &str,
    renderers: &[&dyn Renderer],
    dir: &Path,
) -> Report {
    let loc = lib
        .index
        .backgrounds
        .get(name)
        .map_or_else(|| Loc::file(name), |b| b.loc.clone());
    let findings = (|| -> Result<Vec<Finding>, String> {
        let r = lib.background(name).map_err(|e| e.to_string())?;
        let scene = dir.join("scene.rad");
        let text = format!("# radlib check: background {name}\nvoid brightfunc skyfunc\n2 skybr skybright.cal\n0\n3 3 1 1\n\n{}", r.to_text());
        std::fs::write(&scene, text)
            .map_err(|e| format!("cannot write {}: {e}", scene.display()))?;
        let files = vec![scene];
        let mut rays = Vec::new();
        for alt in [-30.0f64, 5.0, 20.0, 45.0, 70.0] {
            for az in [10.0f64, 100.0, 190.0, 280.0] {
                let (a, z) = (alt.to_radians(), az.to_radians());
                rays.push([0.0, 0.0, 0.0, a.cos() * z.cos(), a.cos() * z.sin(), a.sin()]);
            }
        }
        let req = TraceRequest {
            dir,
            files: &files,
            library: &lib.root,
            rays: &rays,
            ab: 0,
        };
        let (all, spread, agree) = run_all(renderers, &req)?;
        let grey_one = all
            .iter()
            .all(|(_, v)| v.iter().all(|c| within(grey(*c), 1.0, TOL_EXACT)));
        let values = all.iter().map(|(n, v)| (n.clone(), mean(v))).collect();
        Ok(vec![Finding {
            what: "sky colour at grey 1 in 20 directions".into(),
            expected: None,
            values,
            spread,
            ok: agree && grey_one,
        }])
    })();
    Report {
        entry: format!("background {name}"),
        loc,
        findings,
    }
}

/// Checks the whole library: every material, every background. Each
/// entry gets a fresh scratch directory under `dir`.
pub fn check_all(
    lib: &Library,
    renderers: &[&dyn Renderer],
    dir: &Path,
) -> Result<Vec<Report>, Error> {
    let mut out = Vec::new();
    let sub = |name: &str| -> Result<PathBuf, Error> {
        let d = dir.join(name);
        std::fs::create_dir_all(&d).map_err(|e| Error::File {
            loc: Loc::file(d.display().to_string()),
            message: format!("cannot create: {e}"),
        })?;
        Ok(d)
    };
    for m in lib.index.materials.values() {
        let d = sub(&m.code)?;
        out.push(check_material(lib, m, renderers, &d));
    }
    for name in lib.index.backgrounds.keys() {
        let d = sub(&format!("background-{name}"))?;
        out.push(check_background(lib, name, renderers, &d));
    }
    Ok(out)
}
