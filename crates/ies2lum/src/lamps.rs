//! Lamp colours from a lamp table in the layout of Radiance's `lamp.tab`,
//! as ies2rad uses it: each line a pattern (a regular expression between
//! any delimiter character, case ignored) and either `x y m` (CIE 1931
//! chromaticity and the lumen depreciation factor) or `(alias)`, a text
//! matched against the entries before it. The first entry whose pattern
//! occurs in the text wins. The colour is the XYZ of (x, y, Y = m) in
//! Radiance's RGB (its nominal primaries, equal-energy white), clipped to
//! the gamut by desaturating towards grey, so it carries the depreciation.
//! We read the user's table (found along RAYPATH, as ies2rad does); we do
//! not ship one.

use std::fmt;

/// One lamp's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lamp {
    /// CIE 1931 x.
    pub x: f64,
    /// CIE 1931 y.
    pub y: f64,
    /// Lumen depreciation factor (mean / initial lumens).
    pub depreciation: f64,
    /// Radiance RGB, luminance Y = depreciation.
    pub rgb: [f64; 3],
}

#[derive(Debug, Clone, PartialEq)]
enum Atom {
    Char(char),
    Any,
    Set(Vec<(char, char)>, bool),
    Bol,
    Eol,
    WordStart,
    WordEnd,
}

#[derive(Debug, Clone, PartialEq)]
struct Node {
    atom: Atom,
    star: bool,
}

/// A compiled pattern: literals, `.`, `[set]` and `[^set]` with ranges,
/// `*`, `^`, `$`, `\<` and `\>` word boundaries, `\c` a literal c: the
/// expressions lamp tables use. Case is ignored.
#[derive(Debug, Clone, PartialEq)]
struct Pattern(Vec<Node>);

fn lower(c: char) -> char {
    c.to_ascii_lowercase()
}

fn word(c: Option<char>) -> bool {
    c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl Pattern {
    fn compile(p: &str) -> Option<Pattern> {
        let mut nodes: Vec<Node> = Vec::new();
        let mut it = p.chars().peekable();
        while let Some(c) = it.next() {
            let atom = match c {
                '*' => {
                    let last = nodes.last_mut()?;
                    if last.star || matches!(last.atom, Atom::Bol | Atom::WordStart | Atom::WordEnd)
                    {
                        return None;
                    }
                    last.star = true;
                    continue;
                }
                '.' => Atom::Any,
                '^' if nodes.is_empty() => Atom::Bol,
                '$' if it.peek().is_none() => Atom::Eol,
                '\\' => match it.next()? {
                    '<' => Atom::WordStart,
                    '>' => Atom::WordEnd,
                    c => Atom::Char(lower(c)),
                },
                '[' => {
                    let negated = it.peek() == Some(&'^');
                    if negated {
                        it.next();
                    }
                    let mut set = Vec::new();
                    let mut first = true;
                    loop {
                        let c = it.next()?;
                        if c == ']' && !first {
                            break;
                        }
                        first = false;
                        let lo = lower(c);
                        if it.peek() == Some(&'-') {
                            let mut look = it.clone();
                            look.next();
                            match look.peek() {
                                Some(&hi) if hi != ']' => {
                                    it.next();
                                    it.next();
                                    set.push((lo, lower(hi)));
                                    continue;
                                }
                                _ => {}
                            }
                        }
                        set.push((lo, lo));
                    }
                    Atom::Set(set, negated)
                }
                c => Atom::Char(lower(c)),
            };
            nodes.push(Node { atom, star: false });
        }
        Some(Pattern(nodes))
    }

    fn one(atom: &Atom, s: &[char], i: usize) -> bool {
        match atom {
            Atom::Char(c) => s.get(i).is_some_and(|&x| lower(x) == *c),
            Atom::Any => i < s.len(),
            Atom::Set(set, neg) => s.get(i).is_some_and(|&x| {
                let x = lower(x);
                set.iter().any(|&(a, b)| a <= x && x <= b) != *neg
            }),
            _ => false,
        }
    }

    fn here(nodes: &[Node], s: &[char], i: usize) -> bool {
        let Some((n, rest)) = nodes.split_first() else {
            return true;
        };
        let prev = if i > 0 { s.get(i - 1).copied() } else { None };
        let cur = s.get(i).copied();
        match n.atom {
            Atom::Bol => return i == 0 && Self::here(rest, s, i),
            Atom::Eol => return i == s.len() && Self::here(rest, s, i),
            Atom::WordStart => return !word(prev) && word(cur) && Self::here(rest, s, i),
            Atom::WordEnd => return word(prev) && !word(cur) && Self::here(rest, s, i),
            _ => {}
        }
        if n.star {
            let mut j = i;
            while Self::one(&n.atom, s, j) {
                j += 1;
            }
            loop {
                if Self::here(rest, s, j) {
                    return true;
                }
                if j == i {
                    return false;
                }
                j -= 1;
            }
        }
        Self::one(&n.atom, s, i) && Self::here(rest, s, i + 1)
    }

    /// Whether the pattern occurs anywhere in `text`.
    fn find(&self, text: &str) -> bool {
        let s: Vec<char> = text.chars().collect();
        (0..=s.len()).any(|i| Self::here(&self.0, &s, i))
    }
}

/// A lamp table that does not read, at `file:line`.
#[derive(Debug, Clone, PartialEq)]
pub struct LampTableError {
    /// The table's name.
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for LampTableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:1: {}", self.file, self.line, self.message)
    }
}

