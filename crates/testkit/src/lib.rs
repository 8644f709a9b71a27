//! Test helpers shared by every crate (a dev-dependency only).
//!
//! * [`Golden`]: the one harness for every crate's command-line golden
//!   cases: a folder per case with `cmd` (commands and `a | b` pipelines,
//!   split like a shell without running one; `$IN`, `$OUT`, `$ROOT`),
//!   optional `stdin`, inputs, and the expected `stdout`, `stderr`, `status`
//!   and `files/` (every file created, byte for byte, or numerically per an
//!   optional `tolerance` file). Each case runs in a fresh temporary folder;
//!   `BLESS=1` rewrites what differs and fails. The full layout is in
//!   [`cases`] and `docs/testing.md`.
//! * [`golden`]: compare one output with a checked-in file; `BLESS=1`
//!   rewrites the file **and still fails**, so a bless never passes unnoticed.
//! * [`numeric_diff`]: compare two texts token by token, numbers with a
//!   relative/absolute tolerance, as Radiance's `radcompare` does; never string
//!   equality of floats printed by another program.
//! * [`radiance`]: the real Radiance binaries (pyradiance in the project's
//!   `.venv`). Missing, they fail the test ("run scripts/test"): a skip
//!   printed by a test is swallowed by cargo's harness, so a plain `cargo
//!   test` would pass without comparing anything. `RADIANCE_SKIP=1` is the
//!   explicit opt-out (ignored under `CI=true`, which always fails).
//!
//! * [`meshgen`]: random MOG mesh text (every spelling of a coordinate)
//!   for property tests of the copying and run-reading paths.
//!
//! ```
//! use testkit::{numeric_diff, Tol};
//! // Numbers compare with a tolerance, words exactly.
//! let tol = Tol::new(1e-3, 0.0);
//! assert!(numeric_diff("void light sun 3 1.0000", "void light sun 3 1.0004", tol, true).is_none());
//! assert!(numeric_diff("void light sun 3 1.0", "void light sun 3 1.1", tol, true).is_some());
//! ```

#![warn(missing_docs)]

pub mod cases;
pub mod meshgen;
pub mod mutate;

pub use cases::{golden_cases, Golden, Outcome};

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A closed 4 x 4 x 3 m box of Radiance polygons, every wall `plastic`
/// of reflectance 0.5, no light: the renderers' cache tests' scene (every
/// wall's radiance is known exactly for a given ambient value).
pub const CLOSED_BOX: &str = "void plastic wall 0 0 5 .5 .5 .5 0 0
wall polygon floor 0 0 12 0 0 0 0 4 0 4 4 0 4 0 0
wall polygon ceil 0 0 12 0 0 3 4 0 3 4 4 3 0 4 3
wall polygon w1 0 0 12 0 0 0 4 0 0 4 0 3 0 0 3
wall polygon w2 0 0 12 0 4 0 0 4 3 4 4 3 4 4 0
wall polygon w3 0 0 12 0 0 0 0 0 3 0 4 3 0 4 0
wall polygon w4 0 0 12 4 0 0 4 4 0 4 4 3 4 0 3
";

/// Root of the workspace (the directory holding the top `Cargo.toml`).
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .and_then(Path::parent)
        .expect("crates/testkit has a grandparent")
        .to_path_buf()
}

/// True when running in CI (`CI=true`): missing references are failures.
pub fn in_ci() -> bool {
    std::env::var("CI")
        .map(|v| v == "true" || v == "1")
        .unwrap_or(false)
}

/// Compares `actual` with the golden file at `path`. With `BLESS=1` the file
/// is rewritten and the test fails anyway, naming the file.
pub fn golden(path: impl AsRef<Path>, actual: &str) {
    let path = path.as_ref();
    let bless = std::env::var("BLESS").map(|v| v == "1").unwrap_or(false);
    let expected = std::fs::read_to_string(path).ok();
    if expected.as_deref() == Some(actual) {
        return;
    }
    if bless {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).expect("create golden dir");
        }
        std::fs::write(path, actual).expect("write golden file");
        panic!("blessed {}: rerun without BLESS=1 to check", path.display());
    }
    match expected {
        None => panic!(
            "golden file {} is missing; run with BLESS=1 to create it\n--- actual ---\n{actual}",
            path.display()
        ),
        Some(exp) => panic!(
            "output differs from {} (BLESS=1 rewrites it)\n{}",
            path.display(),
            cases::first_line_diff(&exp, actual)
        ),
    }
}

