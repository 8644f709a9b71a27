//! The main job's answer against Radiance's: the tree of section 5.2.1 under
//! genrad's sky, illuminance at sensors on the ground round it, from our
//! renderer on the scene files and from real oconv + rtrace on the very same
//! files. Outdoors with the sun out, the direct part dominates and both
//! renderers compute it the same way, so they must agree closely; the tree's
//! shadow and the sky's interreflection are where they differ by sampling.

use integration::{program, shell};
use testkit::workspace_root;

#[test]
fn tree_illuminance_matches_rtrace() {
    for p in ["eagle2mog", "mog2rad", "genrad", "radtrace"] {
        program(p);
    }
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let root = workspace_root();
    let mat = root.join("examples/materials.rad");
    let script = format!(
        "eagle2mog '{asc}' | mog2rad -M '{mat}' > tree.rad\n\
         cat '{mat}' tree.rad > scene.rad\n\
         genrad 3 4 11 -a -31.95 -o -115.85 -m -120 -t 2.75 --emit --scene --output sky.rad\n",
        asc = root.join("examples/tree/tree.asc").display(),
        mat = mat.display()
    );
    let (code, _, err) = shell(&script, dir.path());
    assert_eq!(code, 0, "{err}");

    // Sensors 1 cm above the ground: in the open, and in the canopy's shadow
    // (the sun is in the north-east (azimuth -135.6 from south) at 57.7 degrees: the shadow falls
    // about (-1.24, -1.26): the canopy, 2.8 m up, throws it to the south-west).
    let sensors = "3 3 0.01 0 0 1\n-3 2 0.01 0 0 1\n0 -4 0.01 0 0 1\n4 -1 0.01 0 0 1\n\
                   -1.2 -1.3 0.01 0 0 1\n-1.0 -1.5 0.01 0 0 1\n";
    let (code, ours, err) = shell(
        &format!(
            "printf '{sensors}' | radtrace -h --lux -ab 1 -ad 2048 --seed 7 scene.rad sky.rad"
        ),
        dir.path(),
    );
    assert_eq!(code, 0, "radtrace: {err}");

    let oct = dir.path().join("scene.oct");
    let out = rad
        .cmd("oconv")
        .args(["scene.rad", "sky.rad"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "oconv: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(&oct, &out.stdout).unwrap();
    let mut cmd = rad.cmd("rtrace");
    // The octree names its scene files; rtrace reads them again from here.
    cmd.current_dir(dir.path());
    cmd.args([
        "-h",
        "-I",
        "-ab",
        "1",
        "-ad",
        "4096",
        "-aa",
        "0",
        "-lw",
        "1e-4",
        oct.to_str().unwrap(),
    ]);
    // Our sky functions first, so rtrace renders the very sky radtrace does;
    // Radiance's own lib after them for rayinit.cal.
    cmd.env(
        "RAYPATH",
        format!(
            ".:{}:{}",
            root.join("libraries").display(),
            rad.lib.display()
        ),
    );
    let rt = testkit::run_with_stdin(&mut cmd, Some(sensors.as_bytes()));
    assert!(
        rt.status.success(),
        "rtrace: {}",
        String::from_utf8_lossy(&rt.stderr)
    );
    let theirs: Vec<f64> = String::from_utf8_lossy(&rt.stdout)
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            179.0 * (0.265 * v[0] + 0.670 * v[1] + 0.065 * v[2])
        })
        .collect();
    let ours: Vec<f64> = ours
        .lines()
        .map(|l| l.trim().parse().expect("lux number"))
        .collect();
    assert_eq!(ours.len(), 6);
    assert_eq!(theirs.len(), 6);
    for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        // 2 %: the sky's interreflected part (a few percent of the total in
        // the open, most of it in the shadow) is sampled by both.
        let rel = (a - b).abs() / b;
        assert!(
            rel <= 0.02,
            "sensor {i}: radtrace {a:.1} lux, rtrace {b:.1} lux ({:.2} %)",
            rel * 100.0
        );
    }
    // The shadow points really are in shadow (less than a third of the open value).
    assert!(
        theirs[4] < theirs[0] / 3.0 && theirs[5] < theirs[0] / 3.0,
        "sensors not shadowed: {theirs:?}"
    );
}

#[test]
fn genrad_skies_render_with_no_raypath_set() {
    // The README's pipeline on a machine without Radiance: no RAYPATH, yet
    // the perezlum.cal that genrad's Perez sky names is found in the
    // toolchain's own libraries/.
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let sky = Command::new(program("genrad"))
        .args(["3", "4", "11", "-t", "2.75", "-O", "0", "--emit", "--scene"])
        .output()
        .unwrap();
    assert!(
        sky.status.success(),
        "{}",
        String::from_utf8_lossy(&sky.stderr)
    );
    std::fs::write(dir.path().join("sky.rad"), &sky.stdout).unwrap();
    let mut rt = Command::new(program("radtrace"));
    rt.args(["-h", "--lux", "-ab", "1", "-ad", "256", "sky.rad"])
        .current_dir(dir.path())
        .env_remove("RAYPATH")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let out = testkit::run_with_stdin(&mut rt, Some(b"0 0 0 0 0 1\n"));
    assert!(
        out.status.success(),
        "radtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lux: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    // Perth, 4 March 11:00, turbidity 2.75: 995 W/m2 direct normal at 57.7
    // degrees and 102 W/m2 diffuse, through Perez's luminous efficacy,
    // about 100 klx on the ground (the unobstructed horizontal).
    assert!((90_000.0..115_000.0).contains(&lux), "{lux} lux");
}
