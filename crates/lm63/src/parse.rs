//! The reader: label lines, the `TILT=` line, then a stream of numbers
//! that may wrap across lines and be separated by blanks or commas, as
//! every edition allows. Each token keeps its line and column.

use crate::error::{Error, ErrorKind, Loc, Warning, WarningKind};
use crate::{
    Field, Label, LampGeometry, PhotometricType, Photometry, Tilt, TiltData, Units, Version,
};

/// Largest candela table read (values); a hostile header cannot make the
/// reader allocate more than the file holds anyway, this bounds the work.
const MAX_VALUES: usize = 50_000_000;

/// Bytes to text: UTF-8 when valid, else Latin-1 (every byte is a char).
fn decode(bytes: &[u8]) -> String {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_string(),
        Err(_) => bytes.iter().map(|&b| b as char).collect(),
    }
}

/// Lines ended by CR LF, LF or a lone CR (old Macintosh files).
fn lines(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let (mut start, mut i) = (0, 0);
    while i < b.len() {
        if b[i] == b'\n' || b[i] == b'\r' {
            out.push(&text[start..i]);
            if b[i] == b'\r' && i + 1 < b.len() && b[i + 1] == b'\n' {
                i += 1;
            }
            start = i + 1;
        }
        i += 1;
    }
    if start < b.len() {
        out.push(&text[start..]);
    }
    out
}

fn col_of(line: &str, byte: usize) -> u32 {
    line[..byte].chars().count() as u32 + 1
}

struct Tok<'a> {
    text: &'a str,
    line: u32,
    col: u32,
}

/// The numbers after the `TILT=` line.
struct Tokens<'a> {
    file: &'a str,
    toks: Vec<Tok<'a>>,
    pos: usize,
    end: Loc,
}

impl<'a> Tokens<'a> {
    fn new(file: &'a str, lines: &[&'a str], first_line: usize) -> Tokens<'a> {
        let mut toks = Vec::new();
        for (i, line) in lines.iter().enumerate().skip(first_line) {
            let mut start = None;
            for (j, c) in line
                .char_indices()
                .chain(std::iter::once((line.len(), ' ')))
            {
                let sep = c.is_whitespace() || c == ',' || c == '\u{1a}';
                match (sep, start) {
                    (true, Some(s)) => {
                        toks.push(Tok {
                            text: &line[s..j],
                            line: i as u32 + 1,
                            col: col_of(line, s),
                        });
                        start = None;
                    }
                    (false, None) => start = Some(j),
                    _ => {}
                }
            }
        }
        let end = Loc {
            file: file.to_string(),
            line: lines.len().max(1) as u32,
            col: lines.last().map_or(0, |l| l.chars().count() as u32) + 1,
        };
        Tokens {
            file,
            toks,
            pos: 0,
            end,
        }
    }

    fn loc(&self, t: &Tok) -> Loc {
        Loc {
            file: self.file.to_string(),
            line: t.line,
            col: t.col,
        }
    }

    fn remaining(&self) -> usize {
        self.toks.len() - self.pos
    }

    /// Where the next token is (or the end of the file).
    fn here(&self) -> Loc {
        match self.toks.get(self.pos) {
            Some(t) => self.loc(t),
            None => self.end.clone(),
        }
    }

    fn number(&mut self, expected: &'static str) -> Result<Field<f64>, Error> {
        let Some(t) = self.toks.get(self.pos) else {
            return Err(Error {
                loc: self.end.clone(),
                kind: ErrorKind::UnexpectedEnd { expected },
            });
        };
        self.pos += 1;
        let loc = self.loc(t);
        match parse_number(t.text) {
            Some(value) => Ok(Field { value, loc }),
            None => Err(Error {
                loc,
                kind: ErrorKind::NotANumber {
                    expected,
                    found: t.text.to_string(),
                },
            }),
        }
    }

    /// A whole number; 1986 files may write it `3.0`.
    fn integer(&mut self, expected: &'static str) -> Result<Field<i64>, Error> {
        let f = self.number(expected)?;
        if f.value.fract() != 0.0 || f.value.abs() > 1e15 {
            let t = &self.toks[self.pos - 1];
            return Err(Error {
                loc: f.loc,
                kind: ErrorKind::NotAnInteger {
                    expected,
                    found: t.text.to_string(),
                },
            });
        }
        Ok(Field {
            value: f.value as i64,
            loc: f.loc,
        })
    }

    fn last_text(&self) -> String {
        self.toks[self.pos - 1].text.to_string()
    }
}