impl std::error::Error for LampTableError {}

/// A lamp table.
#[derive(Debug, Clone, PartialEq)]
pub struct LampTable {
    entries: Vec<(Pattern, Lamp)>,
}

/// XYZ to Radiance RGB: the inverse of the matrix whose columns are the
/// primaries (0.640, 0.330), (0.290, 0.600), (0.150, 0.060), scaled so
/// that equal-energy white (1/3, 1/3) is RGB (1, 1, 1).
fn xyz_to_rgb(xyz: [f64; 3]) -> [f64; 3] {
    let prim = [(0.640, 0.330), (0.290, 0.600), (0.150, 0.060)];
    // columns: XYZ of each primary with Y = 1
    let p: Vec<[f64; 3]> = prim
        .iter()
        .map(|&(x, y)| [x / y, 1.0, (1.0 - x - y) / y])
        .collect();
    let m = [
        [p[0][0], p[1][0], p[2][0]],
        [p[0][1], p[1][1], p[2][1]],
        [p[0][2], p[1][2], p[2][2]],
    ];
    let inv = invert(m);
    // the scales that make white (1, 1, 1) in XYZ map to RGB (1, 1, 1)
    let s: Vec<f64> = (0..3).map(|i| inv[i][0] + inv[i][1] + inv[i][2]).collect();
    let mut rgb = [0.0; 3];
    for i in 0..3 {
        rgb[i] = (inv[i][0] * xyz[0] + inv[i][1] * xyz[1] + inv[i][2] * xyz[2]) / s[i];
    }
    rgb
}

fn invert(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let mut o = [[0.0; 3]; 3];
    for (i, row) in o.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let (a, b) = ((j + 1) % 3, (j + 2) % 3);
            let (c, d) = ((i + 1) % 3, (i + 2) % 3);
            *v = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
        }
    }
    o
}

/// A chromaticity and depreciation as Radiance RGB, desaturated towards
/// grey of the same brightness where a channel would be negative.
pub fn lamp_rgb(x: f64, y: f64, depreciation: f64) -> [f64; 3] {
    let yy = depreciation;
    let xx = x / y * yy;
    let zz = yy * (1.0 / y - 1.0) - xx;
    let mut rgb = xyz_to_rgb([xx, yy, zz]);
    if yy <= 0.0 {
        return [0.0; 3];
    }
    let mut vv: f64 = 1.0;
    for c in rgb {
        if c < 0.0 {
            vv = vv.min(-yy / (c - yy));
        }
    }
    if vv < 1.0 {
        for c in &mut rgb {
            *c = vv * *c + (1.0 - vv) * yy;
        }
    }
    rgb
}

