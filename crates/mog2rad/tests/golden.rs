//! CLI golden cases, one folder per behaviour under `tests/golden/`: `cmd`
//! holds the arguments, `input.mog` (also given on stdin) and any other
//! inputs sit beside it; `stdout`, `stderr`, `status` and any files the run
//! writes (`files/...`) are the expected results (`BLESS=1` rewrites them).
//! Every successful output must also be accepted by real `oconv` with no
//! warning, and hold no NaN or infinity.

mod common;

use std::path::{Path, PathBuf};

fn copy_dir(from: &Path, to: &Path) {
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

fn files_under(dir: &Path, base: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files_under(&p, base, out);
        } else {
            out.push(p.strip_prefix(base).unwrap().to_path_buf());
        }
    }
}

fn run_case(case: &Path) {
    let tmp = tempfile::tempdir().unwrap();
    copy_dir(case, tmp.path());
    let before: Vec<PathBuf> = {
        let mut v = Vec::new();
        files_under(tmp.path(), tmp.path(), &mut v);
        v
    };
    let cmd = std::fs::read_to_string(case.join("cmd")).unwrap();
    let args: Vec<&str> = cmd.split_whitespace().collect();
    let input = std::fs::read(case.join("input.mog")).unwrap();
    let out = testkit::run_with_stdin(
        common::bin().current_dir(tmp.path()).args(&args),
        Some(&input),
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    let status = out.status.code().unwrap();
    testkit::golden(case.join("stdout"), &stdout);
    testkit::golden(case.join("stderr"), &stderr);
    testkit::golden(case.join("status"), &format!("{status}\n"));
    let mut after = Vec::new();
    files_under(tmp.path(), tmp.path(), &mut after);
    after.sort();
    let mut written = Vec::new();
    for f in after.iter().filter(|f| !before.contains(f)) {
        let text = std::fs::read_to_string(tmp.path().join(f)).unwrap();
        testkit::golden(case.join("files").join(f), &text);
        written.push(text);
    }
    if status != 0 {
        assert!(
            stdout.is_empty(),
            "{}: a failed run wrote output",
            case.display()
        );
        return;
    }
    for t in std::iter::once(&stdout).chain(written.iter()) {
        let low = t.to_ascii_lowercase();
        assert!(
            !low.contains("nan") && !low.contains("inf "),
            "{}: non-finite number in output",
            case.display()
        );
        common::parse_prims(t);
    }
    let materials = match std::fs::read_to_string(case.join("materials.rad")) {
        Ok(m) => m,
        Err(_) => {
            let mut all: Vec<&str> = vec![&stdout];
            all.extend(written.iter().map(String::as_str));
            common::plastic_for(&all)
        }
    };
    common::oconv_accepts(tmp.path(), &materials, &stdout);
}

#[test]
fn golden_cases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("cmd").exists())
        .collect();
    cases.sort();
    assert!(cases.len() >= 20, "golden cases missing");
    let mut failed = Vec::new();
    for case in &cases {
        if let Err(e) = std::panic::catch_unwind(|| run_case(case)) {
            let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
            failed.push(format!(
                "{}: {msg}",
                case.file_name().unwrap().to_string_lossy()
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
