//! `--plot`: the monthly tables drawn as twelve panels (January top left,
//! by rows of four), irradiance against clock hour, computed lines over
//! measured points, as the thesis's appendix A charts do, through the
//! toolchain's one plotting path (`chart`).
//!
//! A designer reads a value off any panel: the axes carry round tick
//! values and units (W/m² up, the hour of day in clock time across, with the
//! standard meridian said), every panel names its month, one legend names
//! the four series, the title says the site, turbidity and averaging rule,
//! and with measured data each panel prints the bias and RMS difference
//! that `--validate` tabulates. All panels share one irradiance scale, so
//! months compare by eye.

use crate::model::Site;
use crate::table::{self, Averaging, Row, Stats};
use chart::{Axis, Chart, Colour, Figure, LegendEntry, Marker, Series, Stroke};

pub use chart::Format;

/// Month names as the panels print them.
pub const MONTHS: [&str; 12] = [
    "January",
    "February",
    "March",
    "April",
    "May",
    "June",
    "July",
    "August",
    "September",
    "October",
    "November",
    "December",
];

/// Legend names of the four series.
pub const COMPUTED_DIRECT: &str = "computed direct";
/// Legend name.
pub const COMPUTED_DIFFUSE: &str = "computed diffuse";
/// Legend name.
pub const MEASURED_DIRECT: &str = "measured direct";
/// Legend name.
pub const MEASURED_DIFFUSE: &str = "measured diffuse";

const DIRECT: Colour = Colour::VERMILLION;
const DIFFUSE: Colour = Colour::BLUE;

/// The pixel size of the PNG (and the SVG's user units).
pub const SIZE: (u32, u32) = (1600, 1180);

/// What the title says about how the table was made.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotInfo {
    /// The site the table was computed for.
    pub site: Site,
    /// Linke turbidity.
    pub turbidity: f64,
    /// How the days of a month were averaged.
    pub averaging: Averaging,
    /// Where the measured points came from (a file name), if any.
    pub measured_name: Option<String>,
}

fn degrees(v: f64, pos: char, neg: char) -> String {
    format!(
        "{}° {}",
        chart::ticks::format_number(v.abs()),
        if v < 0.0 { neg } else { pos }
    )
}

/// The site as the title says it: `31.95° S, 115.85° E, 0.06 km` (our
/// longitudes are west positive, as Radiance's), naming Perth when it is
/// the thesis's site.
pub fn site_text(site: &Site) -> String {
    let name = if *site == Site::PERTH {
        "Perth, W.A.: "
    } else {
        ""
    };
    format!(
        "{name}{}, {}, {} km",
        degrees(site.latitude, 'N', 'S'),
        degrees(-site.longitude, 'E', 'W'),
        chart::ticks::format_number(site.height)
    )
}

/// The clock the hours are read on: standard time of the site's meridian.
pub fn clock_text(site: &Site) -> String {
    let utc = -site.meridian / 15.0;
    let offset = if utc == 0.0 {
        "UTC".to_string()
    } else {
        format!(
            "UTC{}{}",
            if utc > 0.0 { "+" } else { "-" },
            chart::ticks::format_number(utc.abs())
        )
    };
    format!(
        "hours are clock time: standard time of the {} meridian ({offset}), not solar time",
        degrees(-site.meridian, 'E', 'W')
    )
}

fn averaging_text(a: Averaging) -> &'static str {
    match a {
        Averaging::Mean => "monthly mean of every day at each clock hour (days 1..N over N)",
        Averaging::Thesis => {
            "appendix A's averaging: days 1..N summed over N+1, truncated (--thesis-average)"
        }
    }
}

fn stats_line(what: &str, s: &Stats) -> String {
    format!(
        "{what}: bias {:+.1}, RMS {:.1} W/m² (n = {})",
        s.bias, s.rms, s.n
    )
}

