//! Golden tests of `mogpunch` and `mogtri`: one folder per behaviour under
//! `tests/golden/mogpunch/` and `tests/golden/mogtri/`, holding `cmd` (one
//! command line, or several joined by ` | `, run in a scratch copy of the
//! folder), the input files, `stdin` if any, and the expected
//! `expected.stdout`, `expected.stderr`, `expected.status` and
//! `expected.files.list` (every file the run created, so a failed `-o` run
//! shows it left nothing). `BLESS=1` rewrites the expectations (and fails).
//! A successful run's output must read back as MOG, and its faces must keep
//! the input's total area.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn bin(name: &str) -> PathBuf {
    PathBuf::from(match name {
        "mogpunch" => env!("CARGO_BIN_EXE_mogpunch"),
        "mogtri" => env!("CARGO_BIN_EXE_mogtri"),
        other => panic!("unknown program '{other}' in a golden cmd"),
    })
}

/// Total face area of a MOG text (polygons with holes, and mesh faces).
fn area(text: &str) -> f64 {
    let mut ctx = mog::context::Context::new();
    let mut a = 0.0;
    for r in mog::read::Reader::new(text.as_bytes(), "area") {
        let rec = r.expect("valid MOG").record;
        ctx.update(&rec);
        match &rec {
            // Punched first, so an island inside a hole counts as area.
            mog::Record::Polygon(p) => match mog::geom::punch(p) {
                Ok(v) => a += v.iter().map(mog::geom::polygon_area).sum::<f64>(),
                Err(_) => a += mog::geom::polygon_area(p),
            },
            mog::Record::Face(f) => a += mog::geom::loop_area(&ctx.face_positions(f).unwrap()),
            _ => {}
        }
    }
    a
}

/// Runs `a | b | c` in `dir`, the first reading `stdin`.
fn run_pipeline(cmd: &str, dir: &Path, stdin: Option<Vec<u8>>) -> (Vec<u8>, Vec<u8>, i32) {
    let mut input = stdin;
    let mut stderr = Vec::new();
    let mut status = 0;
    let mut stdout = Vec::new();
    for stage in cmd.trim().split(" | ") {
        let mut words = stage.split_whitespace();
        let prog = words.next().expect("a program in cmd");
        let mut child = Command::new(bin(prog))
            .args(words)
            .current_dir(dir)
            .stdin(if input.is_some() {
                Stdio::piped()
            } else {
                Stdio::null()
            })
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        if let Some(bytes) = input.take() {
            let mut w = child.stdin.take().unwrap();
            std::thread::spawn(move || {
                let _ = w.write_all(&bytes);
            });
        }
        let out = child.wait_with_output().unwrap();
        stderr.extend_from_slice(&out.stderr);
        status = out.status.code().unwrap_or(-1);
        stdout = out.stdout;
        input = Some(stdout.clone());
    }
    (stdout, stderr, status)
}

fn run_case(case: &Path) {
    let cmd = fs::read_to_string(case.join("cmd")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let mut inputs = Vec::new();
    for e in fs::read_dir(case).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        if name != "cmd" && !name.starts_with("expected.") && e.path().is_file() {
            fs::copy(e.path(), tmp.path().join(&name)).unwrap();
            inputs.push(name);
        }
    }
    let stdin = fs::read(case.join("stdin")).ok();
    let (stdout, stderr, status) = run_pipeline(&cmd, tmp.path(), stdin);
    let stdout = String::from_utf8(stdout).unwrap();
    testkit::golden(case.join("expected.stdout"), &stdout);
    testkit::golden(
        case.join("expected.stderr"),
        &String::from_utf8(stderr).unwrap(),
    );
    testkit::golden(case.join("expected.status"), &format!("{status}\n"));
    let mut created: Vec<String> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| !inputs.contains(n))
        .collect();
    created.sort();
    let listing: String = created.iter().map(|n| format!("{n}\n")).collect();
    testkit::golden(case.join("expected.files.list"), &listing);
    if status == 0 {
        let outputs: Vec<String> = if stdout.is_empty() {
            created
                .iter()
                .map(|n| fs::read_to_string(tmp.path().join(n)).unwrap())
                .collect()
        } else {
            vec![stdout]
        };
        let input = inputs
            .iter()
            .filter(|n| n.ends_with(".mog") || *n == "stdin")
            .map(|n| fs::read_to_string(tmp.path().join(n)).unwrap())
            .next()
            .expect("an input file");
        for out in outputs {
            let (a, b) = (area(&input), area(&out));
            // Zero-area faces are dropped, which changes nothing here.
            assert!(
                (a - b).abs() <= 1e-9 * a.max(1e-300),
                "area {a} in, {b} out"
            );
        }
    }
}

fn cases(tool: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(tool);
    let mut v: Vec<PathBuf> = fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    v.sort();
    v
}

fn run_all(tool: &str, at_least: usize) {
    let cases = cases(tool);
    assert!(cases.len() >= at_least, "golden cases missing: {cases:?}");
    let mut failed = Vec::new();
    for case in &cases {
        if let Err(e) = std::panic::catch_unwind(|| run_case(case)) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failed.push(format!("{}: {msg}", case.display()));
        }
    }
    assert!(
        failed.is_empty(),
        "{} golden cases failed:\n{}",
        failed.len(),
        failed.join("\n")
    );
}

#[test]
fn mogpunch_golden() {
    run_all("mogpunch", 6);
}

#[test]
fn mogtri_golden() {
    run_all("mogtri", 6);
}
