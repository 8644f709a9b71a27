//! Bad input to every mogcore filter: one located diagnostic on stderr,
//! exit status 1, and no output file left behind (not even half of one).

use std::fs;
use std::process::Command;

const CASES: &[(&str, &str, &str)] = &[
    ("truncated", "mog 1\npolygon 4\n0 0 0\n1 0 0\n", "in.mog:5:1: file ends inside 'polygon' of 2:1; expected vertex 3 of 4"),
    ("wrong count", "mog 1\nsphere 0 0 1\n", "in.mog:2:13: expected 4 numbers after 'sphere' (cx cy cz r), found 3"),
    ("too many", "mog 1\nsphere 0 0 1 1 1\n", "in.mog:2:16: unexpected '1' after 'sphere'; expected 4 numbers (cx cy cz r)"),
    ("non-number", "mog 1\ncylinder 0 0 0 0 0 one 1\n", "in.mog:2:20: expected a number, found 'one'"),
    ("nan", "mog 1\npolygon 3\n0 0 0\n1 NaN 0\n0 1 0\n", "in.mog:4:3: 'NaN' is not allowed; expected a finite number"),
    ("inf", "mog 1\ndisc 0 0 0 0 0 1 inf\n", "in.mog:2:18: 'inf' is not allowed; expected a finite number"),
    ("overflow", "mog 1\nsphere 0 0 0 1e999\n", "in.mog:2:14: number '1e999' overflows f64; expected a finite number"),
    (
        "empty loop",
        "mog 1\npolygon 3\n0 0 0\n1 0 0\n0 1 0\nhole 0\n",
        "in.mog:6:6: hole with 0 vertices; expected at least 3",
    ),
    ("not mog", "void plastic red\n0\n0\n5 .8 .1 .1 0 0\n", "in.mog:1:1: not a MOG stream: expected 'mog 1' on line 1, found 'void'"),
    (
        "late error",
        "mog 1\nmaterial a\nsphere 0 0 0 1\nmaterial b\npolygon 3\n0 0 0\n1 0 0\n0 1 0\nbogus 3\n",
        "in.mog:9:1: unknown record 'bogus'; expected one of polygon, sphere, cylinder, reducer, torus, disc, vertices, face, material, object, matinfo, define, enddef, instance, units, up, north, origin or a '#' comment",
    ),
    ("zero normal", "mog 1\ndisc 0 0 0 0 0 0 1\n", "in.mog:2:1: zero normal vector in 'disc'; expected a direction"),
    ("bad index", "mog 1\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 7\n", "in.mog:6:1: face index '7' out of range; the vertex table has 3 vertices (0..2)"),
];

fn tools() -> Vec<(&'static str, &'static str, Vec<&'static str>)> {
    vec![
        (
            "mogsplit",
            env!("CARGO_BIN_EXE_mogsplit"),
            vec!["-d", "out", "in.mog"],
        ),
        (
            "moginfo",
            env!("CARGO_BIN_EXE_moginfo"),
            vec!["--json", "-o", "out", "in.mog"],
        ),
        (
            "mogshare",
            env!("CARGO_BIN_EXE_mogshare"),
            vec!["-o", "out", "in.mog"],
        ),
        (
            "mogshare",
            env!("CARGO_BIN_EXE_mogshare"),
            vec!["--unshare", "-o", "out", "in.mog"],
        ),
        (
            "mogcheck",
            env!("CARGO_BIN_EXE_mogcheck"),
            vec!["-o", "out", "in.mog"],
        ),
    ]
}

#[test]
fn every_filter_reports_one_located_error_and_writes_nothing() {
    for (what, text, expected) in CASES {
        for (prog, exe, args) in tools() {
            let dir = tempfile::tempdir().unwrap();
            fs::write(dir.path().join("in.mog"), text).unwrap();
            let out = Command::new(exe)
                .args(&args)
                .current_dir(dir.path())
                .output()
                .unwrap();
            let stderr = String::from_utf8(out.stderr).unwrap();
            assert_eq!(
                out.status.code(),
                Some(1),
                "{prog} {args:?} on {what}: {stderr}"
            );
            assert_eq!(
                stderr,
                format!("{prog}: {expected}\n"),
                "{prog} {args:?} on {what}"
            );
            assert!(
                out.stdout.is_empty(),
                "{prog} on {what} printed {:?}",
                String::from_utf8_lossy(&out.stdout)
            );
            let mut left: Vec<String> = Vec::new();
            for e in walk(dir.path()) {
                left.push(e);
            }
            left.sort();
            let allowed: &[&str] = if prog == "mogsplit" {
                &["in.mog", "out/"]
            } else {
                &["in.mog"]
            };
            assert_eq!(left, allowed, "{prog} on {what} left files behind");
        }
    }
}