/// The figure: twelve panels, a shared legend, the title.
pub fn figure(computed: &[Row], measured: Option<&[Row]>, info: &PlotInfo) -> Figure {
    let all = computed.iter().chain(measured.unwrap_or_default());
    let mut y_max: f64 = 0.0;
    let (mut h_lo, mut h_hi) = (24u32, 0u32);
    for r in all {
        for v in [r.direct, r.diffuse].into_iter().flatten() {
            y_max = y_max.max(v);
            // Above 1 W/m²: the model's twilight trickle does not widen the axis.
            if v > 1.0 {
                h_lo = h_lo.min(r.hour);
                h_hi = h_hi.max(r.hour);
            }
        }
    }
    // Daylight hours only, on even hours, so the curves fill the panel.
    let (x_lo, x_hi) = if h_lo > h_hi {
        (0.0, 24.0)
    } else {
        (
            f64::from(h_lo.saturating_sub(1) / 2 * 2),
            f64::from(((h_hi + 2).div_ceil(2) * 2).min(24)),
        )
    };
    let ((_, y_hi), y_ticks) = chart::ticks::nice_range(0.0, y_max.max(1.0), 5);
    let stats = measured.map(|m| table::compare(computed, m).0);
    let series_of = |rows: &[Row], month: u32, direct: bool| -> Vec<(f64, f64)> {
        let mut pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.month == month)
            .filter_map(|r| {
                let v = if direct { r.direct } else { r.diffuse };
                v.map(|v| (f64::from(r.hour), v))
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts
    };
    let mut panels = Vec::with_capacity(12);
    for month in 1..=12u32 {
        let mut c = Chart::new(MONTHS[month as usize - 1])
            .x(Axis::new("hour of day, clock time", "h")
                .range(x_lo, x_hi)
                .ticks((0..=12).map(|k| f64::from(2 * k)).collect()))
            .y(Axis::new("irradiance", "W/m²")
                .range(0.0, y_hi)
                .ticks(y_ticks.clone()));
        c = c
            .series(Series::line(COMPUTED_DIRECT, series_of(computed, month, true)).colour(DIRECT))
            .series(
                Series::line(COMPUTED_DIFFUSE, series_of(computed, month, false)).colour(DIFFUSE),
            );
        if let Some(m) = measured {
            c = c
                .series(
                    Series::points(MEASURED_DIRECT, series_of(m, month, true))
                        .colour(DIRECT)
                        .marker(Marker::Square),
                )
                .series(
                    Series::points(MEASURED_DIFFUSE, series_of(m, month, false))
                        .colour(DIFFUSE)
                        .marker(Marker::Triangle),
                );
        }
        if let Some(st) = &stats {
            let (d, f) = &st[month as usize - 1];
            c = c
                .note(stats_line("direct", d))
                .note(stats_line("diffuse", f));
        }
        panels.push(c);
    }
    let mut legend = vec![
        LegendEntry {
            name: COMPUTED_DIRECT.into(),
            colour: DIRECT,
            stroke: Stroke::Solid,
            marker: Marker::None,
        },
        LegendEntry {
            name: COMPUTED_DIFFUSE.into(),
            colour: DIFFUSE,
            stroke: Stroke::Solid,
            marker: Marker::None,
        },
    ];
    if measured.is_some() {
        legend.push(LegendEntry {
            name: MEASURED_DIRECT.into(),
            colour: DIRECT,
            stroke: Stroke::None,
            marker: Marker::Square,
        });
        legend.push(LegendEntry {
            name: MEASURED_DIFFUSE.into(),
            colour: DIFFUSE,
            stroke: Stroke::None,
            marker: Marker::Triangle,
        });
    }
    let mut subtitle = vec![
        format!(
            "{}; Linke turbidity {}; {}",
            site_text(&info.site),
            chart::ticks::format_number(info.turbidity),
            averaging_text(info.averaging)
        ),
        clock_text(&info.site),
    ];
    if let Some(name) = &info.measured_name {
        subtitle[1].push_str(&format!(
            "; measured: {name}; bias and RMS are computed minus measured"
        ));
    }
    Figure {
        title: "Hourly direct and diffuse horizontal irradiance under clear skies, month by month"
            .into(),
        subtitle,
        panels,
        columns: 4,
        legend,
        colour_bar: None,
    }
}

/// The chart as SVG or PNG bytes.
pub fn render(
    computed: &[Row],
    measured: Option<&[Row]>,
    info: &PlotInfo,
    format: Format,
) -> Result<Vec<u8>, String> {
    figure(computed, measured, info)
        .render(format, SIZE)
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info() -> PlotInfo {
        PlotInfo {
            site: Site::PERTH,
            turbidity: 3.1,
            averaging: Averaging::Mean,
            measured_name: Some("measured.csv".into()),
        }
    }

    #[test]
    fn titles_say_site_clock_and_rule() {
        assert_eq!(
            site_text(&Site::PERTH),
            "Perth, W.A.: 31.95° S, 115.85° E, 0.06 km"
        );
        assert!(clock_text(&Site::PERTH).contains("120° E meridian (UTC+8)"));
        let f = figure(&[], None, &info());
        assert!(f.subtitle[0].contains("Linke turbidity 3.1"));
        assert!(f.subtitle[0].contains("days 1..N over N"));
        assert_eq!(f.panels.len(), 12);
        assert_eq!(
            f.legend.len(),
            2,
            "no measured entries without measured data"
        );
    }

    #[test]
    fn panels_carry_the_validation_statistics() {
        let rows = |v: f64| -> Vec<Row> {
            (6..18)
                .map(|h| Row {
                    month: 1,
                    hour: h,
                    direct: Some(v),
                    diffuse: Some(v / 2.0),
                })
                .collect()
        };
        let f = figure(&rows(500.0), Some(&rows(450.0)), &info());
        assert_eq!(
            f.panels[0].notes[0],
            "direct: bias +50.0, RMS 50.0 W/m² (n = 12)"
        );
        assert_eq!(
            f.panels[0].notes[1],
            "diffuse: bias +25.0, RMS 25.0 W/m² (n = 12)"
        );
        assert_eq!(f.legend.len(), 4);
        // Hours with light are 6..17: the axis runs 4 to 20.
        assert_eq!(f.panels[0].x.range, Some((4.0, 20.0)));
        assert_eq!(f.panels[0].y.range, Some((0.0, 500.0)));
    }

    #[test]
    fn perth_chart_svg_has_every_word_a_reader_needs() {
        let text = include_str!("../../../examples/perth/measured.csv");
        let measured = crate::table::read_csv(text, "measured.csv").unwrap();
        let computed = crate::table::monthly_table(&Site::PERTH, 3.1, None, Averaging::Mean);
        let svg = render(&computed, Some(&measured), &info(), Format::Svg).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim()))
            .collect();
        for m in MONTHS {
            assert!(texts.contains(&m), "no month '{m}'");
        }
        for want in [
            COMPUTED_DIRECT,
            COMPUTED_DIFFUSE,
            MEASURED_DIRECT,
            MEASURED_DIFFUSE,
            "irradiance (W/m²)",
            "hour of day, clock time (h)",
        ] {
            assert!(texts.contains(&want), "no '{want}' in {texts:?}");
        }
        // Every panel: W/m² ticks from 0 past the January noon peak (about
        // 1000 W/m² measured) in round steps, and the daylight hours.
        let n = |t: &str| texts.iter().filter(|x| **x == t).count();
        for t in ["0", "250", "500", "750", "1000", "1250"] {
            assert_eq!(n(t), 12, "tick '{t}'");
        }
        assert_eq!(n("12"), 12, "noon on every panel");
        assert!(texts.iter().any(|t| t.contains("Linke turbidity 3.1")));
        assert!(texts
            .iter()
            .any(|t| t.contains("Perth, W.A.: 31.95° S, 115.85° E")));
        assert!(texts.iter().any(|t| t.contains("(UTC+8), not solar time")));
        // --validate's January figures, on January's panel.
        let (months, _) = table::compare(&computed, &measured);
        let jan = stats_line("direct", &months[0].0);
        assert!(texts.contains(&jan.as_str()), "no '{jan}'");
        assert_eq!(
            texts
                .iter()
                .filter(|t| t.starts_with("diffuse: bias"))
                .count(),
            12
        );
    }

    #[test]
    fn perth_chart_png_is_drawn() {
        let computed = crate::table::monthly_table(&Site::PERTH, 3.1, None, Averaging::Mean);
        let png = render(&computed, None, &info(), Format::Png).unwrap();
        assert!(png.starts_with(b"\x89PNG"));
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), SIZE);
        // January's panel (top left quarter of the first row) holds the
        // direct curve's colour.
        let direct = img
            .enumerate_pixels()
            .filter(|(x, y, p)| *x < 400 && *y > 130 && *y < 470 && p.0 == [213, 94, 0])
            .count();
        assert!(direct > 300, "{direct} direct pixels in January");
    }
}
