//! Properties of isolux lines that hold for any grid, and a golden image
//! of a false-colour plan (tolerant pixel comparison, as chart's).

use falsecolor::{contour, grid::Grid, Scale};
use proptest::prelude::*;

fn grid_of(nx: usize, ny: usize, vals: &[f64]) -> Grid {
    Grid {
        xs: (0..nx).map(|i| i as f64 * 0.5).collect(),
        ys: (0..ny).map(|j| j as f64 * 0.75).collect(),
        values: vals.iter().map(|v| Some(*v)).collect(),
        z_range: (0.85, 0.85),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every vertex lies on a cell edge whose two sensors straddle the
    /// level, where linear interpolation along the edge gives the level;
    /// consecutive vertices lie on edges of one cell.
    #[test]
    fn vertices_interpolate_the_level(
        (nx, ny, vals) in (2usize..7, 2usize..7).prop_flat_map(|(nx, ny)| {
            (Just(nx), Just(ny), proptest::collection::vec(0.0f64..1000.0, nx * ny))
        }),
        level in 1.0f64..999.0,
    ) {
        let g = grid_of(nx, ny, &vals);
        for c in contour::contours(&g, &[level]) {
            for l in &c.lines {
                prop_assert!(l.points.len() >= 2);
                if l.closed {
                    prop_assert_eq!(l.points.first(), l.points.last());
                }
                for &(x, y) in &l.points {
                    let i = g.xs.iter().position(|a| (a - x).abs() < 1e-12);
                    let j = g.ys.iter().position(|b| (b - y).abs() < 1e-12);
                    let v = match (i, j) {
                        (Some(i), _) => {
                            let k = g.ys.partition_point(|b| *b <= y).clamp(1, ny - 1) - 1;
                            let (a, b) = (g.at(i, k).unwrap(), g.at(i, k + 1).unwrap());
                            let t = (y - g.ys[k]) / (g.ys[k + 1] - g.ys[k]);
                            prop_assert!((a - level) * (b - level) <= 0.0);
                            a + t * (b - a)
                        }
                        (None, Some(j)) => {
                            let k = g.xs.partition_point(|a| *a <= x).clamp(1, nx - 1) - 1;
                            let (a, b) = (g.at(k, j).unwrap(), g.at(k + 1, j).unwrap());
                            let t = (x - g.xs[k]) / (g.xs[k + 1] - g.xs[k]);
                            prop_assert!((a - level) * (b - level) <= 0.0);
                            a + t * (b - a)
                        }
                        (None, None) => {
                            prop_assert!(false, "vertex ({x}, {y}) is on no grid line");
                            unreachable!()
                        }
                    };
                    prop_assert!((v - level).abs() <= 1e-9 * level.max(1.0), "{v} vs {level}");
                }
                for w in l.points.windows(2) {
                    prop_assert!((w[0].0 - w[1].0).abs() <= 0.5 + 1e-12);
                    prop_assert!((w[0].1 - w[1].1).abs() <= 0.75 + 1e-12);
                }
            }
        }
    }
}

fn decode(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).unwrap().to_rgb8()
}

#[test]
fn plan_png_matches_its_golden_image() {
    let vals: Vec<f64> = (0..24)
        .map(|k| {
            let (i, j) = ((k % 6) as f64, (k / 6) as f64);
            100.0 + 90.0 * i + 40.0 * j * j
        })
        .collect();
    let g = grid_of(6, 4, &vals);
    let mut s = Scale::new(1000.0);
    s.ndivs = 4;
    let fig = falsecolor::plan_figure(&g, &s, "Golden plan", "lux");
    let png = fig.png(falsecolor::plan_size(&g, 700)).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/plan.png");
    if std::env::var("BLESS").as_deref() == Ok("1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &png).unwrap();
        panic!("blessed {}: rerun without BLESS=1", path.display());
    }
    let want = decode(&std::fs::read(&path).expect("golden plan.png; BLESS=1 makes it"));
    let got = decode(&png);
    assert_eq!(want.dimensions(), got.dimensions());
    let n = want
        .pixels()
        .zip(got.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0.iter()).any(|(a, b)| a.abs_diff(*b) > 48))
        .count();
    let limit = (want.width() * want.height()) as usize / 200;
    assert!(n <= limit, "{n} pixels differ (limit {limit})");
    // The brightest cell (x 2.5 m, y 2.25 m: 100 + 450 + 360 = 910 lux)
    // shows the palette's colour at 0.91.
    let c = Scale::new(1000.0).colour(910.0);
    assert!(got.pixels().any(|p| p.0 == [c.0, c.1, c.2]));
}
