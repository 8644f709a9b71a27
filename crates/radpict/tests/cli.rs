//! The radpict program end to end: formats by extension, rpict's header,
//! views from -vf files (view files, picture headers, gltf2mog comments),
//! and located errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A grey box room lit by one light, seen from inside.
const SCENE: &str = "void plastic grey 0 0 5 .5 .5 .5 0 0
void light bright 0 0 3 50 50 50
grey polygon floor 0 0 12 0 0 0 0 4 0 4 4 0 4 0 0
grey polygon back 0 0 12 0 4 0 0 4 3 4 4 3 4 4 0
bright sphere lamp 0 0 4 2 2 2.5 0.2
grey sphere ball 0 0 4 2 3 0.5 0.5
";

fn setup() -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let s = d.path().join("box.rad");
    std::fs::write(&s, SCENE).unwrap();
    (d, s)
}

fn radpict(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_radpict"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

const VIEW: [&str; 12] = [
    "-vp", "2", "0.2", "1.2", "-vd", "0", "1", "-0.2", "-vh", "60", "-vv", "45",
];

#[test]
fn stdout_is_a_radiance_picture_with_rpict_s_header() {
    let (d, s) = setup();
    let mut a: Vec<&str> = VIEW.to_vec();
    a.extend(["-x", "40", "-y", "40", s.to_str().unwrap()]);
    let out = radpict(&a, d.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (img, h) = radimage::hdr::read(&out.stdout[..], "stdout").unwrap();
    // rpict's rule: 60 x 45 degrees in at most 40 x 40 square pixels
    let want_y = (40.0 * (22.5f64.to_radians().tan() / 30f64.to_radians().tan()) + 0.5).floor();
    assert_eq!((img.width, img.height), (40, want_y as usize));
    assert!(
        h.commands[0].starts_with("radpict -vp 2 0.2 1.2"),
        "{:?}",
        h.commands
    );
    let v = radpict::view::View::parse(h.view.as_deref().unwrap()).unwrap();
    assert_eq!((v.vh, v.vv, v.vp.y), (60.0, 45.0, 0.2));
    let p = h.primaries.unwrap();
    for (a, b) in p.iter().zip(radimage::STD_PRIMARIES) {
        assert!((a - b).abs() < 1e-4);
    }
    // the lamp (above the view) lights the floor and the ball
    let max = img.pixels.iter().map(|p| p[1]).fold(0.0f32, f32::max);
    assert!(max > 0.1, "{max}");
    let bottom = img.get(20, img.height - 2)[1];
    assert!(bottom > 0.01 && bottom < 50.0, "{bottom}");
}

#[test]
fn output_format_follows_the_extension() {
    let (d, s) = setup();
    let mut images = Vec::new();
    for name in ["a.hdr", "a.pic", "a.exr", "a.png"] {
        let mut a: Vec<&str> = VIEW.to_vec();
        a.extend(["-x", "24", "-y", "24", "-o", name, s.to_str().unwrap()]);
        let out = radpict(&a, d.path());
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let bytes = std::fs::read(d.path().join(name)).unwrap();
        images.push((name, bytes));
    }
    let (hdr, _) = radimage::hdr::read(&images[0].1[..], "a.hdr").unwrap();
    let (pic, _) = radimage::hdr::read(&images[1].1[..], "a.pic").unwrap();
    assert!(pic == hdr, ".pic is .hdr");
    let exr = radimage::openexr::decode(&images[2].1).unwrap();
    assert_eq!((exr.width, exr.height), (hdr.width, hdr.height));
    // same render: the EXR's floats round to the HDR's RGBE
    for (a, b) in exr.pixels.iter().zip(&hdr.pixels) {
        assert_eq!(radimage::hdr::to_rgbe(*a), radimage::hdr::to_rgbe(*b));
    }
    let png = image::load_from_memory(&images[3].1).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (hdr.width as u32, hdr.height as u32));
    // nothing left behind but the outputs (atomic writes via a temporary)
    let mut names: Vec<String> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["a.exr", "a.hdr", "a.pic", "a.png", "box.rad"]);
    let out = radpict(&["-o", "a.tif", s.to_str().unwrap()], d.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("'a.tif'"));
}

