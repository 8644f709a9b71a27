//! Round tick values and their labels.
//!
//! A reader takes a number off a chart at a tick, so ticks fall on round
//! numbers (1, 2 or 5 times a power of ten, and 2.5 where that gives a
//! better count) and are printed with exactly the decimals their step
//! needs: `0, 200, 400` and `0.25, 0.5, 0.75`, never `200.0000001`.

/// A step of 1, 2, 2.5 or 5 times a power of ten near `span / target`.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 2.5 {
        2.5
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Ticks at multiples of `step` inside `[lo, hi]` (ends included to
/// rounding), each rounded to the step's decimals so that they print
/// exactly.
pub fn ticks_with_step(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let mut out = Vec::new();
    if !(step > 0.0 && lo.is_finite() && hi.is_finite() && hi >= lo) {
        return out;
    }
    let eps = step * 1e-9;
    let first = ((lo - eps) / step).ceil() as i64;
    let last = ((hi + eps) / step).floor() as i64;
    let d = decimals(step);
    for k in first..=last.min(first + 1000) {
        out.push(round_to(k as f64 * step, d));
    }
    out
}

/// About `target` round ticks covering `[lo, hi]`.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    ticks_with_step(lo, hi, nice_step(hi - lo, target))
}

/// The range `[lo, hi]` widened to the nearest ticks outside it, and those
/// ticks: an axis that starts and ends on a labelled value.
pub fn nice_range(lo: f64, hi: f64, target: usize) -> ((f64, f64), Vec<f64>) {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else if lo == 0.0 {
        (0.0, 1.0)
    } else {
        let pad = lo.abs() * 0.1;
        (lo - pad, hi + pad)
    };
    let step = nice_step(hi - lo, target);
    let d = decimals(step);
    let a = round_to((lo / step + 1e-9).floor() * step, d);
    let b = round_to((hi / step - 1e-9).ceil() * step, d);
    ((a, b), ticks_with_step(a, b, step))
}

/// Decimal places a step needs: 0 for 200, 1 for 0.5, 2 for 0.25.
pub fn decimals(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    for d in 0..12 {
        let s = step * 10f64.powi(d as i32);
        if (s - s.round()).abs() < 1e-6 * s.max(1.0) {
            return d;
        }
    }
    12
}

fn round_to(v: f64, d: usize) -> f64 {
    let p = 10f64.powi(d as i32);
    let r = (v * p).round() / p;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// A number as a reader wants it on a tick or a legend: no trailing zeros,
/// no exponent between 0.001 and 10^7, `-0` printed as `0`.
pub fn format_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_nan() {
            "NaN".into()
        } else if v.is_infinite() {
            if v > 0.0 { "inf" } else { "-inf" }.into()
        } else {
            "0".into()
        };
    }
    let a = v.abs();
    if !(1e-3..1e7).contains(&a) {
        let s = format!("{v:e}");
        return s;
    }
    // Up to 6 significant digits, trailing zeros dropped.
    let d = (5 - a.log10().floor() as i32).clamp(0, 9) as usize;
    let s = format!("{v:.d$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Ticks of a log10 axis whose range (in log10 units) is `[lo, hi]`: the
/// decades, and 2 and 5 between them when the axis spans under three
/// decades. Returned in log10 units.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mut out = Vec::new();
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return out;
    }
    let fine = hi - lo < 3.0;
    let (a, b) = (lo.floor() as i64, hi.ceil() as i64);
    for e in a..=b.min(a + 400) {
        let mults: &[f64] = if fine { &[1.0, 2.0, 5.0] } else { &[1.0] };
        for m in mults {
            let t = e as f64 + m.log10();
            if t >= lo - 1e-9 && t <= hi + 1e-9 {
                out.push(t);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_steps() {
        assert_eq!(nice_step(1000.0, 5), 200.0);
        assert_eq!(nice_step(24.0, 8), 5.0);
        assert_eq!(nice_step(1.0, 4), 0.25);
        assert_eq!(
            nice_ticks(0.0, 1000.0, 5),
            vec![0.0, 200.0, 400.0, 600.0, 800.0, 1000.0]
        );
        assert_eq!(nice_ticks(0.0, 0.3, 3), vec![0.0, 0.1, 0.2, 0.3]);
    }

    #[test]
    fn ranges_end_on_ticks() {
        let ((a, b), t) = nice_range(3.0, 947.0, 5);
        assert_eq!((a, b), (0.0, 1000.0));
        assert_eq!(t.first(), Some(&0.0));
        assert_eq!(t.last(), Some(&1000.0));
        let ((a, b), _) = nice_range(5.0, 5.0, 5);
        assert!(a < 5.0 && b > 5.0);
    }

    #[test]
    fn numbers_print_as_read() {
        assert_eq!(format_number(200.0), "200");
        assert_eq!(format_number(0.25), "0.25");
        assert_eq!(format_number(0.1 + 0.2), "0.3");
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(12345.0), "12345");
        assert_eq!(format_number(2.5e-5), "2.5e-5");
        assert_eq!(decimals(0.25), 2);
        assert_eq!(decimals(200.0), 0);
    }

    #[test]
    fn log_decades() {
        assert_eq!(log_ticks(0.0, 4.0), vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        let t = log_ticks(1.0, 2.0);
        assert_eq!(t.len(), 4);
        assert!((t[1] - 2f64.log10() - 1.0).abs() < 1e-12);
    }
}