fn walk(dir: &std::path::Path) -> Vec<String> {
    let mut v = Vec::new();
    for e in fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        if e.path().is_dir() {
            v.push(format!("{name}/"));
            for sub in walk(&e.path()) {
                v.push(format!("{name}/{sub}"));
            }
        } else {
            v.push(name);
        }
    }
    v
}

#[test]
fn an_existing_output_survives_a_failed_run() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("in.mog"), "mog 1\nsphere 0 0 1\n").unwrap();
    fs::write(dir.path().join("out"), "keep me\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mogshare"))
        .args(["-o", "out", "in.mog"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        fs::read_to_string(dir.path().join("out")).unwrap(),
        "keep me\n"
    );
}

#[test]
fn bad_usage_exits_2() {
    for (exe, args) in [
        (env!("CARGO_BIN_EXE_mogshare"), vec!["--tolerance", "-1"]),
        (
            env!("CARGO_BIN_EXE_mogshare"),
            vec!["--unshare", "--tolerance", "1"],
        ),
        (env!("CARGO_BIN_EXE_moginfo"), vec!["--bogus"]),
        (env!("CARGO_BIN_EXE_mogcheck"), vec!["a", "b"]),
    ] {
        let out = Command::new(exe).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{exe} {args:?}");
    }
}

#[test]
fn a_missing_file_is_bad_input() {
    let out = Command::new(env!("CARGO_BIN_EXE_moginfo"))
        .arg("/nonexistent/x.mog")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .starts_with("moginfo: /nonexistent/x.mog: cannot open:"));
}

#[test]
fn a_broken_pipe_is_quiet_success() {
    use std::io::Write;
    use std::process::Stdio;
    let mut big = String::from("mog 1\n");
    // Spheres pass through mogshare at once, so output starts early.
    for i in 0..100_000 {
        big.push_str(&format!("sphere {i} 0 0 1\n"));
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_mogshare"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(big.as_bytes());
    });
    // Read a little, then close our end of the pipe.
    let mut stdout = child.stdout.take().unwrap();
    let mut buf = [0u8; 64];
    let _ = std::io::Read::read(&mut stdout, &mut buf).unwrap();
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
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

/// 1e300 and 1e-300 are legal MOG numbers (they read back exactly, and the
/// filters that only move records pass them through), but every tool that
/// would compute with them reports them at their record.
#[test]
fn extreme_magnitudes_are_located_errors_where_they_cannot_be_used() {
    let run = |exe: &str, args: &[&str], text: &str| {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("in.mog"), text).unwrap();
        let out = Command::new(exe)
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let huge = "mog 1\nobject big\nsphere 0 0 0 1e300\n";
    let tiny = "mog 1\nobject small\nsphere 0 0 0 1e-300\n";
    let (code, _, err) = run(env!("CARGO_BIN_EXE_moginfo"), &["in.mog"], huge);
    assert_eq!(code, Some(1));
    assert!(
        err.starts_with("moginfo: in.mog:3:1: 'sphere' is too large to measure"),
        "{err}"
    );
    let (code, out, _) = run(env!("CARGO_BIN_EXE_mogcheck"), &["in.mog"], huge);
    assert_eq!(code, Some(1));
    assert!(
        out.starts_with("in.mog:3:1: error: coordinate '1e300' is beyond 1e12 m"),
        "{out}"
    );
    assert!(
        out.trim_end().ends_with("[out-of-range] (object 'big')"),
        "{out}"
    );
    let (code, out, _) = run(env!("CARGO_BIN_EXE_mogcheck"), &["in.mog"], tiny);
    assert_eq!(code, Some(1));
    assert!(
        out.starts_with("in.mog:3:1: error: sphere radius '1e-300' is at most Radiance's FTINY"),
        "{out}"
    );
    for text in [huge, tiny] {
        let (code, out, _) = run(env!("CARGO_BIN_EXE_mogshare"), &["in.mog"], text);
        assert_eq!(code, Some(0));
        assert_eq!(out, format!("mog 1\n# mogshare in.mog\n{}", &text[6..]));
    }
}
