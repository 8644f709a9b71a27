//! radfalse and isolux as a user runs them: outputs carry the text a reader
//! needs, GeoJSON is valid and its lines lie on the true isolux circles of
//! an analytic field, bad input and bad usage exit 1 and 2.

use std::path::Path;
use std::process::Command;

fn run(prog: &str, args: &[&str], dir: &Path) -> (i32, String, String) {
    let exe = match prog {
        "radfalse" => env!("CARGO_BIN_EXE_radfalse"),
        _ => env!("CARGO_BIN_EXE_isolux"),
    };
    let o = Command::new(exe)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// E = 1000 / (1 + r²) lux around (2, 1.5) on a 0.1 m grid, 4 x 3 m.
fn radial_grid() -> String {
    let mut s = String::from("# x y z lux\n");
    for j in 0..=30 {
        for i in 0..=40 {
            let (x, y) = (f64::from(i) * 0.1, f64::from(j) * 0.1);
            let r2 = (x - 2.0).powi(2) + (y - 1.5).powi(2);
            s.push_str(&format!("{x} {y} 0.85 {}\n", 1000.0 / (1.0 + r2)));
        }
    }
    s
}

fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim().to_string()))
        .collect()
}

#[test]
fn isolux_geojson_lies_on_the_true_circles() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("g.txt"), radial_grid()).unwrap();
    let (s, _, e) = run(
        "isolux",
        &["--levels", "200,300,500", "-o", "l.geojson", "g.txt"],
        tmp.path(),
    );
    assert_eq!(s, 0, "{e}");
    let text = std::fs::read_to_string(tmp.path().join("l.geojson")).unwrap();
    let j: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(j["type"], "FeatureCollection");
    assert!(j["generator"]
        .as_str()
        .unwrap()
        .starts_with("isolux --levels"));
    let feats = j["features"].as_array().unwrap();
    // 200 lux: r = 2 m leaves the grid (open arcs); 300 and 500 are rings.
    let mut seen = std::collections::BTreeSet::new();
    for f in feats {
        assert_eq!(f["type"], "Feature");
        assert_eq!(f["geometry"]["type"], "LineString");
        let lux = f["properties"]["lux"].as_f64().unwrap();
        seen.insert(lux as i64);
        let r = (1000.0 / lux - 1.0).sqrt();
        let coords = f["geometry"]["coordinates"].as_array().unwrap();
        assert!(coords.len() >= 2);
        for c in coords {
            let (x, y) = (c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
            let d = ((x - 2.0).powi(2) + (y - 1.5).powi(2)).sqrt();
            // Tolerance: 0.5 % of the radius (linear interpolation on a 0.1 m grid).
            assert!((d - r).abs() <= 0.005 * r, "{lux} lx at r {d}, want {r}");
        }
        if lux > 400.0 {
            assert_eq!(f["properties"]["closed"], true);
            assert_eq!(coords.first(), coords.last());
        }
    }
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), vec![200, 300, 500]);
}

#[test]
fn isolux_svg_is_labelled_in_lux_over_a_plan_in_metres() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("g.txt"), radial_grid()).unwrap();
    let (s, svg, e) = run("isolux", &["g.txt"], tmp.path());
    assert_eq!(s, 0, "{e}");
    assert!(svg.starts_with("<svg"), "standard output is SVG");
    assert!(svg.contains("<desc>isolux g.txt</desc>"));
    let t = texts(&svg);
    for want in [
        "x (m)",
        "y (m)",
        "illuminance (lux)",
        "200 lx",
        "500 lx",
        "900 lx",
    ] {
        assert!(t.iter().any(|x| x == want), "no '{want}' in {t:?}");
    }
    // Round levels only: every label is a multiple of 100 lux.
    let levels: Vec<f64> = t
        .iter()
        .filter_map(|x| x.strip_suffix(" lx")?.parse().ok())
        .collect();
    assert!(levels.len() >= 8, "{levels:?}");
    for v in levels {
        assert_eq!(v % 100.0, 0.0, "{v} lx");
    }
    assert!(t.iter().any(|x| x == "sensor"), "legend");
    // Lines are vectors: polylines, no embedded bitmap.
    assert!(svg.contains("<polyline"));
    assert!(!svg.contains("<image"));
}

