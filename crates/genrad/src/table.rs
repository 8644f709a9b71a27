//! Hour-by-hour monthly averages of direct and diffuse horizontal irradiance
//! (the modified genrad of section 7.2.2 and appendix A), the CSV they are
//! written in, measured data in the same CSV (appendix B), and the bias and
//! RMS difference between the two month by month.
//!
//! The format is `docs/formats/genrad-table.md`: a header
//! `month,hour,direct_horizontal,diffuse_horizontal` and one row per month
//! and clock hour; an empty cell is "not measured". One format for both
//! sides means a measured file can be compared with, plotted against, or
//! diffed with a computed one.
//!
//! Appendix A's figures are reproduced exactly by summing days 1..N of the
//! month and dividing by N+1, then truncating: an off-by-one in the original
//! program. [`Averaging::Thesis`] does that for the record; the default
//! divides by N and keeps the fraction.

use crate::model::{self, Site};

/// How the days of a month are averaged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Averaging {
    /// Sum of days 1..N over N (the mean).
    Mean,
    /// Appendix A's: sum of days 1..N over N+1, truncated to an integer.
    Thesis,
}

/// One row of a table: a month, a clock hour and the two irradiances
/// (W/m²); `None` is an empty cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Month, 1 to 12.
    pub month: u32,
    /// Clock hour, 0 to 23.
    pub hour: u32,
    /// Direct horizontal irradiance, W/m².
    pub direct: Option<f64>,
    /// Diffuse horizontal irradiance, W/m².
    pub diffuse: Option<f64>,
}

/// The monthly average at one clock hour under sunshine (Eq. 20-22), as
/// the modified genrad computed it: every day of the month at that hour.
pub fn monthly_average(
    site: &Site,
    turbidity: f64,
    year: Option<i32>,
    month: u32,
    hour: f64,
    averaging: Averaging,
) -> (f64, f64) {
    let n = model::days_in_month(month, year);
    let (mut dir, mut dif) = (0.0, 0.0);
    for day in 1..=n {
        let j = model::julian_day(month, day, year);
        let r = model::evaluate(site, j, hour, false, 0.0, turbidity, true);
        dir += r.direct_horizontal;
        dif += r.diffuse_horizontal;
    }
    match averaging {
        Averaging::Mean => (dir / f64::from(n), dif / f64::from(n)),
        Averaging::Thesis => (
            (dir / f64::from(n + 1)).trunc(),
            (dif / f64::from(n + 1)).trunc(),
        ),
    }
}

/// The whole table: 12 months × clock hours 0..=23.
pub fn monthly_table(
    site: &Site,
    turbidity: f64,
    year: Option<i32>,
    averaging: Averaging,
) -> Vec<Row> {
    let mut rows = Vec::with_capacity(12 * 24);
    for month in 1..=12 {
        for hour in 0..24 {
            let (d, f) = monthly_average(site, turbidity, year, month, f64::from(hour), averaging);
            rows.push(Row {
                month,
                hour,
                direct: Some(d),
                diffuse: Some(f),
            });
        }
    }
    rows
}

/// The CSV header line.
pub const HEADER: &str = "month,hour,direct_horizontal,diffuse_horizontal";

/// Writes rows as CSV (header first); numbers read back exactly.
pub fn write_csv(rows: &[Row], out: &mut String) {
    out.push_str(HEADER);
    out.push('\n');
    let cell = |v: Option<f64>| v.map(crate::sky::num).unwrap_or_default();
    for r in rows {
        out.push_str(&format!(
            "{},{},{},{}\n",
            r.month,
            r.hour,
            cell(r.direct),
            cell(r.diffuse)
        ));
    }
}

/// A place in a file: its name and the 1-based line and column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Loc {
    /// The file's name as the caller gave it.
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// Column (byte), from 1.
    pub col: usize,
}

impl std::fmt::Display for Loc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// What is wrong with a measured CSV, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvError {
    /// Where the offending cell or line starts.
    pub loc: Loc,
    /// What was found and what was expected.
    pub message: String,
}

impl std::fmt::Display for CsvError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

impl std::error::Error for CsvError {}

/// Reads a table CSV. Lines starting with `#` and blank lines are
/// comments. Errors carry the file, line and column.
pub fn read_csv(text: &str, name: &str) -> Result<Vec<Row>, CsvError> {
    let at = |line: usize, col: usize, message: String| CsvError {
        loc: Loc {
            file: name.to_string(),
            line,
            col,
        },
        message,
    };
    let mut rows: Vec<Row> = Vec::new();
    let mut header_seen = false;
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        let t = line.trim_end_matches('\r');
        if t.trim().is_empty() || t.trim_start().starts_with('#') {
            continue;
        }
        if !header_seen {
            if t.trim() != HEADER {
                return Err(at(
                    ln,
                    1,
                    format!("expected header '{HEADER}', found '{}'", t.trim()),
                ));
            }
            header_seen = true;
            continue;
        }
        let cells: Vec<&str> = t.split(',').collect();
        if cells.len() != 4 {
            return Err(at(
                ln,
                1,
                format!("expected 4 comma-separated cells, found {}", cells.len()),
            ));
        }
        let col = |k: usize| 1 + cells[..k].iter().map(|c| c.len() + 1).sum::<usize>();
        let int = |k: usize, lo: u32, hi: u32, what: &str| -> Result<u32, CsvError> {
            let c = cells[k].trim();
            match c.parse::<u32>() {
                Ok(v) if (lo..=hi).contains(&v) => Ok(v),
                _ => Err(at(
                    ln,
                    col(k),
                    format!("expected {what} {lo} to {hi}, found '{c}'"),
                )),
            }
        };
        let val = |k: usize| -> Result<Option<f64>, CsvError> {
            let c = cells[k].trim();
            if c.is_empty() {
                return Ok(None);
            }
            match c.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => Ok(Some(v)),
                _ => Err(at(
                    ln,
                    col(k),
                    format!("expected an irradiance >= 0 in W/m2 or an empty cell, found '{c}'"),
                )),
            }
        };
        let row = Row {
            month: int(0, 1, 12, "month")?,
            hour: int(1, 0, 23, "hour")?,
            direct: val(2)?,
            diffuse: val(3)?,
        };
        if rows
            .iter()
            .any(|r| r.month == row.month && r.hour == row.hour)
        {
            return Err(at(
                ln,
                1,
                format!("month {} hour {} given twice", row.month, row.hour),
            ));
        }
        rows.push(row);
    }
    if !header_seen {
        return Err(at(
            1,
            1,
            format!("expected header '{HEADER}', found an empty file"),
        ));
    }
    Ok(rows)
}