/// A finite decimal number as LM-63 writes them (`1`, `-1`, `.5`, `1.`,
/// `2.5E+03`); Rust's words `inf` and `nan` are not numbers here.
fn parse_number(s: &str) -> Option<f64> {
    let ok = s
        .bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !ok || !s.bytes().any(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn out_of_range(
    loc: Loc,
    what: &'static str,
    found: String,
    allowed: &'static str,
) -> Result<(), Error> {
    Err(Error {
        loc,
        kind: ErrorKind::OutOfRange {
            what,
            found,
            allowed,
        },
    })
}

fn version_of(first: &str) -> Result<Option<Version>, ErrorKind> {
    let t = first.trim();
    let v = match t {
        "IESNA91" | "IESNA:LM-63-1991" => Version::Lm63_1991,
        "IESNA:LM-63-1995" => Version::Lm63_1995,
        "IESNA:LM-63-2002" => Version::Lm63_2002,
        "IES:LM-63-2019" | "IESNA:LM-63-2019" => Version::Lm63_2019,
        _ if t.starts_with("IESNA:") || t.starts_with("IES:LM-63") => {
            return Err(ErrorKind::UnknownVersion(t.to_string()))
        }
        _ => return Ok(None),
    };
    Ok(Some(v))
}

/// The rest of the line after `TILT` `=`, if this is the tilt line.
fn tilt_value(line: &str) -> Option<(usize, &str)> {
    let lead = line.len() - line.trim_start().len();
    let rest = line[lead..].strip_prefix("TILT")?;
    let after = rest.trim_start();
    let v = after.strip_prefix('=')?;
    let start = line.len() - v.len();
    let trimmed = v.trim();
    let off = start + (v.len() - v.trim_start().len());
    Some((off, trimmed))
}

pub(crate) fn parse(bytes: &[u8], file: &str) -> Result<Photometry, Error> {
    let text = decode(bytes);
    let lines = lines(&text);
    let loc = |line: usize, col: u32| Loc {
        file: file.to_string(),
        line: line as u32 + 1,
        col,
    };
    let mut version = Version::Lm63_1986;
    let mut labels: Vec<Label> = Vec::new();
    let mut warnings = Vec::new();
    let mut tilt_line = None;
    let mut seen_first = false;
    for (i, raw) in lines.iter().enumerate() {
        if let Some((off, value)) = tilt_value(raw) {
            tilt_line = Some((i, off, value));
            break;
        }
        let line = raw.trim_end();
        if line.trim().is_empty() {
            continue;
        }
        let lead = line.len() - line.trim_start().len();
        let body = line.trim_start();
        if !seen_first {
            seen_first = true;
            match version_of(body) {
                Ok(Some(v)) => {
                    version = v;
                    continue;
                }
                Ok(None) => {}
                Err(kind) => {
                    return Err(Error {
                        loc: loc(i, col_of(line, lead)),
                        kind,
                    })
                }
            }
        }
        let here = loc(i, col_of(line, lead));
        if version == Version::Lm63_1986 || !body.starts_with('[') {
            if version != Version::Lm63_1986 {
                warnings.push(Warning {
                    loc: here.clone(),
                    kind: WarningKind::UnkeyedLabel,
                });
            }
            labels.push(Label {
                keyword: String::new(),
                value: body.to_string(),
                loc: here,
            });
            continue;
        }
        let Some(close) = body.find(']') else {
            return Err(Error {
                loc: here,
                kind: ErrorKind::UnclosedKeyword,
            });
        };
        let keyword = &body[1..close];
        let value = body[close + 1..].trim();
        if keyword.is_empty()
            || !keyword
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(Error {
                loc: here,
                kind: ErrorKind::BadKeyword(keyword.to_string()),
            });
        }
        if keyword.eq_ignore_ascii_case("MORE") {
            match labels.iter_mut().rev().find(|l| !l.keyword.is_empty()) {
                Some(prev) => {
                    prev.value.push('\n');
                    prev.value.push_str(value);
                }
                None => {
                    return Err(Error {
                        loc: here,
                        kind: ErrorKind::OrphanMore,
                    })
                }
            }
            continue;
        }
        labels.push(Label {
            keyword: keyword.to_ascii_uppercase(),
            value: value.to_string(),
            loc: here,
        });
    }
    let Some((tline, tcol, tvalue)) = tilt_line else {
        return Err(Error {
            loc: loc(0, 1),
            kind: ErrorKind::NoTilt,
        });
    };
    let tilt_loc = loc(tline, col_of(lines[tline], tcol));
    let required: &[&'static str] = match version {
        Version::Lm63_1986 => &[],
        Version::Lm63_1991 | Version::Lm63_1995 | Version::Lm63_2002 => &["TEST", "MANUFAC"],
        Version::Lm63_2019 => &["TEST", "TESTLAB", "ISSUEDATE", "MANUFAC"],
    };
    for k in required {
        if !labels.iter().any(|l| l.keyword == *k) {
            warnings.push(Warning {
                loc: loc(0, 1),
                kind: WarningKind::MissingKeyword(k),
            });
        }
    }
    let mut toks = Tokens::new(file, &lines, tline + 1);
    let tilt = match tvalue {
        "" => {
            return Err(Error {
                loc: tilt_loc,
                kind: ErrorKind::EmptyTilt,
            })
        }
        v if v.eq_ignore_ascii_case("NONE") => Tilt::None,
        v if v.eq_ignore_ascii_case("INCLUDE") => Tilt::Include(tilt_data(&mut toks)?),
        v => {
            if version == Version::Lm63_2019 {
                warnings.push(Warning {
                    loc: tilt_loc.clone(),
                    kind: WarningKind::TiltFileIn2019,
                });
            }
            Tilt::File {
                name: v.to_string(),
                data: None,
            }
        }
    };

    let lamps = toks.integer("the number of lamps")?;
    if lamps.value < 1 || lamps.value > u32::MAX as i64 {
        out_of_range(
            lamps.loc.clone(),
            "number of lamps",
            toks.last_text(),
            "1 or more",
        )?;
    }
    let lumens_per_lamp = toks.number("the lumens per lamp")?;
    if lumens_per_lamp.value <= 0.0 && lumens_per_lamp.value != -1.0 {
        out_of_range(
            lumens_per_lamp.loc.clone(),
            "lumens per lamp",
            toks.last_text(),
            "a positive number, or -1 for absolute photometry",
        )?;
    }
    let multiplier = toks.number("the candela multiplier")?;
    if multiplier.value <= 0.0 {
        out_of_range(
            multiplier.loc.clone(),
            "candela multiplier",
            toks.last_text(),
            "a positive number",
        )?;
    }
    let nv = toks.integer("the number of vertical angles")?;
    if nv.value < 1 || nv.value > MAX_VALUES as i64 {
        out_of_range(
            nv.loc.clone(),
            "number of vertical angles",
            toks.last_text(),
            "1 or more",
        )?;
    }
    let nh = toks.integer("the number of horizontal angles")?;
    if nh.value < 1 || nh.value > MAX_VALUES as i64 {
        out_of_range(
            nh.loc.clone(),
            "number of horizontal angles",
            toks.last_text(),
            "1 or more",
        )?;
    }
    let (nv_n, nh_n) = (nv.value as usize, nh.value as usize);
    if nv_n.saturating_mul(nh_n) > MAX_VALUES {
        out_of_range(
            nh.loc.clone(),
            "number of candela values",
            format!("{}", nv_n.saturating_mul(nh_n)),
            "at most 50000000",
        )?;
    }
    let pt = toks.integer("the photometric type")?;
    let photometric_type = Field {
        value: match pt.value {
            1 => PhotometricType::C,
            2 => PhotometricType::B,
            3 => PhotometricType::A,
            _ => {
                return Err(Error {
                    loc: pt.loc,
                    kind: ErrorKind::OutOfRange {
                        what: "photometric type",
                        found: toks.last_text(),
                        allowed: "1 (type C), 2 (type B) or 3 (type A)",
                    },
                })
            }
        },
        loc: pt.loc,
    };
    let ut = toks.integer("the units type")?;
    let units = Field {
        value: match ut.value {
            1 => Units::Feet,
            2 => Units::Metres,
            _ => {
                return Err(Error {
                    loc: ut.loc,
                    kind: ErrorKind::OutOfRange {
                        what: "units type",
                        found: toks.last_text(),
                        allowed: "1 (feet) or 2 (metres)",
                    },
                })
            }
        },
        loc: ut.loc,
    };
    let width = toks.number("the luminous opening width")?;
    let length = toks.number("the luminous opening length")?;
    let height = toks.number("the luminous opening height")?;
    let ballast_factor = toks.number("the ballast factor")?;
    if ballast_factor.value <= 0.0 {
        out_of_range(
            ballast_factor.loc.clone(),
            "ballast factor",
            toks.last_text(),
            "a positive number",
        )?;
    }
    let field12 = toks.number(match version {
        Version::Lm63_2019 => "the file generation type",
        Version::Lm63_1986 | Version::Lm63_1991 => "the ballast-lamp photometric factor",
        _ => "the future-use value (1)",
    })?;
    if version <= Version::Lm63_1991 && field12.value <= 0.0 {
        out_of_range(
            field12.loc.clone(),
            "ballast-lamp photometric factor",
            toks.last_text(),
            "a positive number",
        )?;
    }
    let input_watts = toks.number("the input watts")?;
    if input_watts.value < 0.0 {
        out_of_range(
            input_watts.loc.clone(),
            "input watts",
            toks.last_text(),
            "0 or more",
        )?;
    }
    if toks.remaining() < nv_n + nh_n + nv_n * nh_n {
        // Read on anyway: the error then names the exact missing value.
    }
    let c = photometric_type.value == PhotometricType::C;
    let (vrange, hrange): ((f64, f64, &'static str), (f64, f64, &'static str)) = if c {
        ((0.0, 180.0, "0 to 180"), (0.0, 360.0, "0 to 360"))
    } else {
        ((-90.0, 90.0, "-90 to 90"), (-90.0, 90.0, "-90 to 90"))
    };
    let vertical = angles(&mut toks, nv_n, "vertical", "a vertical angle", vrange)?;
    let horizontal = angles(&mut toks, nh_n, "horizontal", "a horizontal angle", hrange)?;
    if c && nh_n > 1 {
        let (first, last) = (horizontal[0], horizontal[nh_n - 1]);
        let named = (first == 0.0 && [90.0, 180.0, 360.0].contains(&last))
            || (first == 90.0 && last == 270.0);
        if !named {
            warnings.push(Warning {
                loc: loc(0, 1),
                kind: WarningKind::OddHorizontalRange { first, last },
            });
        }
    }
    let candela_loc = toks.here();
    let mut candela = Vec::with_capacity(nh_n.min(toks.remaining()));
    for _ in 0..nh_n {
        let mut row = Vec::with_capacity(nv_n.min(toks.remaining()));
        for _ in 0..nv_n {
            let v = toks.number("a candela value")?;
            if v.value < 0.0 {
                out_of_range(v.loc, "candela value", toks.last_text(), "0 or more")?;
            }
            row.push(v.value);
        }
        candela.push(row);
    }
    if toks.remaining() > 0 {
        let t = toks.here();
        warnings.push(Warning {
            loc: t,
            kind: WarningKind::TrailingData(toks.toks[toks.pos].text.to_string()),
        });
    }
    Ok(Photometry {
        version,
        labels,
        tilt_loc,
        tilt,
        lamps: Field {
            value: lamps.value as u32,
            loc: lamps.loc,
        },
        lumens_per_lamp,
        multiplier,
        photometric_type,
        units,
        width,
        length,
        height,
        ballast_factor,
        field12,
        input_watts,
        vertical,
        horizontal,
        candela,
        candela_loc,
        warnings,
    })
}

fn angles(
    toks: &mut Tokens,
    n: usize,
    which: &'static str,
    expected: &'static str,
    (lo, hi, allowed): (f64, f64, &'static str),
) -> Result<Vec<f64>, Error> {
    let mut out: Vec<f64> = Vec::with_capacity(n.min(toks.remaining()));
    for _ in 0..n {
        let a = toks.number(expected)?;
        if a.value < lo - 1e-9 || a.value > hi + 1e-9 {
            out_of_range(
                a.loc.clone(),
                if which == "vertical" {
                    "vertical angle"
                } else {
                    "horizontal angle"
                },
                toks.last_text(),
                allowed,
            )?;
        }
        if let Some(&prev) = out.last() {
            if a.value <= prev {
                return Err(Error {
                    loc: a.loc,
                    kind: ErrorKind::AnglesNotIncreasing {
                        which,
                        previous: prev,
                        angle: a.value,
                    },
                });
            }
        }
        out.push(a.value);
    }
    Ok(out)
}

fn tilt_data(toks: &mut Tokens) -> Result<TiltData, Error> {
    let loc = toks.here();
    let g = toks.integer("the lamp-to-luminaire geometry (1, 2 or 3)")?;
    let geometry = match g.value {
        1 => LampGeometry::Vertical,
        2 => LampGeometry::HorizontalStays,
        3 => LampGeometry::HorizontalTilts,
        _ => {
            return Err(Error {
                loc: g.loc,
                kind: ErrorKind::OutOfRange {
                    what: "lamp-to-luminaire geometry",
                    found: toks.last_text(),
                    allowed: "1, 2 or 3",
                },
            })
        }
    };
    let n = toks.integer("the number of tilt angles")?;
    if n.value < 1 || n.value > MAX_VALUES as i64 {
        out_of_range(
            n.loc,
            "number of tilt angles",
            toks.last_text(),
            "1 or more",
        )?;
    }
    let n = n.value as usize;
    let angles = self::angles(toks, n, "tilt", "a tilt angle", (0.0, 180.0, "0 to 180"))?;
    let mut factors = Vec::with_capacity(n.min(toks.remaining()));
    for _ in 0..n {
        let f = toks.number("a tilt multiplying factor")?;
        if f.value < 0.0 {
            out_of_range(
                f.loc,
                "tilt multiplying factor",
                toks.last_text(),
                "0 or more",
            )?;
        }
        factors.push(f.value);
    }
    Ok(TiltData {
        geometry,
        angles,
        factors,
        loc,
    })
}

pub(crate) fn parse_tilt_file(bytes: &[u8], file: &str) -> Result<TiltData, Error> {
    let text = decode(bytes);
    let lines = lines(&text);
    let mut toks = Tokens::new(file, &lines, 0);
    tilt_data(&mut toks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_lm63_decimals_only() {
        for (s, v) in [
            ("1", 1.0),
            ("-1", -1.0),
            (".5", 0.5),
            ("1.", 1.0),
            ("2.5E+03", 2500.0),
        ] {
            assert_eq!(parse_number(s), Some(v), "{s}");
        }
        for s in ["inf", "nan", "1e999", "", "-", "1x", "0x10"] {
            assert_eq!(parse_number(s), None, "{s}");
        }
    }

    #[test]
    fn line_ends_of_every_system() {
        assert_eq!(lines("a\r\nb\rc\nd"), vec!["a", "b", "c", "d"]);
        assert_eq!(lines("a\n\nb\n"), vec!["a", "", "b"]);
    }

    #[test]
    fn latin1_when_not_utf8() {
        assert_eq!(decode(b"caf\xe9"), "café");
        assert_eq!(decode("café".as_bytes()), "café");
    }

    #[test]
    fn tilt_line_with_blanks() {
        assert_eq!(tilt_value("TILT=NONE"), Some((5, "NONE")));
        assert_eq!(tilt_value("  TILT = INCLUDE "), Some((9, "INCLUDE")));
        assert_eq!(tilt_value("[TILT] x"), None);
    }
}
