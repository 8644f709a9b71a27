//! Charts rendered to SVG must say what a reader needs (axis titles with
//! units, tick values over the data's range, legend entries); rendered to
//! PNG they must have ink in the plot area, and the PNG is pinned by a
//! golden image compared with a tolerance (a changed font hinting or
//! antialiasing may move a few edge pixels, not the picture).

use chart::{Axis, Cell, Chart, Colour, ColourBar, Figure, Format, Label, Marker, Series, Stroke};
use std::path::Path;

fn speed_chart() -> Chart {
    Chart::new("Block RMS error against CPU time")
        .x(Axis::new("CPU time", "s").log())
        .y(Axis::new("block RMS error", "%").log())
        .series(
            Series::line(
                "radpict",
                vec![(2.0, 9.0), (8.0, 4.1), (30.0, 1.9), (120.0, 0.8)],
            )
            .colour(Colour::BLUE)
            .marker(Marker::Circle),
        )
        .series(
            Series::line(
                "rpict",
                vec![(3.0, 12.0), (15.0, 5.0), (60.0, 2.6), (240.0, 1.1)],
            )
            .colour(Colour::ORANGE)
            .marker(Marker::Square),
        )
        .series(
            Series::line("2 % goal", vec![(1.0, 2.0), (1000.0, 2.0)])
                .colour(Colour::GREY)
                .stroke(Stroke::Dashed)
                .width(1),
        )
        .legend(true)
}

/// The text of every `<text>` element, in order.
fn svg_texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let Some(gt) = rest.find('>') else { break };
        let Some(end) = rest.find("</text>") else {
            break;
        };
        out.push(rest[gt + 1..end].trim().to_string());
        rest = &rest[end..];
    }
    out
}

#[test]
fn log_chart_svg_names_axes_ticks_and_series() {
    let svg = speed_chart().svg((800, 500)).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
    let texts = svg_texts(&svg);
    for want in [
        "CPU time (s)",
        "block RMS error (%)",
        "radpict",
        "rpict",
        "2 % goal",
        "Block RMS error against CPU time",
    ] {
        assert!(texts.iter().any(|t| t == want), "no '{want}' in {texts:?}");
    }
    // Decades that span the data: 2 .. 240 s and 0.8 .. 12 %.
    for t in ["1", "10", "100", "1000", "0.1"] {
        assert!(texts.iter().any(|x| x == t), "no tick '{t}' in {texts:?}");
    }
    assert!(!texts.iter().any(|x| x == "10000"), "ticks beyond the data");
}

#[test]
fn linear_ticks_are_round_and_cover_the_data() {
    let c = Chart::new("")
        .x(Axis::new("hour", "h"))
        .y(Axis::new("irradiance", "W/m²"))
        .series(Series::line("a", vec![(5.0, 3.0), (19.0, 947.0)]));
    let texts = svg_texts(&c.svg((600, 400)).unwrap());
    for t in [
        "0",
        "200",
        "400",
        "600",
        "800",
        "1000",
        "irradiance (W/m²)",
        "hour (h)",
    ] {
        assert!(texts.iter().any(|x| x == t), "no '{t}' in {texts:?}");
    }
    // No tick text printed with float noise.
    assert!(texts.iter().all(|t| !t.contains("0000")), "{texts:?}");
}

#[test]
fn bad_points_are_errors_with_their_place() {
    let c = Chart::new("p")
        .y(Axis::new("e", "%").log())
        .series(Series::line("s", vec![(1.0, 1.0), (2.0, 0.0)]));
    match c.svg((600, 400)) {
        Err(chart::Error::BadPoint { series, index, .. }) => {
            assert_eq!((series.as_str(), index), ("s", 1));
        }
        other => panic!("expected a bad point, got {other:?}"),
    }
    let c = Chart::new("p").series(Series::line("s", vec![(f64::NAN, 1.0)]));
    assert!(c.png((600, 400)).is_err());
    let c = Chart::new("p").x(Axis::new("x", "").range(2.0, 1.0));
    assert!(matches!(
        c.svg((600, 400)),
        Err(chart::Error::BadRange { axis: "x", .. })
    ));
    assert!(matches!(
        speed_chart().png((50, 50)),
        Err(chart::Error::TooSmall { .. })
    ));
}

fn decode(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).unwrap().to_rgb8()
}