/// Bias and RMS difference of computed minus measured, over the hours of a
/// month that have a measured value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// Hours compared.
    pub n: usize,
    /// Mean of computed minus measured, W/m².
    pub bias: f64,
    /// Root mean square of computed minus measured, W/m².
    pub rms: f64,
    /// Mean measured value over the same hours, for relative figures.
    pub mean_measured: f64,
}

fn stats(pairs: &[(f64, f64)]) -> Stats {
    let n = pairs.len();
    if n == 0 {
        return Stats {
            n,
            bias: 0.0,
            rms: 0.0,
            mean_measured: 0.0,
        };
    }
    let nf = n as f64;
    let bias = pairs.iter().map(|(c, m)| c - m).sum::<f64>() / nf;
    let rms = (pairs.iter().map(|(c, m)| (c - m) * (c - m)).sum::<f64>() / nf).sqrt();
    Stats {
        n,
        bias,
        rms,
        mean_measured: pairs.iter().map(|p| p.1).sum::<f64>() / nf,
    }
}

/// Per month (index 0 = January) and for the year: (direct, diffuse) stats.
pub fn compare(computed: &[Row], measured: &[Row]) -> (Vec<(Stats, Stats)>, (Stats, Stats)) {
    let find = |m: u32, h: u32| computed.iter().find(|r| r.month == m && r.hour == h);
    let (mut all_dir, mut all_dif) = (Vec::new(), Vec::new());
    let mut months = Vec::new();
    for month in 1..=12 {
        let (mut dir, mut dif) = (Vec::new(), Vec::new());
        for r in measured.iter().filter(|r| r.month == month) {
            let Some(c) = find(month, r.hour) else {
                continue;
            };
            if let (Some(m), Some(v)) = (r.direct, c.direct) {
                dir.push((v, m));
            }
            if let (Some(m), Some(v)) = (r.diffuse, c.diffuse) {
                dif.push((v, m));
            }
        }
        all_dir.extend_from_slice(&dir);
        all_dif.extend_from_slice(&dif);
        months.push((stats(&dir), stats(&dif)));
    }
    (months, (stats(&all_dir), stats(&all_dif)))
}

/// The comparison as a markdown table (for `--validate` and the docs).
pub fn validation_markdown(computed: &[Row], measured: &[Row]) -> String {
    const NAMES: [&str; 12] = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ];
    let (months, year) = compare(computed, measured);
    let mut s = String::from(
        "| month | direct bias | direct RMS | direct mean measured | diffuse bias | diffuse RMS | diffuse mean measured |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
    );
    let line = |name: &str, d: &Stats, f: &Stats| {
        format!(
            "| {name} | {:+.1} | {:.1} | {:.1} | {:+.1} | {:.1} | {:.1} |\n",
            d.bias, d.rms, d.mean_measured, f.bias, f.rms, f.mean_measured
        )
    };
    for (k, (d, f)) in months.iter().enumerate() {
        s.push_str(&line(NAMES[k], d, f));
    }
    s.push_str(&line("year", &year.0, &year.1));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_and_errors() {
        let rows = vec![
            Row {
                month: 1,
                hour: 6,
                direct: Some(22.0),
                diffuse: None,
            },
            Row {
                month: 12,
                hour: 19,
                direct: Some(0.1),
                diffuse: Some(19.5),
            },
        ];
        let mut s = String::new();
        write_csv(&rows, &mut s);
        assert_eq!(read_csv(&s, "t.csv").unwrap(), rows);
        let e = read_csv(
            "month,hour,direct_horizontal,diffuse_horizontal\n13,6,1,2\n",
            "m.csv",
        )
        .unwrap_err();
        assert_eq!(
            (e.loc.line, e.loc.col, e.loc.file.as_str()),
            (2, 1, "m.csv")
        );
        assert_eq!(
            e.to_string(),
            "m.csv:2:1: expected month 1 to 12, found '13'"
        );
        let e = read_csv(
            "month,hour,direct_horizontal,diffuse_horizontal\n1,6,x,2\n",
            "m.csv",
        )
        .unwrap_err();
        assert_eq!((e.loc.line, e.loc.col), (2, 5));
        assert_eq!(
            e.to_string(),
            "m.csv:2:5: expected an irradiance >= 0 in W/m2 or an empty cell, found 'x'"
        );
        assert!(read_csv("a,b\n", "m.csv")
            .unwrap_err()
            .to_string()
            .starts_with("m.csv:1:1: expected header"));
        assert!(read_csv("", "m.csv").is_err());
    }

    #[test]
    fn stats_by_hand() {
        let s = stats(&[(3.0, 1.0), (1.0, 1.0)]);
        assert_eq!((s.n, s.bias, s.rms), (2, 1.0, 2f64.sqrt()));
    }
}
