//! radtrace as a program: bad input gives a located message and exit 1,
//! never a panic; good input gives one line per ray. Each case is a folder
//! under tests/golden/ holding the scene, the rays and the expected
//! stdout/stderr/status (BLESS=1 rewrites them, and still fails).

use std::path::{Path, PathBuf};
use std::process::Command;

fn golden_dir(case: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(case)
}

/// Runs radtrace in the case folder with `args` (scene files are relative
/// to it) and compares stdout, stderr and the exit status.
fn case(name: &str, scene: &str, rays: &str, args: &[&str]) {
    let dir = golden_dir(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.rad"), scene).unwrap();
    let out = testkit::run_with_stdin(
        Command::new(env!("CARGO_BIN_EXE_radtrace"))
            .args(args)
            .arg("scene.rad")
            .current_dir(&dir)
            .env("RAYPATH", "."),
        Some(rays.as_bytes()),
    );
    let status = format!("{}\n", out.status.code().unwrap_or(-1));
    testkit::golden(dir.join("stdout"), &String::from_utf8_lossy(&out.stdout));
    testkit::golden(dir.join("stderr"), &String::from_utf8_lossy(&out.stderr));
    testkit::golden(dir.join("status"), &status);
}

const SKY: &str = "void glow g 0 0 4 10 10 10 0\ng source sky 0 0 4 0 0 1 180\n";

#[test]
fn irradiance_under_a_uniform_sky() {
    case(
        "uniform_sky",
        SKY,
        "0 0 0 0 0 1\n0 0 0 1 0 0\n0 0 0 0 0 0\n",
        &["-I", "-ab", "1", "-ad", "64"],
    );
}

#[test]
fn lux_output() {
    case(
        "lux",
        SKY,
        "0 0 0 0 0 1\n",
        &["--lux", "-ab", "1", "-ad", "16"],
    );
}

#[test]
fn undefined_modifier() {
    case(
        "undefined_modifier",
        "void plastic p 0 0 5 .5 .5 .5 0 0\n\nq sphere s 0 0 4 0 0 0 1\n",
        "",
        &["-I"],
    );
}

#[test]
fn wrong_argument_count() {
    case(
        "wrong_count",
        "void plastic p 0 0 4 .5 .5 .5 0\np sphere s 0 0 4 0 0 0 1\n",
        "",
        &["-I"],
    );
}

#[test]
fn not_a_number() {
    case(
        "not_a_number",
        "void plastic p 0 0 5 .5 .5 x 0 0\n",
        "",
        &["-I"],
    );
}

#[test]
fn unsupported_material_names_type_file_and_line() {
    case(
        "unsupported_material",
        "void BSDF b 0 0 0\nvoid plasfunc p 1 x 0 0\np polygon f 0 0 9 0 0 0 1 0 0 0 1 0\n",
        "",
        &["-I"],
    );
}

#[test]
fn degenerate_polygon_is_a_counted_warning() {
    let scene =
        format!("{SKY}void plastic p 0 0 5 .5 .5 .5 0 0\np polygon line 0 0 9 0 0 1 1 0 1 2 0 1\n");
    case(
        "degenerate_polygon",
        &scene,
        "0 0 0 0 0 1\n",
        &["-I", "-ab", "1", "-ad", "4"],
    );
}

#[test]
fn degenerate_polygon_with_strict_is_an_error() {
    let scene =
        format!("{SKY}void plastic p 0 0 5 .5 .5 .5 0 0\np polygon line 0 0 9 0 0 1 1 0 1 2 0 1\n");
    case(
        "degenerate_polygon_strict",
        &scene,
        "0 0 0 0 0 1\n",
        &["-I", "--strict"],
    );
}

#[test]
fn bad_ray_line() {
    case("bad_ray", SKY, "0 0 0 0 0 1\n1 2 three 0 0 1\n", &["-I"]);
}

#[test]
fn missing_function_file_is_located() {
    case("missing_cal", "void brightfunc f 2 fn nosuch.cal 0 0\nf glow g 0 0 4 1 1 1 0\ng source sky 0 0 4 0 0 1 180\n", "", &["-I"]);
}

#[test]
fn missing_picture_is_located() {
    case(
        "missing_picture",
        "void colorpict pic 7 red green blue nosuch.hdr picture.cal pic_u pic_v 0 0\npic plastic p 0 0 5 1 1 1 0 0\np sphere s 0 0 4 0 0 0 1\n",
        "",
        &["-I"],
    );
}

#[test]
fn failing_command_is_located() {
    case("failing_command", "!no-such-generator 3\n", "", &["-I"]);
}

#[test]
fn help_ends_with_examples() {
    let out = Command::new(env!("CARGO_BIN_EXE_radtrace"))
        .arg("--help")
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.trim_end().contains("EXAMPLES:") && text.trim_end().ends_with("site.rad sky.rad"),
        "{text}"
    );
}

#[test]
fn bad_usage_exits_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_radtrace"))
        .args(["-ab", "many", "x.rad"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

fn case_with_cal(name: &str, cal: &str, rays: &str) {
    let dir = golden_dir(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("f.cal"), cal).unwrap();
    case(
        name,
        "void brightfunc f 2 b f.cal 0 0\nf glow g 0 0 4 1 1 1 0\ng source sky 0 0 4 0 0 1 180\n",
        rays,
        &["-I", "-ab", "1", "-ad", "4"],
    );
}

#[test]
fn unknown_function_in_a_cal_file_is_located() {
    case_with_cal("unknown_function", "b = nosuch(Dz);\n", "0 0 0 0 0 1\n");
}

#[test]
fn division_by_zero_in_a_function_is_a_counted_warning() {
    case_with_cal("division_by_zero", "b = 1 / (Dz - Dz);\n", "0 0 0 0 0 1\n");
}
