//! `ies2lum --json`: the figures a designer checks against the maker's
//! data sheet, as one JSON object with its units in the key names.

use crate::convert::num;
use lm63::{Photometry, Totals};
use std::fmt::Write;

fn opt(x: Option<f64>) -> String {
    x.map_or("null".to_string(), num)
}

fn string(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// The report of one luminaire; `multiplier` is the user's `-m`, applied
/// on top of the file's own factors as the Radiance output applies it.
pub fn json(file: &str, p: &Photometry, multiplier: f64) -> String {
    let t: Totals = lm63::totals(p);
    let m = multiplier;
    let mut o = String::from("{");
    let _ = write!(o, "\"file\":{}", string(file));
    let _ = write!(o, ",\"lm63_version\":{}", p.version.year());
    let _ = write!(
        o,
        ",\"photometric_type\":\"{}\"",
        match p.photometric_type.value {
            lm63::PhotometricType::A => "A",
            lm63::PhotometricType::B => "B",
            lm63::PhotometricType::C => "C",
        }
    );
    let _ = write!(o, ",\"symmetry\":\"{}\"", p.symmetry().name());
    let _ = write!(
        o,
        ",\"opening\":{}",
        p.shape()
            .map(|s| string(s.name()))
            .unwrap_or("null".to_string())
    );
    let _ = write!(
        o,
        ",\"opening_m\":[{},{},{}]",
        num(p.width.value * p.units.value.metres()),
        num(p.length.value * p.units.value.metres()),
        num(p.height.value * p.units.value.metres())
    );
    let _ = write!(o, ",\"absolute_photometry\":{}", p.is_absolute());
    let _ = write!(o, ",\"lamps\":{}", p.lamps.value);
    let _ = write!(o, ",\"input_watts\":{}", num(p.input_watts.value));
    let _ = write!(o, ",\"candela_factor\":{}", num(p.candela_factor() * m));
    let _ = write!(o, ",\"lumens\":{}", num(t.lumens * m));
    // below and above the horizontal: type C only (A and B have no up)
    let c = p.photometric_type.value == lm63::PhotometricType::C;
    let _ = write!(
        o,
        ",\"lumens_down\":{}",
        opt(c.then_some(t.lumens_down * m))
    );
    let _ = write!(o, ",\"lumens_up\":{}", opt(c.then_some(t.lumens_up * m)));
    let _ = write!(o, ",\"rated_lumens\":{}", opt(t.rated_lumens));
    let _ = write!(o, ",\"efficiency\":{}", opt(t.efficiency.map(|e| e * m)));
    let _ = write!(
        o,
        ",\"lumens_per_watt\":{}",
        opt((p.input_watts.value > 0.0).then(|| t.lumens * m / p.input_watts.value))
    );
    let _ = write!(o, ",\"peak_candela\":{}", num(t.peak_candela * m));
    let _ = write!(
        o,
        ",\"peak_at_deg\":{{\"horizontal\":{},\"vertical\":{}}}",
        num(t.peak_at.0),
        num(t.peak_at.1)
    );
    let _ = write!(o, ",\"beam_axis\":\"{}\"", t.axis.name());
    o.push_str(",\"spreads_deg\":[");
    for (i, s) in t.spreads.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        let _ = write!(
            o,
            "{{\"plane\":\"{}\",\"beam_50\":{},\"field_10\":{}}}",
            s.plane,
            opt(s.beam),
            opt(s.field)
        );
    }
    o.push(']');
    o.push_str(",\"warnings\":[");
    for (i, w) in p.warnings.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        o.push_str(&string(&w.to_string()));
    }
    o.push_str("]}");
    o
}
