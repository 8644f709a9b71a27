//! The checking pass over OBJ text: every statement is parsed once here so
//! that a broken file fails at `file:line:col` naming the token, before tobj
//! (which reports errors without a place) builds the meshes.

use crate::{Error, Warning};
use std::collections::BTreeMap;
use std::io::BufRead;

/// What the scan learnt besides "the file is sound".
#[derive(Debug, Clone, Default)]
pub struct Scan {
    /// `mtllib` file names with the line that named them, in order.
    pub mtllibs: Vec<(String, usize)>,
    /// `usemtl` names in order of first use.
    pub usemtls: Vec<String>,
    pub warnings: Vec<Warning>,
    pub positions: usize,
    pub faces: usize,
}

/// Statements of the OBJ specification that MOG has no use for: free-form
/// geometry and display/render attributes. Skipped, counted in a warning.
const UNSUPPORTED: &[&str] = &[
    "vp",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "mg",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "usemap",
    "maplib",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "res",
];

/// The byte ranges of `line`'s whitespace-separated tokens, into `out`
/// (reused across lines: the scan allocates nothing per line). Whitespace is
/// `char::is_whitespace`; for the usual ASCII line that is exactly the bytes
/// tab, LF, VT, FF, CR and space, so the loop need not decode UTF-8.
/// Columns in messages are the token's byte offset + 1.
fn cols(line: &str, out: &mut Vec<(usize, usize)>) {
    out.clear();
    if !line.is_ascii() {
        let mut start = None;
        for (i, c) in line.char_indices() {
            if c.is_whitespace() {
                if let Some(s) = start.take() {
                    out.push((s, i));
                }
            } else if start.is_none() {
                start = Some(i);
            }
        }
        if let Some(s) = start {
            out.push((s, line.len()));
        }
        return;
    }
    let b = line.as_bytes();
    let blank = |c: u8| c == b' ' || (b'\t'..=b'\r').contains(&c);
    let mut i = 0;
    while i < b.len() {
        while i < b.len() && blank(b[i]) {
            i += 1;
        }
        if i == b.len() {
            break;
        }
        let start = i;
        while i < b.len() && !blank(b[i]) {
            i += 1;
        }
        out.push((start, i));
    }
}

/// Checks OBJ text; see the module doc.
pub fn scan(text: &str, file: &str) -> Result<Scan, Error> {
    scan_reader(text.as_bytes(), file)
}

