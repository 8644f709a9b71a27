//! The thesis's pipeline (section 5.2.1) through the real binaries, on every
//! example model, checked against real Radiance: oconv must read the scene
//! without a word, and getbbox must agree with moginfo.

use integration::{example_models, program, shell};
use testkit::workspace_root;

/// Converts one model the way the main job does and returns the scene file
/// (materials + geometry) in `dir`.
fn convert(name: &str, asc: &std::path::Path, dir: &std::path::Path) -> std::path::PathBuf {
    for p in [
        "eagle2mog",
        "mogsplit",
        "mogpunch",
        "mogtri",
        "mogshare",
        "mog2rad",
        "moginfo",
    ] {
        program(p);
    }
    let materials = workspace_root().join("examples").join("materials.rad");
    let script = format!(
        r#"
eagle2mog '{asc}' > {name}.mog
for f in $(mogsplit -d parts {name}.mog); do
  case $f in
    *_polygons.mog) mogpunch $f | mogtri | mogshare | mog2rad -M '{mat}' ;;
    *) mog2rad -M '{mat}' $f ;;
  esac > ${{f%.mog}}.rad
done
cat '{mat}' parts/*.rad > scene.rad
"#,
        asc = asc.display(),
        mat = materials.display()
    );
    let (code, _out, err) = shell(&script, dir);
    assert_eq!(code, 0, "{name}: pipeline failed:\n{err}");
    dir.join("scene.rad")
}

fn moginfo_bbox(mog: &std::path::Path, dir: &std::path::Path) -> [f64; 6] {
    let (code, out, err) = shell(&format!("moginfo --json '{}'", mog.display()), dir);
    assert_eq!(code, 0, "moginfo failed: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("moginfo --json is JSON");
    let b = &v["bbox"];
    let g = |k: &str, i: usize| b[k][i].as_f64().expect("bbox number");
    [
        g("min", 0),
        g("max", 0),
        g("min", 1),
        g("max", 1),
        g("min", 2),
        g("max", 2),
    ]
}

/// The largest torus deviation any part's header reports (0 without tori).
fn largest_torus_deviation(parts: &std::path::Path) -> f64 {
    let mut dev = 0.0f64;
    for e in std::fs::read_dir(parts).unwrap().flatten() {
        if e.path().extension().is_some_and(|x| x == "rad") {
            for line in std::fs::read_to_string(e.path())
                .unwrap()
                .lines()
                .filter(|l| l.starts_with('#'))
            {
                if let Some(rest) = line.split("largest deviation ").nth(1) {
                    let v: f64 = rest
                        .split_whitespace()
                        .next()
                        .unwrap()
                        .parse()
                        .expect("deviation number");
                    dev = dev.max(v);
                }
            }
        }
    }
    dev
}

#[test]
fn every_example_model_goes_through_the_thesis_pipeline_into_real_radiance() {
    let models = example_models();
    let names: Vec<&str> = models.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["reception", "testroom", "tree"],
        "the example models"
    );
    let Some(rad) = testkit::radiance() else {
        return;
    };
    for (name, asc) in &models {
        let dir = tempfile::tempdir().unwrap();
        let scene = convert(name, asc, dir.path());

        // oconv reads it with no warnings at all.
        let out = rad.cmd("oconv").arg(&scene).output().expect("oconv");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && err.trim().is_empty(),
            "{name}: oconv said:\n{err}"
        );

        // getbbox of the Radiance scene is moginfo's bbox of the MOG model.
        // getbbox prints 6 significant digits, so agreement is to half a unit
        // of the 6th digit. Every primitive is exact except the tori, whose
        // chord cylinders and joint spheres differ from the true torus by at
        // most the deviation mog2rad reports in its header (the chords' end
        // discs tilt out by r sin(step/2), which is smaller).
        let torus_dev = largest_torus_deviation(&dir.path().join("parts"));
        let bb = rad.run("getbbox", &["-h", scene.to_str().unwrap()], None);
        let got: Vec<f64> = bb
            .split_whitespace()
            .map(|t| t.parse().expect("getbbox number"))
            .collect();
        assert_eq!(got.len(), 6, "{name}: getbbox printed {bb}");
        let want = moginfo_bbox(&dir.path().join(format!("{name}.mog")), dir.path());
        for i in 0..6 {
            let tol = 5e-6 * want[i].abs().max(1.0) + torus_dev;
            assert!(
                (got[i] - want[i]).abs() <= tol,
                "{name}: bbox component {i}: getbbox {} moginfo {} (tolerance {tol:e}; getbbox {bb})",
                got[i],
                want[i]
            );
        }
    }
}

#[test]
fn tree_splits_into_exactly_the_thesis_files() {
    program("eagle2mog");
    let dir = tempfile::tempdir().unwrap();
    let asc = workspace_root().join("examples/tree/tree.asc");
    let (code, out, err) = shell(
        &format!("eagle2mog '{}' | mogsplit", asc.display()),
        dir.path(),
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out,
        "00001_polygons.mog\n00001_reducers.mog\n00001_spheres.mog\n"
    );
    let mut files: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "00001_polygons.mog",
            "00001_reducers.mog",
            "00001_spheres.mog"
        ]
    );
}

#[test]
fn every_filter_output_is_valid_input_to_every_filter() {
    // The filters chain in any order (issue 2): feed the test room through
    // them in a scrambled order and check the end still converts and keeps
    // its area.
    program("mogcheck");
    let dir = tempfile::tempdir().unwrap();
    let asc = workspace_root().join("examples/testroom/testroom.asc");
    let script = format!(
        "eagle2mog '{}' > a.mog\n\
         mogshare a.mog | mogtri | mogpunch | mogshare --unshare | mogtri | mogshare > b.mog\n\
         moginfo --json a.mog > a.json\nmoginfo --json b.mog > b.json\n\
         mog2rad b.mog > b.rad",
        asc.display()
    );
    let (code, _, err) = shell(&script, dir.path());
    assert_eq!(code, 0, "{err}");
    let read = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(f)).unwrap()).unwrap()
    };
    let (a, b) = (read("a.json"), read("b.json"));
    let (aa, ba) = (a["area"].as_f64().unwrap(), b["area"].as_f64().unwrap());
    assert!((aa - ba).abs() <= 1e-9 * aa, "area {aa} became {ba}");
    assert_eq!(a["bbox"], b["bbox"], "bbox changed");
}

#[test]
fn badly_non_planar_obj_faces_go_through_obj2mog_and_mogtri() {
    // Issue 3: a twisted quad, a saddle hexagon and a warped star (real
    // n-gons far from planar) triangulate without an error or a NaN, and
    // mog2rad then accepts every triangle.
    program("obj2mog");
    let dir = tempfile::tempdir().unwrap();
    let obj = workspace_root().join("crates/obj2mog/tests/data/nonplanar.obj");
    let (code, out, err) = shell(
        &format!("obj2mog '{}' | mogtri | tee t.mog | mog2rad", obj.display()),
        dir.path(),
    );
    assert_eq!(code, 0, "{err}");
    let lower = out.to_lowercase();
    assert!(
        !lower.contains("nan") && !lower.contains("inf"),
        "non-finite number in:\n{out}"
    );
    let polygons = out
        .lines()
        .filter(|l| l.split_whitespace().nth(1) == Some("polygon"))
        .count();
    // n-gons give n - 2 triangles: 2 + 4 + 8.
    assert_eq!(polygons, 14, "expected every face triangulated");
    let (code, _, err) = shell("mogcheck t.mog", dir.path());
    assert_eq!(code, 0, "mogcheck on mogtri's output: {err}");
}

#[test]
fn the_readme_pipeline_runs_in_a_scratch_directory_and_converts_the_whole_tree() {
    for p in [
        "eagle2mog",
        "mogsplit",
        "mogpunch",
        "mogtri",
        "mogshare",
        "mog2rad",
        "genrad",
        "radtrace",
        "radlib",
    ] {
        program(p);
    }
    let root = workspace_root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let block = readme
        .split("## A pipeline")
        .nth(1)
        .and_then(|s| s.split("```sh\n").nth(1))
        .and_then(|s| s.split("```").next())
        .expect("README has a pipeline block");
    assert!(block.contains("/tmp/tree"), "{block}");
    let scratch = tempfile::tempdir().unwrap();
    let script = block.replace("/tmp/tree", &scratch.path().display().to_string());
    let before: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    let (code, out, err) = shell(&script, &root);
    assert_eq!(code, 0, "README pipeline failed:\n{err}");
    let after: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(
        before.len(),
        after.len(),
        "the pipeline left files in the repository root"
    );
    for part in [
        "materials.rad",
        "ground.rad",
        "trunk.rad",
        "canopy.rad",
        "sky.rad",
    ] {
        let f = scratch.path().join(part);
        assert!(f.metadata().is_ok_and(|m| m.len() > 0), "{part} missing");
    }
    // mogsplit names its files first; radtrace's two numbers end the output.
    let lux: Vec<f64> = out.lines().filter_map(|l| l.trim().parse().ok()).collect();
    // The README's figures: about 101 000 lux in the open (genrad's global
    // horizontal 100 686 lux plus the white tree's reflection) and 12 000
    // in the canopy's shadow.
    assert_eq!(lux.len(), 2, "{out}");
    assert!((lux[0] / 101_000.0 - 1.0).abs() < 0.03, "open: {}", lux[0]);
    assert!((lux[1] / 12_000.0 - 1.0).abs() < 0.15, "shadow: {}", lux[1]);
}
