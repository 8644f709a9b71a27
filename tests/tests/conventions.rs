//! The conventions every program shares, checked on the built binaries:
//! `--version`, usage errors that start with `prog: ` and exit 2, and `-o`
//! files with the mode a shell redirection gives.

use integration::program;
use std::process::Command;

const PROGRAMS: &[&str] = &[
    "eagle2mog",
    "obj2mog",
    "gltf2mog",
    "mogsplit",
    "mogpunch",
    "mogtri",
    "mogshare",
    "moginfo",
    "mogcheck",
    "mog2rad",
    "genrad",
    "radtrace",
    "radlib",
    "ies2lum",
    "radfalse",
    "isolux",
    "xeagle2rad",
];

#[test]
fn every_program_answers_version() {
    for p in PROGRAMS {
        let out = Command::new(program(p)).arg("--version").output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{p} --version");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.starts_with(&format!("{p} ")) && text.trim_end().len() > p.len() + 1,
            "{p} --version printed '{text}'"
        );
    }
}

#[test]
fn usage_errors_start_with_the_program_name() {
    for p in PROGRAMS {
        let out = Command::new(program(p))
            .arg("--no-such-option")
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{p}: a usage error exits 2");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with(&format!("{p}: unexpected argument '--no-such-option'")),
            "{p}: {err}"
        );
    }
}

#[cfg(unix)]
#[test]
fn output_files_get_a_redirections_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    // std creates a file as `>` does: 0666 less the umask.
    let reference = dir.path().join("redirected");
    std::fs::File::create(&reference).unwrap();
    let want = reference.metadata().unwrap().permissions().mode() & 0o777;
    let sky = dir.path().join("sky.rad");
    let out = Command::new(program("genrad"))
        .args(["3", "4", "11", "--emit", "--output"])
        .arg(&sky)
        .output()
        .unwrap();
    assert!(out.status.success());
    let mog = dir.path().join("tree.mog");
    let asc = testkit::workspace_root().join("examples/tree/tree.asc");
    let out = Command::new(program("eagle2mog"))
        .arg("-o")
        .arg(&mog)
        .arg(&asc)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [&sky, &mog] {
        let got = f.metadata().unwrap().permissions().mode() & 0o777;
        assert_eq!(
            got,
            want,
            "{}: mode {got:o}, '>' gives {want:o}",
            f.display()
        );
    }
}
