//! Light in the right units, end to end: the sky genrad writes lights an
//! unobstructed horizontal sensor with the global horizontal illuminance
//! genrad reports (`--json`, from its luminous efficacy model), by our
//! renderer and by real rtrace, for a clear, an intermediate and an
//! overcast sky from each route (gensky's CIE skies, gendaylit's Perez
//! sky).
//!
//! The sensor stands alone under the sky: nothing reflects, so one ambient
//! bounce (`-ab 1`) reaches every part of the sky dome, and `-lw 1e-9`
//! keeps every sample; 4096 hemisphere samples (`-ad`) without rtrace's
//! irradiance cache (`-aa 0`) put the sampling noise near 0.1 %. What is
//! left is the sky's own normalisation (gensky's polynomial fit, within
//! 1.1 % on these skies, gendaylit's 145-point sum, within 2.5 % of the
//! diffuse part): hence 2 %. Measured: every case within 0.7 % for both
//! renderers (gendaylit overcast, 11 697 lux by radtrace against 11 782).

use integration::program;
use std::process::Command;
use testkit::workspace_root;

/// (what, genrad arguments): the thesis's date and site, each route and sky.
const CASES: [(&str, &str); 6] = [
    ("gensky clear", "3 4 11 -t 2.75"),
    ("gensky intermediate", "3 4 11 +i -t 6"),
    ("gensky overcast", "6 4 11 -c -t -4.5"),
    ("gendaylit clear", "3 4 11 -t 2.75 -O 0"),
    // A hazy sun: Perez clearness 2.13, an intermediate sky (bin 1.95-2.8).
    ("gendaylit intermediate", "3 4 11 -t 9 -O 0"),
    ("gendaylit overcast", "6 4 11 -c -t -4.5 -O 0"),
];

fn genrad(args: &str, extra: &[&str]) -> String {
    let out = Command::new(program("genrad"))
        .args(args.split(' '))
        .args(extra)
        .output()
        .expect("run genrad");
    assert!(
        out.status.success(),
        "genrad {args}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// genrad's own figure for the case: (global horizontal, bound) in lux.
fn reported(args: &str) -> (f64, f64) {
    let v: serde_json::Value = serde_json::from_str(&genrad(args, &["--json"])).unwrap();
    let l = &v["light"];
    (
        l["global_horizontal_illuminance"].as_f64().unwrap(),
        l["extraterrestrial_horizontal_illuminance"]
            .as_f64()
            .unwrap(),
    )
}

const SENSOR: &[u8] = b"0 0 0 0 0 1\n";

fn radtrace(dir: &std::path::Path) -> f64 {
    let mut cmd = Command::new(program("radtrace"));
    cmd.args([
        "-h", "--lux", "-ab", "1", "-ad", "4096", "-lw", "1e-9", "--seed", "3", "sky.rad",
    ])
    .current_dir(dir)
    .env(
        "RAYPATH",
        format!(".:{}", workspace_root().join("libraries").display()),
    );
    let out = testkit::run_with_stdin(&mut cmd, Some(SENSOR));
    assert!(
        out.status.success(),
        "radtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).trim().parse().unwrap()
}

fn rtrace(rad: &testkit::Radiance, dir: &std::path::Path) -> f64 {
    let out = rad
        .cmd("oconv")
        .arg("sky.rad")
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "oconv: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(dir.join("sky.oct"), &out.stdout).unwrap();
    let mut cmd = rad.cmd("rtrace");
    cmd.args([
        "-h", "-I", "-ab", "1", "-ad", "4096", "-aa", "0", "-lw", "1e-9", "sky.oct",
    ])
    .current_dir(dir)
    // Our sky functions first (the ones genrad's skies are written for),
    // Radiance's own library after them for rayinit.cal.
    .env(
        "RAYPATH",
        format!(
            ".:{}:{}",
            workspace_root().join("libraries").display(),
            rad.lib.display()
        ),
    );
    let out = testkit::run_with_stdin(&mut cmd, Some(SENSOR));
    assert!(
        out.status.success(),
        "rtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    179.0 * (0.265 * v[0] + 0.670 * v[1] + 0.065 * v[2])
}

#[test]
fn a_horizontal_sensor_reads_the_global_illuminance_genrad_reports() {
    let rad = testkit::radiance();
    let mut report = Vec::new();
    for (what, args) in CASES {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("sky.rad"),
            genrad(args, &["--emit", "--scene"]),
        )
        .unwrap();
        let (global, bound) = reported(args);
        assert!(
            global > 1000.0 && global <= bound,
            "{what}: {global} lux, bound {bound}"
        );
        let ours = radtrace(dir.path());
        let mut line = format!("{what}: genrad {global:.0} lux, radtrace {ours:.0}");
        let rel = ours / global - 1.0;
        assert!(
            rel.abs() <= 0.02,
            "{what} (genrad {args}): radtrace {ours:.0} lux against genrad's {global:.0} lux ({:+.2} %)",
            100.0 * rel
        );
        if let Some(rad) = &rad {
            let theirs = rtrace(rad, dir.path());
            let rel = theirs / global - 1.0;
            line.push_str(&format!(", rtrace {theirs:.0}"));
            assert!(
                rel.abs() <= 0.02,
                "{what} (genrad {args}): rtrace {theirs:.0} lux against genrad's {global:.0} lux ({:+.2} %)",
                100.0 * rel
            );
        }
        report.push(line);
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn the_thesis_switch_reproduces_the_thesis_and_says_its_sky_is_too_bright() {
    // The thesis's gensky line, character for character, and its sky: 1.47
    // times the bound (169 klx against 114.6 klx).
    let args = "3 4 11 -a -31.95 -o -115.85 -m -120 -t 2.75";
    assert_eq!(
        genrad(args, &["--thesis"]),
        "gensky -ang 57.707 -135.591 -R 841.474 -B 101.689\n"
    );
    let sky = genrad(args, &["--thesis", "--emit"]);
    assert!(
        sky.contains("# warning: this sky is brighter than the sun outside the atmosphere"),
        "{sky}"
    );
    assert!(!genrad(args, &["--emit"]).contains("# warning"));
}
