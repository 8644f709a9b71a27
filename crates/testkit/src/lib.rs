//! Test helpers shared by every crate (a dev-dependency only).
//!
//! * [`golden`]: compare an output with a checked-in file; `BLESS=1`
//!   rewrites the file **and still fails**, so a bless never passes unnoticed.
//! * [`numeric_diff`]: compare two texts token by token, numbers with a
//!   relative/absolute tolerance, as Radiance's `radcompare` does; never string
//!   equality of floats printed by another program.
//! * [`radiance`]: the real Radiance binaries (pyradiance in the project's
//!   `.venv`), failing rather than skipping under `CI=true`.

pub mod mutate;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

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
            line_diff(&exp, actual)
        ),
    }
}

fn line_diff(expected: &str, actual: &str) -> String {
    let e: Vec<&str> = expected.lines().collect();
    let a: Vec<&str> = actual.lines().collect();
    let mut out = String::new();
    let n = e.len().max(a.len());
    let mut shown = 0;
    for i in 0..n {
        let (x, y) = (e.get(i).copied(), a.get(i).copied());
        if x != y {
            out.push_str(&format!(
                "line {}:\n  - {}\n  + {}\n",
                i + 1,
                x.unwrap_or("<none>"),
                y.unwrap_or("<none>")
            ));
            shown += 1;
            if shown == 20 {
                out.push_str("  ...\n");
                break;
            }
        }
    }
    out
}

/// Runs every CLI golden case under `root`: one folder per behaviour, holding
/// `cmd` (the arguments, one a line, run in that folder), an optional `stdin`,
/// any input files, and the expected `stdout`, `stderr` and `status`.
/// `BLESS=1` rewrites the expectations (and fails). A run must leave its
/// folder as it found it: a failing run with `-o` writes no file and leaves
/// no temporary. Fails unless there are at least `min_cases` folders, so a
/// lost directory cannot pass as "no failures".
pub fn golden_cases(root: impl AsRef<Path>, program: impl AsRef<Path>, min_cases: usize) {
    let (root, program) = (root.as_ref(), program.as_ref());
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)
        .unwrap_or_else(|e| panic!("golden cases in {}: {e}", root.display()))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    assert!(
        dirs.len() >= min_cases,
        "{} golden cases in {}, expected at least {min_cases}",
        dirs.len(),
        root.display()
    );
    let mut failed = Vec::new();
    for d in &dirs {
        if let Err(e) = std::panic::catch_unwind(|| run_golden_case(d, program)) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failed.push(format!(
                "{}: {msg}",
                d.file_name().unwrap_or_default().to_string_lossy()
            ));
        }
    }
    assert!(
        failed.is_empty(),
        "{} golden case(s) failed:\n{}",
        failed.len(),
        failed.join("\n")
    );
}

fn run_golden_case(dir: &Path, program: &Path) {
    let listing = || -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("case dir")
            .map(|e| {
                e.expect("dir entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .filter(|n| !matches!(n.as_str(), "stdout" | "stderr" | "status"))
            .collect();
        v.sort();
        v
    };
    let before = listing();
    let cmd = std::fs::read_to_string(dir.join("cmd")).expect("cmd file");
    let args: Vec<&str> = cmd.lines().filter(|l| !l.is_empty()).collect();
    let stdin = std::fs::read(dir.join("stdin")).ok();
    let out = run_with_stdin(
        Command::new(program).args(&args).current_dir(dir),
        stdin.as_deref(),
    );
    assert_eq!(
        listing(),
        before,
        "{}: the run left files behind",
        dir.display()
    );
    golden(dir.join("stdout"), &String::from_utf8_lossy(&out.stdout));
    golden(dir.join("stderr"), &String::from_utf8_lossy(&out.stderr));
    golden(
        dir.join("status"),
        &format!("{}\n", out.status.code().unwrap_or(-1)),
    );
}

/// Tolerances for [`numeric_diff`]: numbers a, b are equal when
/// `|a-b| <= abs + rel * max(|a|,|b|)`.
#[derive(Debug, Clone, Copy)]
pub struct Tol {
    pub rel: f64,
    pub abs: f64,
}

impl Tol {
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

impl Radiance {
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
/// project's `.venv` pyradiance. `None` when absent; under `CI=true` absence
/// is a failure (panic), because CI must compare against the reference.
pub fn radiance() -> Option<Radiance> {
    let found = locate_radiance();
    if found.is_none() && in_ci() {
        panic!("real Radiance (pyradiance 1.3.1) not found under CI=true: run scripts/test, which installs it");
    }
    if found.is_none() {
        eprintln!(
            "note: real Radiance not found; skipping the comparison (scripts/test installs it)"
        );
    }
    found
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
    fn workspace_root_has_the_manifest() {
        assert!(workspace_root().join("Cargo.toml").exists());
        assert!(workspace_root().join("crates").is_dir());
    }
}