/// [`scan`] over a reader, one line in memory at a time.
pub fn scan_reader(mut input: impl BufRead, file: &str) -> Result<Scan, Error> {
    let mut sc = Scan::default();
    let (mut nv, mut nvt, mut nvn) = (0usize, 0usize, 0usize);
    let mut skipped: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut unsupported: BTreeMap<String, usize> = BTreeMap::new();
    let mut degenerate = 0usize;
    let mut bytes = Vec::with_capacity(256);
    let mut ranges: Vec<(usize, usize)> = Vec::with_capacity(16);
    let mut lno = 0;
    loop {
        bytes.clear();
        let n = input
            .read_until(b'\n', &mut bytes)
            .map_err(|e| Error::file(file, format!("cannot read: {e}")))?;
        if n == 0 {
            break;
        }
        lno += 1;
        let Ok(raw) = std::str::from_utf8(&bytes) else {
            return Err(Error::at(
                file,
                lno,
                1,
                "not UTF-8 text; is this an OBJ file?",
            ));
        };
        let raw = raw.strip_suffix('\n').unwrap_or(raw);
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        cols(line, &mut ranges);
        let Some(&(s0, e0)) = ranges.first() else {
            continue;
        };
        let (c0, kw) = (s0 + 1, &line[s0..e0]);
        if kw.starts_with('#') {
            continue;
        }
        // The arguments: (column, text) of each token after the keyword.
        let nrest = ranges.len() - 1;
        let arg = |k: usize| -> (usize, &str) {
            let (s, e) = ranges[k + 1];
            (s + 1, &line[s..e])
        };
        let args = || (0..nrest).map(arg);
        let err = |col: usize, msg: String| Error::at(file, lno, col, msg);
        let num = |(c, t): (usize, &str)| -> Result<f64, Error> {
            match t.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(_) => Err(err(c, format!("'{t}' is not a finite number; NaN and infinite coordinates cannot be placed"))),
                Err(_) => Err(err(c, format!("expected a number, found '{t}'"))),
            }
        };
        let need = |n: usize, max: usize| -> Result<(), Error> {
            if nrest < n || nrest > max {
                let col = if nrest > max { arg(max).0 } else { c0 };
                let want = if n == max {
                    format!("{n}")
                } else {
                    format!("{n} to {max}")
                };
                return Err(err(
                    col,
                    format!("expected {want} numbers after '{kw}', found {nrest}"),
                ));
            }
            Ok(())
        };
        match kw {
            "v" => {
                // x y z, then optionally w or r g b (as tobj reads them).
                if nrest != 3 && nrest != 4 && nrest != 6 {
                    let col = if nrest > 6 { arg(6).0 } else { c0 };
                    return Err(err(col, format!("expected 3 numbers after 'v' (or 4 with w, 6 with r g b), found {nrest}")));
                }
                for t in args() {
                    num(t)?;
                }
                if nrest == 4 && num(arg(3))? == 0.0 {
                    return Err(err(arg(3).0, "vertex weight w is 0; expected a non-zero w".into()));
                }
                nv += 1;
            }
            "vt" => {
                need(2, 3)?;
                for t in args() {
                    num(t)?;
                }
                nvt += 1;
            }
            "vn" => {
                need(3, 3)?;
                for t in args() {
                    num(t)?;
                }
                nvn += 1;
            }
            "f" | "l" | "p" => {
                for (c, t) in args() {
                    // Up to three `/`-separated parts, held without a Vec;
                    // np = 4 marks "more than three".
                    let mut parts = [""; 3];
                    let mut np = 0;
                    for p in t.split('/') {
                        if np == 3 {
                            np = 4;
                            break;
                        }
                        parts[np] = p;
                        np += 1;
                    }
                    if np > 3 || parts[0].is_empty() {
                        return Err(err(c, format!("bad vertex reference '{t}'; expected v, v/vt, v//vn or v/vt/vn")));
                    }
                    for (k, p) in parts[..np].iter().enumerate() {
                        if p.is_empty() {
                            continue;
                        }
                        let (what, whats, count) = [("vertex", "vertices", nv), ("texture coordinate", "texture coordinates", nvt), ("normal", "normals", nvn)][k];
                        let idx: i64 = p.parse().map_err(|_| err(c, format!("bad {what} index '{p}' in '{t}'; expected a non-zero integer")))?;
                        let ok = if idx > 0 { (idx as usize) <= count } else { idx != 0 && idx.unsigned_abs() as usize <= count };
                        if !ok {
                            return Err(err(
                                c,
                                format!("{what} index {idx} in '{t}' is out of range: {count} {} defined before this line", if count == 1 { what } else { whats }),
                            ));
                        }
                    }
                }
                match kw {
                    "f" if nrest >= 3 => sc.faces += 1,
                    "f" => degenerate += 1,
                    "l" => *skipped.entry("line").or_default() += 1,
                    _ => *skipped.entry("point").or_default() += 1,
                }
            }
            "o" | "g" => {}
            "s" => {
                let v = if nrest > 0 { arg(0).1 } else { "off" };
                if v != "off" && v != "0" {
                    *unsupported.entry("s (smoothing groups; only explicit vn normals are kept)".into()).or_default() += 1;
                }
            }
            "mtllib" => {
                // As tobj does: the rest of the line is one file name.
                let name = line[c0 - 1 + kw.len()..].trim();
                if name.is_empty() {
                    return Err(err(c0, "'mtllib' needs a file name".into()));
                }
                sc.mtllibs.push((name.to_string(), lno));
            }
            "usemtl" => {
                let name = line[c0 - 1 + kw.len()..].trim();
                if name.is_empty() {
                    return Err(err(c0, "'usemtl' needs a material name".into()));
                }
                if !sc.usemtls.iter().any(|n| n == name) {
                    sc.usemtls.push(name.to_string());
                }
            }
            k if UNSUPPORTED.contains(&k) => *unsupported.entry(format!("'{k}'")).or_default() += 1,
            _ => return Err(err(c0, format!("unknown OBJ statement '{kw}'; expected v, vt, vn, f, g, o, usemtl, mtllib, s or a comment"))),
        }
    }
    sc.positions = nv;
    if degenerate > 0 {
        sc.warnings.push(Warning {
            kind: "degenerate-face",
            message: format!("{file}: skipped {degenerate} face(s) with fewer than 3 vertices"),
        });
    }
    if !skipped.is_empty() {
        let what: Vec<String> = skipped
            .iter()
            .map(|(k, n)| format!("{n} {k} element{}", if *n == 1 { "" } else { "s" }))
            .collect();
        sc.warnings.push(Warning {
            kind: "no-surface",
            message: format!(
                "{file}: skipped {} (l and p have no surface)",
                what.join(" and ")
            ),
        });
    }
    for (k, n) in unsupported {
        sc.warnings.push(Warning {
            kind: "unsupported",
            message: format!(
                "{file}: ignored {n} statement{} {k}",
                if n == 1 { "" } else { "s" }
            ),
        });
    }
    Ok(sc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_indices_count_back_from_the_line() {
        let ok = scan("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", "t.obj").unwrap();
        assert_eq!(ok.faces, 1);
        let e = scan("v 0 0 0\nv 1 0 0\nf -3 -2 -1\n", "t.obj").unwrap_err();
        assert_eq!(e.message, "t.obj:3:3: vertex index -3 in '-3' is out of range: 2 vertices defined before this line");
    }

    #[test]
    fn errors_name_the_token() {
        let e = scan("v 0 0 nan\n", "t.obj").unwrap_err();
        assert!(
            e.message
                .starts_with("t.obj:1:7: 'nan' is not a finite number"),
            "{}",
            e.message
        );
        let e = scan("v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1/1 2 3\n", "t.obj").unwrap_err();
        assert!(
            e.message
                .starts_with("t.obj:4:3: texture coordinate index 1"),
            "{}",
            e.message
        );
        let e = scan("vertex 1 2 3\n", "t.obj").unwrap_err();
        assert!(
            e.message
                .starts_with("t.obj:1:1: unknown OBJ statement 'vertex'"),
            "{}",
            e.message
        );
        let e = scan("v 1 2\n", "t.obj").unwrap_err();
        assert!(
            e.message
                .starts_with("t.obj:1:1: expected 3 numbers after 'v'"),
            "{}",
            e.message
        );
    }

    #[test]
    fn lossy_statements_are_counted_once() {
        let sc = scan(
            "v 0 0 0\nv 1 0 0\nl 1 2\nl 2 1\ns 1\ns off\ncstype bspline\nf 1 2\n",
            "t.obj",
        )
        .unwrap();
        let msgs: Vec<&str> = sc.warnings.iter().map(|w| w.message.as_str()).collect();
        assert_eq!(
            msgs,
            [
                "t.obj: skipped 1 face(s) with fewer than 3 vertices",
                "t.obj: skipped 2 line elements (l and p have no surface)",
                "t.obj: ignored 1 statement 'cstype'",
                "t.obj: ignored 1 statement s (smoothing groups; only explicit vn normals are kept)",
            ]
        );
    }
}