impl LampTable {
    /// Reads a table; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<LampTable, LampTableError> {
        let mut entries: Vec<(Pattern, Lamp)> = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let err = |m: &str| LampTableError {
                file: file.to_string(),
                line: i as u32 + 1,
                message: m.to_string(),
            };
            let t = line.trim_start();
            let Some(delim) = t.chars().next() else {
                continue;
            };
            if delim == '#' {
                continue;
            }
            let body = &t[delim.len_utf8()..];
            let mut end = None;
            let mut prev = '\0';
            for (j, c) in body.char_indices() {
                if c == delim && prev != '\\' {
                    end = Some(j);
                    break;
                }
                prev = c;
            }
            let end = end.ok_or_else(|| err("unclosed pattern"))?;
            let pat =
                Pattern::compile(&body[..end]).ok_or_else(|| err("bad regular expression"))?;
            let spec = body[end + delim.len_utf8()..].trim();
            let lamp = if let Some(alias) = spec.strip_prefix('(') {
                let alias = alias
                    .split(')')
                    .next()
                    .ok_or_else(|| err("unclosed alias"))?;
                entries
                    .iter()
                    .find(|(p, _)| p.find(alias))
                    .map(|(_, l)| *l)
                    .ok_or_else(|| err("unmatched alias"))?
            } else {
                let v: Vec<f64> = spec
                    .split_whitespace()
                    .take(3)
                    .map(|s| s.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| err("bad lamp data: expected x y depreciation"))?;
                if v.len() != 3 || v.iter().any(|x| !x.is_finite()) || v[1] <= 0.0 {
                    return Err(err("bad lamp data: expected x y depreciation"));
                }
                Lamp {
                    x: v[0],
                    y: v[1],
                    depreciation: v[2],
                    rgb: lamp_rgb(v[0], v[1], v[2]),
                }
            };
            entries.push((pat, lamp));
        }
        Ok(LampTable { entries })
    }

    /// The first lamp whose pattern occurs in `text`.
    pub fn lookup(&self, text: &str) -> Option<Lamp> {
        self.entries
            .iter()
            .find(|(p, _)| p.find(text))
            .map(|(_, l)| *l)
    }

    /// The lamp the file's label names, as ies2rad finds it: the `[LAMP]`
    /// and `[LAMPCAT]` values in file order (every label line in 1986
    /// files), the first that matches.
    pub fn for_photometry(&self, p: &lm63::Photometry) -> Option<Lamp> {
        p.labels
            .iter()
            .filter(|l| {
                p.version == lm63::Version::Lm63_1986
                    || l.keyword == "LAMP"
                    || l.keyword == "LAMPCAT"
            })
            .find_map(|l| self.lookup(l.value.split('\n').next().unwrap_or("")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_of_lamp_tables() {
        let p = |s| Pattern::compile(s).unwrap();
        assert!(p("warm[- ]white").find("4 x Warm-White fluorescent"));
        assert!(p("white\\>.*\\<fluor").find("white 40W fluorescent"));
        assert!(!p("white\\>.*\\<fluor").find("whiteish fluor"));
        assert!(!p("\\<[EP]AR\\>").find("PAR38 flood"));
        assert!(p("\\<[EP]AR\\>").find("a PAR lamp"));
        assert!(p("\\<incand").find("INCANDESCENT"));
        assert!(!p("\\<incand").find("nonincandescent"));
        assert!(p("^ab*c$").find("abbbc") && p("^ab*c$").find("ac") && !p("^ab*c$").find("xac"));
    }

    #[test]
    fn white_is_grey_and_luminance_is_the_depreciation() {
        let w = lamp_rgb(1.0 / 3.0, 1.0 / 3.0, 0.9);
        for c in w {
            assert!((c - 0.9).abs() < 1e-12, "{w:?}");
        }
        let t = LampTable::parse(
            "# c\n/incandescent/ .453 .405 .95\n/\\<incand/ (incandescent)\n",
            "t",
        )
        .unwrap();
        let l = t.lookup("100W Incand. A19").unwrap();
        assert_eq!((l.x, l.y, l.depreciation), (0.453, 0.405, 0.95));
        assert!(l.rgb[0] > l.rgb[1] && l.rgb[1] > l.rgb[2]);
        let e = LampTable::parse("/x/ (nothing)\n", "t").unwrap_err();
        assert_eq!(e.to_string(), "t:1:1: unmatched alias");
    }
}
