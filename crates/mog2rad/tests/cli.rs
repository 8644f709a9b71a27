//! Command-line conventions: usage errors exit 2, bad input exits 1 and
//! leaves no output file, a closed pipe is a quiet success, help ends with
//! examples.

mod common;

use std::io::{Read, Write};
use std::process::Stdio;

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["--torus-step", "0"][..],
        &["--torus-step", "400"],
        &["--torus-tolerance", "-1"],
        &["--units", "furlong"],
        &["--torus-step", "5", "--torus-tolerance", "0.1"],
    ] {
        let out = testkit::run_with_stdin(common::bin().args(args), Some(b"mog 1\n"));
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stderr).contains("mog2rad") || !out.stderr.is_empty());
    }
}

#[test]
fn bad_input_leaves_no_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.rad");
    std::fs::write(&target, "old\n").unwrap();
    let out = testkit::run_with_stdin(
        common::bin().args(["-o", target.to_str().unwrap(), "-"]),
        Some(b"mog 1\nsphere 0 0 0 1\nsphere 0 0\n"),
    );
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr)
            .lines()
            .next()
            .unwrap()
            .split(':')
            .take(3)
            .collect::<Vec<_>>(),
        ["mog2rad", " <stdin>", "3"]
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "temporary left behind"
    );
    let out = testkit::run_with_stdin(
        common::bin().args(["-o", target.to_str().unwrap(), "-"]),
        Some(b"mog 1\nsphere 0 0 0 1\n"),
    );
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&target)
        .unwrap()
        .starts_with("# mog2rad -o "));
}

#[test]
fn closed_pipe_is_a_quiet_success() {
    let mut mog = String::from("mog 1\nmaterial m\n");
    for i in 0..50_000 {
        mog.push_str(&format!("sphere {i} 0 0 0.5\n"));
    }
    let mut child = common::bin()
        .arg("-")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(mog.as_bytes());
    });
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 64];
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    assert!(first.starts_with(b"# mog2rad -"));
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn help_ends_with_examples() {
    let out = common::bin().arg("--help").output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success());
    let tail = text.split("EXAMPLES:").nth(1).expect("an EXAMPLES section");
    assert!(tail.contains("mog2rad -M materials.rad"));
}