#[test]
fn radfalse_plan_has_a_legend_in_lux_and_cell_values() {
    let tmp = tempfile::tempdir().unwrap();
    let grid =
        "0.25 0.25 0.85 127.2\n0.75 0.25 0.85 650\n0.25 0.75 0.85 300.4\n0.75 0.75 0.85 812\n";
    std::fs::write(tmp.path().join("g.txt"), grid).unwrap();
    let (s, _, e) = run(
        "radfalse",
        &["-s", "1000", "-n", "4", "-o", "p.svg", "g.txt"],
        tmp.path(),
    );
    assert_eq!(s, 0, "{e}");
    let svg = std::fs::read_to_string(tmp.path().join("p.svg")).unwrap();
    let t = texts(&svg);
    for want in [
        "illuminance (lux)",
        "0",
        "250",
        "500",
        "750",
        "1000",
        "127",
        "650",
        "300",
        "812",
        "x (m)",
    ] {
        assert!(t.iter().any(|x| x == want), "no '{want}' in {t:?}");
    }
    let (s, _, e) = run("radfalse", &["-s", "a", "-o", "p.png", "g.txt"], tmp.path());
    assert_eq!(s, 0, "{e}");
    let img = image::open(tmp.path().join("p.png")).unwrap().to_rgb8();
    // The plot area is coloured, not white: the cells fill it.
    let (w, h) = img.dimensions();
    let p = img.get_pixel(w / 3, h / 2).0;
    assert_ne!(p, [255, 255, 255], "plot area is blank");
}

#[test]
fn radfalse_reads_irradiance_pictures() {
    let tmp = tempfile::tempdir().unwrap();
    // 4 x 2 pixels of 1 W/m² (visible): 179 lux each.
    let pixels = vec![[1.0f32, 1.0, 1.0]; 8];
    std::fs::write(
        tmp.path().join("i.hdr"),
        radcal::picture::write_hdr(4, 2, &pixels),
    )
    .unwrap();
    let (s, _, e) = run(
        "radfalse",
        &["-s", "200", "-o", "f.png", "i.hdr"],
        tmp.path(),
    );
    assert_eq!(s, 0, "{e}");
    let img = image::open(tmp.path().join("f.png")).unwrap().to_rgb8();
    let (w, h) = img.dimensions();
    // About 179 of 200 lux (RGBE keeps 1.0 as 1.0039): the palette's
    // colour near 0.9 of the scale, in the plot's middle.
    let want = falsecolor::Palette::Def.colour(179.0 * 1.00390625 / 200.0);
    let got = img.get_pixel(w / 2 - 60, h / 2).0;
    for (g, w) in got.iter().zip([want.0, want.1, want.2]) {
        assert!(g.abs_diff(w) <= 2, "{got:?} against {want:?}");
    }
    let (s, _, e) = run("radfalse", &["-o", "f.svg", "i.hdr"], tmp.path());
    assert_eq!(s, 2, "{e}");
}

#[test]
fn bad_input_and_bad_usage() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("bad.txt"), "0 0 0 1\n0 1 0 nope\n").unwrap();
    let (s, _, e) = run("isolux", &["bad.txt"], tmp.path());
    assert_eq!(s, 1);
    assert_eq!(
        e.trim(),
        "isolux: bad.txt:2:7: expected a number, found 'nope'"
    );
    let (s, _, e) = run("radfalse", &["-o", "x.png", "bad.txt"], tmp.path());
    assert_eq!(s, 1, "{e}");
    assert!(!tmp.path().join("x.png").exists(), "no output on failure");
    let (s, _, _) = run("radfalse", &["-s", "-5", "bad.txt"], tmp.path());
    assert_eq!(s, 2);
    let (s, _, _) = run("radfalse", &["-pal", "nope", "bad.txt"], tmp.path());
    assert_eq!(s, 2);
    let (s, _, _) = run("isolux", &["--step", "0", "bad.txt"], tmp.path());
    assert_eq!(s, 2);
}
