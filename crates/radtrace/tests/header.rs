//! radtrace's output header is one real Radiance tools read: `getinfo`
//! prints it back, `getinfo -` strips it, leaving exactly the values
//! radtrace writes with -h.

use std::process::Command;

const SKY: &str = "void glow g 0 0 4 10 10 10 0\ng source sky 0 0 4 0 0 1 180\n";

fn radtrace(dir: &std::path::Path, args: &[&str]) -> String {
    let out = testkit::run_with_stdin(
        Command::new(env!("CARGO_BIN_EXE_radtrace"))
            .args(args)
            .arg("sky.rad")
            .current_dir(dir),
        Some(b"0 0 0 0 0 1\n0 0 0 1 0 0\n"),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn real_getinfo_reads_the_header_and_strips_it() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("sky.rad"), SKY).unwrap();
    let with = radtrace(dir.path(), &["-I", "-ab", "1", "-ad", "16"]);
    let without = radtrace(dir.path(), &["-h", "-I", "-ab", "1", "-ad", "16"]);
    assert!(with.starts_with("#?RADIANCE\n"), "{with}");
    let info = rad.run("getinfo", &[], Some(with.as_bytes()));
    assert!(info.contains("radtrace -I -ab 1 -ad 16 sky.rad"), "{info}");
    assert!(
        info.contains("NCOMP=3") && info.contains("FORMAT=ascii"),
        "{info}"
    );
    let body = rad.run("getinfo", &["-"], Some(with.as_bytes()));
    assert_eq!(body, without);
    let values: Vec<f64> = body
        .split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect();
    let want = [31.4159, 31.4159, 31.4159, 15.708, 15.708, 15.708];
    for (v, w) in values.iter().zip(want) {
        assert!((v - w).abs() < 1e-3 * w, "{values:?}");
    }
    assert_eq!(values.len(), 6);
}
