//! CLI golden cases: one folder per behaviour under `tests/golden/`, holding
//! `cmd` (the arguments, one per line, run in that folder), any input files,
//! and the expected `stdout`, `stderr` and `status`. `BLESS=1` rewrites the
//! expectations (and fails, so a bless is never silent). A run must leave
//! its folder as it found it (failing runs with `-o` write no file).

use std::path::Path;
use std::process::Command;

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !matches!(n.as_str(), "stdout" | "stderr" | "status"))
        .collect();
    v.sort();
    v
}

fn run_case(dir: &Path) {
    let before = listing(dir);
    let cmd = std::fs::read_to_string(dir.join("cmd")).expect("cmd file");
    let args: Vec<&str> = cmd.lines().filter(|l| !l.is_empty()).collect();
    let stdin = std::fs::read(dir.join("stdin")).ok();
    let mut c = Command::new(env!("CARGO_BIN_EXE_eagle2mog"));
    c.args(&args).current_dir(dir);
    c.stdin(if stdin.is_some() {
        std::process::Stdio::piped()
    } else {
        std::process::Stdio::null()
    });
    c.stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let mut child = c.spawn().expect("run eagle2mog");
    if let Some(bytes) = stdin {
        use std::io::Write;
        child.stdin.take().unwrap().write_all(&bytes).unwrap();
    }
    let out = child.wait_with_output().unwrap();
    // A run leaves nothing behind in its folder: no half-written `-o` file,
    // no temporary (the cases with -o are failing runs).
    assert_eq!(
        listing(dir),
        before,
        "{}: the run left files behind",
        dir.display()
    );
    testkit::golden(dir.join("stdout"), &String::from_utf8_lossy(&out.stdout));
    testkit::golden(dir.join("stderr"), &String::from_utf8_lossy(&out.stderr));
    testkit::golden(
        dir.join("status"),
        &format!("{}\n", out.status.code().unwrap_or(-1)),
    );
}

#[test]
fn golden_cases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    assert!(
        dirs.len() >= 10,
        "golden cases missing in {}",
        root.display()
    );
    let mut failed = Vec::new();
    for d in &dirs {
        if let Err(e) = std::panic::catch_unwind(|| run_case(d)) {
            let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
            failed.push(format!(
                "{}: {msg}",
                d.file_name().unwrap().to_string_lossy()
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