/// Tolerances for [`numeric_diff`]: numbers a, b are equal when
/// `|a-b| <= abs + rel * max(|a|,|b|)`.
#[derive(Debug, Clone, Copy)]
pub struct Tol {
    /// Relative tolerance, of the larger magnitude.
    pub rel: f64,
    /// Absolute tolerance, in the numbers' own units.
    pub abs: f64,
}

impl Tol {
    /// A tolerance of `rel` relative plus `abs` absolute.
    pub const fn new(rel: f64, abs: f64) -> Tol {
        Tol { rel, abs }
    }
}

/// Compares two texts token by token: tokens that both parse as numbers are
/// compared with `tol`, others must be equal. Lines starting with `#` are
/// skipped when `skip_comments`. Returns the first difference, or `None`.
pub fn numeric_diff(expected: &str, actual: &str, tol: Tol, skip_comments: bool) -> Option<String> {
    let toks = |s: &str| -> Vec<(usize, String)> {
        s.lines()
            .enumerate()
            .filter(|(_, l)| !(skip_comments && l.trim_start().starts_with('#')))
            .flat_map(|(i, l)| {
                l.split_whitespace()
                    .map(move |t| (i + 1, t.to_string()))
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let (e, a) = (toks(expected), toks(actual));
    for (k, ((le, te), (la, ta))) in e.iter().zip(a.iter()).enumerate() {
        match (te.parse::<f64>(), ta.parse::<f64>()) {
            (Ok(x), Ok(y)) => {
                let d = (x - y).abs();
                // Negated on purpose: a NaN on either side must count as a difference.
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                let differs = !(d <= tol.abs + tol.rel * x.abs().max(y.abs()));
                if differs {
                    return Some(format!(
                        "token {k}: expected {te} (line {le}), got {ta} (line {la}), difference {d:e}"
                    ));
                }
            }
            _ if te == ta => {}
            _ => {
                return Some(format!(
                    "token {k}: expected '{te}' (line {le}), got '{ta}' (line {la})"
                ))
            }
        }
    }
    if e.len() != a.len() {
        return Some(format!("expected {} tokens, got {}", e.len(), a.len()));
    }
    None
}

/// Asserts [`numeric_diff`] finds nothing.
pub fn assert_numeric_eq(expected: &str, actual: &str, tol: Tol) {
    if let Some(d) = numeric_diff(expected, actual, tol, true) {
        panic!("numeric mismatch: {d}\n--- expected ---\n{expected}\n--- actual ---\n{actual}");
    }
}

/// The real Radiance install the tests compare against.
#[derive(Debug, Clone)]
pub struct Radiance {
    /// Directory holding `oconv`, `rtrace`, `gensky`, ...
    pub bin: PathBuf,
    /// Directory holding the `.cal` files (RAYPATH).
    pub lib: PathBuf,
}

/// Rays (origin, direction) as rtrace reads them, one per line: every
/// number the shortest text that reads back exactly, in exponent form when
/// tiny or huge, because rtrace takes at most 32 characters of a word (a
/// rotated direction's 6.123e-17 written out in full reads as 0).
pub fn ray_text(rays: &[[f64; 6]]) -> String {
    let num = |x: f64| {
        let a = x.abs();
        if a != 0.0 && !(1e-5..1e15).contains(&a) {
            format!("{x:e}")
        } else {
            format!("{}", x + 0.0)
        }
    };
    rays.iter()
        .map(|r| r.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ") + "\n")
        .collect()
}

/// Illuminance (lux) from an RGB irradiance, Radiance's 179 lm/W and its
/// luminance weights (rcalc's `179*(.265*$1+.670*$2+.065*$3)`).
pub fn lux_of(rgb: &[f64]) -> f64 {
    179.0 * (0.265 * rgb[0] + 0.670 * rgb[1] + 0.065 * rgb[2])
}

impl Radiance {
    /// `oconv SCENES > NAME.oct` in `dir`, which must succeed without a
    /// word on stderr (a warning is a test failure); the octree's path.
    pub fn octree(&self, dir: &Path, scenes: &[&str], name: &str) -> PathBuf {
        let oct = self
            .cmd("oconv")
            .current_dir(dir)
            .args(scenes)
            .output()
            .expect("run oconv");
        assert!(
            oct.status.success() && oct.stderr.is_empty(),
            "oconv {scenes:?}: {}",
            String::from_utf8_lossy(&oct.stderr)
        );
        let path = dir.join(format!("{name}.oct"));
        std::fs::write(&path, &oct.stdout).expect("write the octree");
        path
    }

    /// `rtrace -h -ov ARGS OCTREE` in `dir` over `rays`: the numbers of
    /// each output line (three per ray for `-ov`).
    pub fn rtrace(
        &self,
        dir: &Path,
        octree: &Path,
        args: &[&str],
        rays: &[[f64; 6]],
    ) -> Vec<Vec<f64>> {
        let out = run_with_stdin(
            self.cmd("rtrace")
                .current_dir(dir)
                .args(["-h", "-ov"])
                .args(args)
                .arg(octree),
            Some(ray_text(rays).as_bytes()),
        );
        assert!(
            out.status.success(),
            "rtrace {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| {
                l.split_whitespace()
                    .map(|t| t.parse().unwrap_or_else(|_| panic!("rtrace wrote {l:?}")))
                    .collect()
            })
            .collect()
    }

    /// A command for one of the Radiance programs, with RAYPATH and PATH set.
    pub fn cmd(&self, prog: &str) -> Command {
        let mut c = Command::new(self.bin.join(prog));
        c.env("RAYPATH", format!(".:{}", self.lib.display()));
        let path = std::env::var("PATH").unwrap_or_default();
        c.env("PATH", format!("{}:{path}", self.bin.display()));
        c
    }

    /// Runs a program with arguments and optional stdin, returning stdout;
    /// panics with its stderr on failure (a test helper).
    pub fn run(&self, prog: &str, args: &[&str], stdin: Option<&[u8]>) -> String {
        let out = run_with_stdin(self.cmd(prog).args(args), stdin);
        if !out.status.success() {
            panic!(
                "{prog} {args:?} failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        String::from_utf8(out.stdout).expect("utf-8 output")
    }
}

/// Copies program `from` to `to` (an "installed" copy, for tests that run
/// a binary away from the source tree) and runs it once with `--version`,
/// retrying while the system says the file is busy: a test thread that
/// forked while the copy was still open for writing holds it open until it
/// execs (ETXTBSY); after one successful start, nothing else can.
pub fn install_copy(from: &Path, to: &Path) {
    std::fs::copy(from, to)
        .unwrap_or_else(|e| panic!("copy {} to {}: {e}", from.display(), to.display()));
    for _ in 0..500 {
        match Command::new(to).arg("--version").output() {
            Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy => {
                std::thread::sleep(std::time::Duration::from_millis(10))
            }
            Ok(_) => return,
            Err(e) => panic!("{}: {e}", to.display()),
        }
    }
    panic!("{} stays busy", to.display());
}

/// Runs a prepared command with the given stdin bytes.
pub fn run_with_stdin(cmd: &mut Command, stdin: Option<&[u8]>) -> Output {
    use std::io::Write;
    cmd.stdin(if stdin.is_some() {
        Stdio::piped()
    } else {
        Stdio::null()
    })
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("spawn");
    if let Some(data) = stdin {
        let mut si = child.stdin.take().expect("stdin");
        let data = data.to_vec();
        // A thread, so a program that writes before reading all input cannot deadlock us.
        let t = std::thread::spawn(move || {
            let _ = si.write_all(&data);
        });
        let out = child.wait_with_output().expect("wait");
        let _ = t.join();
        out
    } else {
        child.wait_with_output().expect("wait")
    }
}

/// Finds real Radiance: `$RADIANCE_BIN` (and `$RADIANCE_LIB`), else the
/// project's `.venv` pyradiance.
///
/// Absent, it panics, so the test fails and says how to get it: under
/// `CI=true` always, elsewhere unless `RADIANCE_SKIP=1` asks to skip the
/// comparisons, which then return `None`.
pub fn radiance() -> Option<Radiance> {
    let found = locate_radiance();
    if found.is_some() {
        return found;
    }
    match skip_policy(in_ci(), skip_requested()) {
        Skip::Fail(why) => panic!("{why}"),
        Skip::Skip => {
            eprintln!("note: real Radiance not found; skipping the comparison (RADIANCE_SKIP=1)");
            None
        }
    }
}

/// True when `RADIANCE_SKIP=1` asks to skip the comparisons with real Radiance.
pub fn skip_requested() -> bool {
    std::env::var("RADIANCE_SKIP").is_ok_and(|v| v == "1")
}

enum Skip {
    Fail(String),
    Skip,
}

fn skip_policy(ci: bool, requested: bool) -> Skip {
    if ci {
        Skip::Fail("real Radiance (pyradiance 1.3.1) not found under CI=true: run scripts/test, which installs it".to_string())
    } else if requested {
        Skip::Skip
    } else {
        Skip::Fail("real Radiance (pyradiance 1.3.1) not found: run scripts/test, which installs it into .venv/ (or set RADIANCE_SKIP=1 to skip the comparisons with it)".to_string())
    }
}

fn locate_radiance() -> Option<Radiance> {
    if let Ok(bin) = std::env::var("RADIANCE_BIN") {
        let bin = PathBuf::from(bin);
        let lib = std::env::var("RADIANCE_LIB")
            .map(PathBuf::from)
            .unwrap_or_else(|_| bin.with_file_name("lib"));
        if bin.join("oconv").exists() {
            return Some(Radiance { bin, lib });
        }
    }
    let venv_lib = workspace_root().join(".venv").join("lib");
    for entry in std::fs::read_dir(venv_lib).ok()?.flatten() {
        let base = entry.path().join("site-packages").join("pyradiance");
        if base.join("bin").join("oconv").exists() {
            return Some(Radiance {
                bin: base.join("bin"),
                lib: base.join("lib"),
            });
        }
    }
    None
}

#[cfg(test)]
mod ray_tests {
    #[test]
    fn ray_words_fit_rtrace_and_read_back() {
        let r = [[6.123233995736766e-17, -0.0, 1.0, 1e300, 0.1, -2.5e-9]];
        let t = super::ray_text(&r);
        assert_eq!(t, "6.123233995736766e-17 0 1 1e300 0.1 -2.5e-9\n");
        for (w, x) in t.split_whitespace().zip(r[0]) {
            assert!(w.len() <= 32, "{w}");
            assert_eq!(w.parse::<f64>().unwrap(), x + 0.0);
        }
        assert!((super::lux_of(&[1.0, 1.0, 1.0]) - 179.0).abs() < 1e-12);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numeric_diff_uses_tolerance_and_words() {
        let t = Tol::new(1e-3, 0.0);
        assert!(numeric_diff("a 1.0000 2", "a 1.0005 2", t, true).is_none());
        assert!(numeric_diff("a 1.0 2", "a 1.1 2", t, true).is_some());
        assert!(numeric_diff("a 1", "b 1", t, true).is_some());
        assert!(numeric_diff("# x 1\na 1", "# y 2\na 1", t, true).is_none());
        assert!(numeric_diff("a 1 2", "a 1", t, true).is_some());
    }

    #[test]
    fn a_missing_reference_fails_unless_skipping_is_asked_for() {
        assert!(matches!(skip_policy(false, true), Skip::Skip));
        match skip_policy(false, false) {
            Skip::Fail(m) => {
                assert!(m.contains("run scripts/test") && m.contains("RADIANCE_SKIP=1"))
            }
            Skip::Skip => panic!("a plain run skipped silently"),
        }
        // CI fails even when asked to skip.
        assert!(matches!(skip_policy(true, true), Skip::Fail(_)));
    }

    #[test]
    fn workspace_root_has_the_manifest() {
        assert!(workspace_root().join("Cargo.toml").exists());
        assert!(workspace_root().join("crates").is_dir());
    }
}