#[test]
fn views_come_from_view_files_pictures_and_mog_comments() {
    let (d, s) = setup();
    let sp = s.to_str().unwrap();
    // a gltf2mog camera comment, as it reaches a .rad file through mog2rad
    std::fs::write(
        d.path().join("cams.rad"),
        "# mog2rad\n# view Top -vtl -vp 2 2 2.9 -vd 0 0 -1 -vu 0 1 0 -vh 4 -vv 2\n# view Side -vtv -vp 0.1 2 1 -vd 1 0 0 -vu 0 0 1 -vv 50\n",
    )
    .unwrap();
    let out = radpict(
        &[
            "-vf",
            "cams.rad",
            "--view-name",
            "Side",
            "-x",
            "8",
            "-y",
            "8",
            sp,
        ],
        d.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (img, h) = radimage::hdr::read(&out.stdout[..], "o").unwrap();
    assert!(h.view.unwrap().starts_with("-vtv -vp 0.1 2 1 -vd 1 0 0"));
    // 45 x 50 degrees: taller than wide, so -x shrinks
    assert_eq!((img.width, img.height), (7, 8));
    // first camera by default; -x 8 -y 8 of a 4 x 2 parallel view: 8 x 4
    let out = radpict(
        &["-vf", "cams.rad", "-x", "8", "-y", "8", "-o", "top.hdr", sp],
        d.path(),
    );
    assert!(out.status.success());
    let bytes = std::fs::read(d.path().join("top.hdr")).unwrap();
    let (img, h) = radimage::hdr::read(&bytes[..], "top").unwrap();
    assert_eq!((img.width, img.height), (8, 4));
    // the picture as a view file: same view, overridden on the command line
    let out = radpict(
        &["-vf", "top.hdr", "-vh", "2", "-x", "8", "-y", "8", sp],
        d.path(),
    );
    assert!(out.status.success());
    let (img, h2) = radimage::hdr::read(&out.stdout[..], "o").unwrap();
    assert_eq!((img.width, img.height), (8, 8));
    assert_eq!(h2.view.unwrap(), h.view.unwrap().replace("-vh 4", "-vh 2"));
    // a Radiance view file (rvu's 'view' command writes such lines)
    std::fs::write(
        d.path().join("v.vf"),
        "rvu -vth -vp 2 2 0.5 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180\n",
    )
    .unwrap();
    let out = radpict(&["-vf", "v.vf", "-x", "10", "-y", "20", sp], d.path());
    let (img, h) = radimage::hdr::read(&out.stdout[..], "o").unwrap();
    assert_eq!((img.width, img.height), (10, 10));
    assert!(h.view.unwrap().starts_with("-vth"));
    // corners of a fisheye are black
    assert_eq!(img.get(0, 0), [0.0; 3]);
}

#[test]
fn view_errors_are_located() {
    let (d, s) = setup();
    let sp = s.to_str().unwrap();
    std::fs::write(d.path().join("bad.vf"), "# views\nrpict -vtv -vp 1 2 x\n").unwrap();
    let out = radpict(&["-vf", "bad.vf", sp], d.path());
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "radpict: bad.vf:2:20: expected a number after '-vp', found 'x'\n"
    );
    let out = radpict(&["-vf", "box.rad", sp], d.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("box.rad: no view found"));
    let out = radpict(&["-vd", "0", "0", "1", sp], d.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("view up parallel to view direction"));
    let out = radpict(&["-vtq", sp], d.path());
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn irradiance_pictures_hold_irradiance() {
    // a plan view of the floor with -i: the pixel under the lamp holds the
    // irradiance there, I cos / r^2 summed with the inverse square of a
    // sphere source: E = pi L (R/d)^2 for a sphere of radius R at distance d
    let (d, s) = setup();
    let out = radpict(
        &[
            "-i",
            "-vtl",
            "-vp",
            "2",
            "2",
            "2",
            "-vd",
            "0",
            "0",
            "-1",
            "-vu",
            "0",
            "1",
            "0",
            "-vh",
            "0.2",
            "-vv",
            "0.2",
            "-x",
            "5",
            "-y",
            "5",
            "-ps",
            "1",
            "-pj",
            "0",
            "-dv-",
            s.to_str().unwrap(),
        ],
        d.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (img, _) = radimage::hdr::read(&out.stdout[..], "o").unwrap();
    // the ball (radius 0.5 at y = 3) is outside this 0.2 m patch at y = 2
    let e = img.get(2, 2)[0] as f64;
    let want = std::f64::consts::PI * 50.0 * (0.2f64 / 2.5).powi(2);
    assert!((e / want - 1.0).abs() < 0.03, "{e} against {want}");
}

#[test]
fn pictures_do_not_depend_on_the_thread_count_even_with_the_cache() {
    let (d, s) = setup();
    let sp = s.to_str().unwrap();
    let mut outs = Vec::new();
    for n in ["1", "2"] {
        let mut a: Vec<&str> = VIEW.to_vec();
        a.extend([
            "-x", "20", "-y", "20", "-ab", "1", "-ad", "32", "-aa", "0.2", "-n", n, sp,
        ]);
        let out = radpict(&a, d.path());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        outs.push(radimage::hdr::read(&out.stdout[..], "o").unwrap().0);
    }
    // (the headers differ: they hold the command lines)
    assert!(outs[0] == outs[1], "-n 1 and -n 2 differ");
    // a one-pixel-wide picture is still a picture
    let out = radpict(&["-x", "1", "-y", "5", "-pa", "0", sp], d.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (img, _) = radimage::hdr::read(&out.stdout[..], "o").unwrap();
    assert_eq!((img.width, img.height), (1, 5));
}
