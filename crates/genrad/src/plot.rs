//! `--plot`: the monthly tables drawn as twelve small charts (January top
//! left, by rows of four), irradiance against clock hour, computed lines
//! over measured points, as the thesis's appendix A charts do.
//!
//! Deliberately plain: axes with a tick every 3 hours and 200 W/m², no
//! text, so it needs no font. Colours: computed direct red, computed diffuse
//! blue; measured direct dark red squares, measured diffuse dark blue squares.

use crate::table::Row;
use image::{Rgb, RgbImage};

const PANEL_W: u32 = 300;
const PANEL_H: u32 = 220;
const MARGIN: u32 = 24;
const Y_MAX: f64 = 1100.0;

const DIRECT: Rgb<u8> = Rgb([220, 30, 30]);
const DIFFUSE: Rgb<u8> = Rgb([30, 60, 220]);
const DIRECT_MEASURED: Rgb<u8> = Rgb([120, 0, 0]);
const DIFFUSE_MEASURED: Rgb<u8> = Rgb([0, 0, 120]);
const AXIS: Rgb<u8> = Rgb([0, 0, 0]);
const GRID: Rgb<u8> = Rgb([225, 225, 225]);

fn line(img: &mut RgbImage, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: Rgb<u8>) {
    // Bresenham, clipped to the image.
    let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
    let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
    let (mut x, mut y, mut err) = (x0, y0, dx + dy);
    loop {
        if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
            img.put_pixel(x as u32, y as u32, c);
        }
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

fn square(img: &mut RgbImage, (x, y): (i64, i64), c: Rgb<u8>) {
    for dx in -2..=2 {
        line(img, (x + dx, y - 2), (x + dx, y + 2), c);
    }
}

/// Draws computed rows (lines) and optional measured rows (points).
pub fn draw(computed: &[Row], measured: Option<&[Row]>) -> RgbImage {
    let mut img = RgbImage::from_pixel(4 * PANEL_W, 3 * PANEL_H, Rgb([255, 255, 255]));
    for month in 1..=12u32 {
        let (px, py) = (
            ((month - 1) % 4 * PANEL_W) as i64,
            ((month - 1) / 4 * PANEL_H) as i64,
        );
        let (left, top) = (px + i64::from(MARGIN), py + i64::from(MARGIN / 2));
        let (w, h) = (
            i64::from(PANEL_W - MARGIN - 8),
            i64::from(PANEL_H - MARGIN - MARGIN / 2),
        );
        let to_xy = |hour: f64, v: f64| {
            (
                left + (hour / 24.0 * w as f64).round() as i64,
                top + h - (v.min(Y_MAX) / Y_MAX * h as f64).round() as i64,
            )
        };
        for k in 1..=5 {
            let y = to_xy(0.0, 200.0 * f64::from(k)).1;
            line(&mut img, (left, y), (left + w, y), GRID);
        }
        for hr in (0..=24).step_by(3) {
            let x = to_xy(f64::from(hr), 0.0).0;
            line(&mut img, (x, top + h), (x, top + h + 4), AXIS);
        }
        // The month number as ticks under the panel's title position.
        for k in 0..month as i64 {
            line(
                &mut img,
                (left + 4 + 4 * k, top + 2),
                (left + 4 + 4 * k, top + 8),
                AXIS,
            );
        }
        line(&mut img, (left, top), (left, top + h), AXIS);
        line(&mut img, (left, top + h), (left + w, top + h), AXIS);
        for (pick, colour) in [(0usize, DIRECT), (1, DIFFUSE)] {
            let mut pts: Vec<_> = computed
                .iter()
                .filter(|r| r.month == month)
                .filter_map(|r| if pick == 0 { r.direct } else { r.diffuse }.map(|v| (r.hour, v)))
                .collect();
            pts.sort_by_key(|p| p.0);
            for pair in pts.windows(2) {
                line(
                    &mut img,
                    to_xy(f64::from(pair[0].0), pair[0].1),
                    to_xy(f64::from(pair[1].0), pair[1].1),
                    colour,
                );
            }
        }
        if let Some(m) = measured {
            for r in m.iter().filter(|r| r.month == month) {
                if let Some(v) = r.direct {
                    square(&mut img, to_xy(f64::from(r.hour), v), DIRECT_MEASURED);
                }
                if let Some(v) = r.diffuse {
                    square(&mut img, to_xy(f64::from(r.hour), v), DIFFUSE_MEASURED);
                }
            }
        }
    }
    img
}

/// The PNG bytes of [`draw`].
pub fn png(computed: &[Row], measured: Option<&[Row]>) -> Result<Vec<u8>, String> {
    let img = draw(computed, measured);
    let mut buf = std::io::Cursor::new(Vec::new());
    img.write_to(&mut buf, image::ImageFormat::Png)
        .map_err(|e| format!("cannot encode png: {e}"))?;
    Ok(buf.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_lines_where_the_data_is() {
        let rows: Vec<Row> = (0..24)
            .map(|h| Row {
                month: 1,
                hour: h,
                direct: Some(550.0),
                diffuse: Some(0.0),
            })
            .collect();
        let img = draw(&rows, None);
        assert_eq!(img.dimensions(), (1200, 660));
        // A horizontal red line at 550 W/m² in January's panel, none in February's.
        let red_in = |x0: u32, x1: u32| {
            (x0..x1)
                .flat_map(|x| (0..PANEL_H).map(move |y| (x, y)))
                .filter(|&(x, y)| *img.get_pixel(x, y) == DIRECT)
                .count()
        };
        assert!(red_in(0, PANEL_W) > 200);
        assert_eq!(red_in(PANEL_W, 2 * PANEL_W), 0);
        assert!(png(&rows, Some(&rows)).unwrap().starts_with(b"\x89PNG"));
    }
}