#[test]
fn png_has_ink_where_the_series_are() {
    let img = decode(&speed_chart().png((800, 500)).unwrap());
    assert_eq!(img.dimensions(), (800, 500));
    // The plot area (inside the axes) holds blue and orange pixels.
    let count = |c: [u8; 3]| {
        img.enumerate_pixels()
            .filter(|(x, y, p)| *x > 80 && *x < 780 && *y > 20 && *y < 440 && p.0 == c)
            .count()
    };
    assert!(count([0, 114, 178]) > 300, "blue line");
    assert!(count([230, 159, 0]) > 300, "orange line");
    // Text is drawn: dark pixels under the x axis (tick labels, title).
    let dark = img
        .enumerate_pixels()
        .filter(|(_, y, p)| *y > 455 && p.0.iter().all(|v| *v < 100))
        .count();
    assert!(dark > 100, "axis text");
}

/// Counts pixels whose channels differ by more than `tol`.
fn differing(a: &image::RgbImage, b: &image::RgbImage, tol: u8) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| {
            p.0.iter()
                .zip(q.0.iter())
                .any(|(x, y)| x.abs_diff(*y) > tol)
        })
        .count()
}

/// Compares with a committed picture: at most 0.5 % of the pixels may
/// differ by more than 48 levels in a channel. BLESS=1 rewrites it and
/// fails, so a bless never passes unnoticed; on failure the actual image is
/// written beside the test's temporary directory for a look.
fn golden_png(name: &str, png: &[u8]) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var("BLESS").as_deref() == Ok("1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, png).unwrap();
        panic!("blessed {}: rerun without BLESS=1", path.display());
    }
    let want = decode(
        &std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e}; run with BLESS=1 to create it", path.display())),
    );
    let got = decode(png);
    assert_eq!(want.dimensions(), got.dimensions(), "{name}: size");
    let n = differing(&want, &got, 48);
    let limit = (want.width() * want.height()) as usize / 200;
    if n > limit {
        let out = std::env::temp_dir().join(format!("actual-{name}"));
        let _ = std::fs::write(&out, png);
        panic!(
            "{name}: {n} pixels differ (limit {limit}); actual written to {}",
            out.display()
        );
    }
}

#[test]
fn png_matches_its_golden_image() {
    golden_png("speed.png", &speed_chart().png((800, 500)).unwrap());
}

#[test]
fn the_tolerant_comparison_catches_a_real_change() {
    // The same chart with one series moved must fail the comparison.
    let a = decode(&speed_chart().png((800, 500)).unwrap());
    let mut c = speed_chart();
    c.series[0].points[1].1 = 8.0;
    c.series[0].colour = Colour::GREEN;
    let b = decode(&c.png((800, 500)).unwrap());
    assert!(differing(&a, &b, 48) > 2000);
    assert_eq!(differing(&a, &a, 0), 0);
}

#[test]
fn plan_with_cells_colour_bar_and_labels() {
    let mut c = Chart::new("").x(Axis::new("x", "m")).y(Axis::new("y", "m"));
    for i in 0..4 {
        for j in 0..2 {
            let v = (i * 60 + j * 20) as u8;
            c.cells.push(Cell {
                min: (f64::from(i), f64::from(j)),
                max: (f64::from(i + 1), f64::from(j + 1)),
                colour: Colour(v, 100, 255 - v),
            });
        }
    }
    c.labels.push(Label {
        at: (2.0, 1.0),
        text: "300 lx".into(),
        colour: Colour::BLACK,
    });
    c.equal_aspect = true;
    let mut f = Figure::new("A plan");
    f.panels.push(c);
    f.colour_bar = Some(ColourBar {
        title: "illuminance (lux)".into(),
        colours: vec![Colour(0, 0, 255), Colour(255, 0, 0)],
        ticks: vec![(0.0, "0".into()), (0.5, "500".into()), (1.0, "1000".into())],
    });
    let svg = f.svg((700, 400)).unwrap();
    let texts = svg_texts(&svg);
    for want in [
        "illuminance (lux)",
        "500",
        "1000",
        "300 lx",
        "x (m)",
        "y (m)",
        "A plan",
    ] {
        assert!(texts.iter().any(|t| t == want), "no '{want}' in {texts:?}");
    }
    assert_eq!(Format::from_path(Path::new("a.SVG")), Format::Svg);
    assert_eq!(Format::from_path(Path::new("a.png")), Format::Png);
    assert_eq!(Format::from_path(Path::new("a")), Format::Png);
    let img = decode(&f.png((700, 400)).unwrap());
    assert!(
        img.pixels().any(|p| p.0 == [0, 100, 255]),
        "a cell's colour"
    );
}
