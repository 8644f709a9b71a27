//! The exporter's number against the same scene through the programs:
//! `mogpunch | mogtri | mogshare | mog2rad`, `genrad --emit --scene` and
//! `radtrace --lux`. The computation is the same, so the two must agree to
//! the last bit; the sky is also compared primitive by primitive.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const PROGRAMS: [&str; 6] = [
    "mogpunch", "mogtri", "mogshare", "mog2rad", "genrad", "radtrace",
];

/// The directory of this build's binaries, with the programs built there
/// (cargo gives a test only its own package's binaries; a no-op when they
/// are fresh, and a stale one would compare against old code).
fn bin_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps/..")
        .to_path_buf();
    {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut c = Command::new(cargo);
        c.args([
            "build", "--bins", "-p", "mog", "-p", "mog2rad", "-p", "genrad", "-p", "radtrace",
        ]);
        if dir.file_name().is_some_and(|n| n == "release") {
            c.arg("--release");
        }
        let st = c.status().expect("run cargo build");
        assert!(st.success(), "building the programs failed");
    }
    for p in PROGRAMS {
        assert!(dir.join(p).exists(), "{p} not built in {}", dir.display());
    }
    dir
}

fn run(cmd: &mut Command, stdin: &[u8]) -> Vec<u8> {
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let mut input = child.stdin.take().expect("stdin");
    let data = stdin.to_vec();
    let feeder = std::thread::spawn(move || input.write_all(&data));
    let out = child.wait_with_output().expect("wait");
    feeder.join().expect("feeder").expect("write stdin");
    assert!(
        out.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn memory_and_pipeline_agree_to_the_last_bit() {
    let settings = exporter::Settings::default();
    let in_memory = exporter::centre_illuminance(&settings).expect("in memory");
    assert!(in_memory > 100.0 && in_memory < 20_000.0, "{in_memory} lux");

    let bin = bin_dir();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();

    // The same records as text, the form a CAD program would write.
    let mut w = mog::write::Writer::new(Vec::new(), "# exporter test").unwrap();
    for r in exporter::room() {
        w.write(&r).unwrap();
    }
    w.finish().unwrap();
    let mut text = w.into_inner();
    for prog in ["mogpunch", "mogtri", "mogshare", "mog2rad"] {
        text = run(Command::new(bin.join(prog)).current_dir(d), &text);
    }
    std::fs::write(d.join("room.rad"), &text).unwrap();

    let mut mw = radscene::write::Writer::new(Vec::new());
    for p in exporter::materials() {
        radscene::write::PrimitiveSink::primitive(&mut mw, &p).unwrap();
    }
    std::fs::write(d.join("materials.rad"), mw.into_inner().unwrap()).unwrap();

    // genrad's defaults are the thesis's: Perth, T = 3.4, gensky +s.
    let sky = run(
        Command::new(bin.join("genrad")).args(["3", "4", "11", "--emit", "--scene"]),
        b"",
    );
    let sky = String::from_utf8(sky).unwrap();
    let from_text = radscene::parse_str(&sky, "sky.rad").unwrap();
    let from_memory = exporter::sky(&settings.sky).unwrap();
    assert_eq!(from_text.len(), from_memory.len(), "{sky}");
    for (a, b) in from_text.iter().zip(&from_memory) {
        assert_eq!(
            (&a.modifier, &a.ptype, &a.ident, &a.sargs),
            (&b.modifier, &b.ptype, &b.ident, &b.sargs)
        );
        assert_eq!(bits(&a.rargs), bits(&b.rargs), "{} {}", a.ident, sky);
    }
    std::fs::write(d.join("sky.rad"), &sky).unwrap();

    let o = settings.render.clone();
    let (p, v) = exporter::SENSOR;
    let ray = format!("{} {} {} {} {} {}\n", p[0], p[1], p[2], v[0], v[1], v[2]);
    let out = run(
        Command::new(bin.join("radtrace"))
            .current_dir(d)
            .args([
                "-h",
                "--lux",
                "-ab",
                &o.ab.to_string(),
                "-ad",
                &o.ad.to_string(),
            ])
            .args(["materials.rad", "sky.rad", "room.rad"]),
        ray.as_bytes(),
    );
    let out = String::from_utf8(out).unwrap();
    // The value is the last line, whatever header radtrace writes.
    let last = out.lines().last().unwrap_or("");
    let through_text: f64 = last.trim().parse().unwrap_or_else(|_| panic!("'{out}'"));
    assert_eq!(
        through_text.to_bits(),
        in_memory.to_bits(),
        "pipeline {through_text} lux, in memory {in_memory} lux"
    );
}
