//! Cross-crate checks: whole pipelines of the toolchain's programs, as a user
//! runs them, compared with real Radiance.
//!
//! Cargo hands an integration test the binaries of its own package only, so
//! these tests find the workspace's programs in the target directory that
//! holds the test executable itself. `cargo test --workspace` (what
//! `scripts/test` runs) builds every binary before any test starts.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The directory holding this build's binaries (`target/debug`).
pub fn bin_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    // target/debug/deps/integration-HASH -> target/debug
    exe.parent()
        .and_then(Path::parent)
        .expect("target dir")
        .to_path_buf()
}

/// Path of one of the workspace's programs; panics with a hint when it has
/// not been built.
pub fn program(name: &str) -> PathBuf {
    let p = bin_dir().join(name);
    assert!(
        p.exists(),
        "{} is not built: run `cargo test --workspace` (or `cargo build --bins`) first",
        p.display()
    );
    p
}

/// Runs `sh -c script` with the programs' directory first on PATH and the
/// project's libraries on RAYPATH; returns (status, stdout, stderr).
pub fn shell(script: &str, dir: &Path) -> (i32, String, String) {
    let path = format!(
        "{}:{}",
        bin_dir().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("set -e\n{script}"))
        .current_dir(dir)
        .env("PATH", path)
        .env(
            "RAYPATH",
            format!(
                ".:{}",
                testkit::workspace_root().join("libraries").display()
            ),
        )
        .stdin(Stdio::null())
        .output()
        .expect("run sh");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The example models shipped in `examples/`, as (name, path of the .asc).
pub fn example_models() -> Vec<(String, PathBuf)> {
    let root = testkit::workspace_root().join("examples");
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(&root)
        .expect("examples/")
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let asc = e.path().join(format!("{name}.asc"));
            asc.exists().then_some((name, asc))
        })
        .collect();
    v.sort();
    v
}
