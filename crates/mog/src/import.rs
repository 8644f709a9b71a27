//! What every importer shares (eagle2mog, obj2mog, gltf2mog), so that no
//! importer depends on another: the material map (source material names, OBJ
//! `usemtl` or glTF material names, to material codes, by a `--map` file,
//! `docs/formats/material-map.md`), the pass-through of unmapped names as
//! identifiers Radiance accepts, the counted [`Warning`], the [`Report`] an
//! import ends with and the record [`Sink`] it writes into.
//!
//! Every importer has the same shape: bytes or a reader in, located records
//! into a sink, a [`Report`] (warnings, material names) or a located error out:
//!
//! ```
//! use mog::import::{MaterialMap, Resolver, Sink};
//! use mog::{Located, Loc, Record};
//!
//! let map = MaterialMap::parse("\"Brushed Metal\" 00010\n* 00001\n", "m.map")?;
//! let mut r = Resolver::new(map);
//! assert_eq!(r.code("Brushed Metal"), "00010");
//! assert_eq!(r.code("oak"), "00001");
//!
//! // A Vec of located records is a sink, as is any FnMut(Located).
//! let mut recs: Vec<Located> = Vec::new();
//! recs.record(Located { loc: Loc::new("a.obj", 3, 1), record: Record::Material("00010".into()) })?;
//! assert_eq!(recs[0].loc.to_string(), "a.obj:3:1");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::text::VertexText;
use crate::{Face, Loc, Located, Record};
use std::collections::BTreeMap;
use std::fmt;
use std::io;
use std::sync::Arc;

/// A lossy-but-legal event of an import, already counted where it repeats
/// (`skipped 12 line elements`); `kind` is a short stable key the binaries
/// use to collapse repeats and that `--strict` turns into an error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Stable key: `no-surface`, `zero-area`, `unsupported`, ...
    pub kind: &'static str,
    /// The full message, `file[:line:col]: text`.
    pub message: String,
}

/// What an import tells besides its records.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Counted warnings, in the order met.
    pub warnings: Vec<Warning>,
    /// Every source material name with the code it got (for `--list-materials`).
    pub materials: Resolver,
}

/// Where an importer puts its records, one at a time, so a streaming
/// importer needs no vector of the whole model. An error (the output went
/// away) stops the import, which returns it.
pub trait Sink {
    /// Takes one record.
    fn record(&mut self, rec: Located) -> io::Result<()>;

    /// Takes one record the importer keeps (it reuses the slot for the
    /// next face). A sink that only writes the record overrides this to
    /// spare the copy; the default hands [`Sink::record`] a clone.
    fn record_ref(&mut self, rec: &Located) -> io::Result<()> {
        self.record(rec.clone())
    }

    /// Takes a `vertices` record with the text of its positions (see
    /// [`crate::text`]). A sink that writes text copies it rather than
    /// printing the numbers again; the default ignores the text.
    fn vertices_text(&mut self, rec: &Located, text: &VertexText) -> io::Result<()> {
        let _ = text;
        self.record_ref(rec)
    }

    /// Takes a run of faces of the current vertex table: face k has
    /// `arities[k]` indices, one after another in `indices`, and was read
    /// at `lines[k]` (line, column) of `file`. A text sink writes them in
    /// one go; the default hands each to [`Sink::record_ref`].
    fn faces(
        &mut self,
        file: &Arc<str>,
        indices: &[u32],
        arities: &[u32],
        lines: &[(u32, u32)],
    ) -> io::Result<()> {
        // One face record, refilled for every face: no allocation per face.
        let mut slot = Located {
            loc: Loc::new(file.clone(), 0, 0),
            record: Record::Face(Face {
                indices: Vec::with_capacity(8),
            }),
        };
        let mut at = 0usize;
        for (&n, &(line, col)) in arities.iter().zip(lines) {
            (slot.loc.line, slot.loc.col) = (line, col);
            if let Record::Face(f) = &mut slot.record {
                f.indices.clear();
                f.indices.extend_from_slice(&indices[at..at + n as usize]);
            }
            at += n as usize;
            self.record_ref(&slot)?;
        }
        Ok(())
    }
}

impl Sink for Vec<Located> {
    fn record(&mut self, rec: Located) -> io::Result<()> {
        self.push(rec);
        Ok(())
    }
}

impl<F: FnMut(Located) -> io::Result<()>> Sink for F {
    fn record(&mut self, rec: Located) -> io::Result<()> {
        self(rec)
    }
}

/// An error in a map file, located.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapError {
    /// The map file's name.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.col, self.message
        )
    }
}

impl std::error::Error for MapError {}

/// How a name got its code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    /// Named in the map file.
    Mapped,
    /// Not in the map; the map's `*` line gave the code.
    Fallback,
    /// Not in the map: passed through, made safe.
    PassedThrough,
}

/// A parsed map file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MaterialMap {
    entries: BTreeMap<String, String>,
    fallback: Option<String>,
}

impl MaterialMap {
    /// Reads a map file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<MaterialMap, MapError> {
        let mut map = MaterialMap::default();
        let mut first_line: BTreeMap<String, usize> = BTreeMap::new();
        for (i, raw) in text.lines().enumerate() {
            let lno = i + 1;
            let err = |col: usize, message: String| MapError {
                file: file.to_string(),
                line: lno,
                col,
                message,
            };
            let line = raw.trim_end_matches('\r');
            let start = line.len() - line.trim_start().len();
            let body = &line[start..];
            if body.is_empty() || body.starts_with('#') {
                continue;
            }
            let (name, rest, rest_col) = if let Some(q) = body.strip_prefix('"') {
                let Some(end) = q.find('"') else {
                    return Err(err(
                        start + 1,
                        "unterminated quoted name; expected a closing '\"'".into(),
                    ));
                };
                (q[..end].to_string(), &q[end + 1..], start + end + 3)
            } else {
                let end = body.find([' ', '\t']).unwrap_or(body.len());
                (body[..end].to_string(), &body[end..], start + end + 1)
            };
            let toks: Vec<&str> = rest.split_whitespace().collect();
            let code_col = rest_col + (rest.len() - rest.trim_start().len());
            match toks.len() {
                0 => {
                    return Err(err(
                        start + 1,
                        format!("name '{name}' has no code; expected 'NAME CODE'"),
                    ))
                }
                1 => {}
                _ => {
                    let extra = rest.trim_start()[toks[0].len()..].trim_start();
                    let col = code_col + rest.trim_start().len() - extra.len();
                    return Err(err(col, format!("unexpected '{}' after the code; quote names with blanks: \"my name\" CODE", toks[1])));
                }
            }
            let code = toks[0];
            crate::check_token_name("material", code).map_err(|m| err(code_col, m))?;
            if name.is_empty() {
                return Err(err(start + 1, "empty material name".into()));
            }
            if let Some(prev) = first_line.get(&name) {
                return Err(err(
                    start + 1,
                    format!("'{name}' is mapped twice (first on line {prev})"),
                ));
            }
            first_line.insert(name.clone(), lno);
            if name == "*" && !body.starts_with('"') {
                map.fallback = Some(code.to_string());
            } else {
                map.entries.insert(name, code.to_string());
            }
        }
        Ok(map)
    }

    /// The code the map gives `name`, if it names it.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.entries.get(name).map(String::as_str)
    }

    /// The code of the map's `*` line, which every name it does not list
    /// gets; importers also give it to surfaces that name no material.
    pub fn fallback(&self) -> Option<&str> {
        self.fallback.as_deref()
    }
}

/// A name made into a safe Radiance identifier: letters, digits and `_ . - +`
/// kept, every other character (blanks, quotes, `#`, shell and path
/// characters, non-ASCII) replaced by `_`; an empty name becomes `unnamed`.
pub fn safe_identifier(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-' | '+') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "unnamed".to_string()
    } else {
        s
    }
}

/// Gives each source name its code, in order of first use, and remembers the
/// answers so that two different names never share a made-safe code
/// (`a b` and `a_b` become `a_b` and `a_b.2`).
#[derive(Debug, Clone, Default)]
pub struct Resolver {
    map: MaterialMap,
    /// (source name, code, how) in order of first use.
    seen: Vec<(String, String, How)>,
    by_name: BTreeMap<String, usize>,
    taken: BTreeMap<String, String>,
}

impl Resolver {
    /// The code of the map's `*` line, if it has one (see
    /// [`MaterialMap::fallback`]).
    pub fn fallback(&self) -> Option<&str> {
        self.map.fallback()
    }

    /// A resolver handing out the codes of `map`.
    pub fn new(map: MaterialMap) -> Resolver {
        let mut r = Resolver {
            map,
            ..Default::default()
        };
        // Codes the map hands out are taken by their names, so a passed-through
        // name cannot collide with them by accident.
        let mapped: Vec<(String, String)> = r
            .map
            .entries
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        for (k, v) in mapped {
            r.taken.entry(v).or_insert(k);
        }
        r
    }

    /// The code for a source name.
    pub fn code(&mut self, name: &str) -> &str {
        if let Some(&i) = self.by_name.get(name) {
            return &self.seen[i].1;
        }
        let (code, how) = if let Some(c) = self.map.get(name) {
            (c.to_string(), How::Mapped)
        } else if let Some(c) = &self.map.fallback {
            (c.clone(), How::Fallback)
        } else {
            let base = safe_identifier(name);
            let mut code = base.clone();
            let mut k = 2;
            while self.taken.get(&code).is_some_and(|owner| owner != name) {
                code = format!("{base}.{k}");
                k += 1;
            }
            self.taken.insert(code.clone(), name.to_string());
            (code, How::PassedThrough)
        };
        self.by_name.insert(name.to_string(), self.seen.len());
        self.seen.push((name.to_string(), code, how));
        &self.seen.last().expect("just pushed").1
    }

    /// Every name resolved so far, in order of first use.
    pub fn seen(&self) -> &[(String, String, How)] {
        &self.seen
    }

    /// The `--list-materials` text: a valid map file, mapped names first, then
    /// the passed-through ones under a comment, so it can be edited into a map.
    pub fn listing(&self, source: &str) -> String {
        let quote = |n: &str| {
            if n.is_empty() || n.contains([' ', '\t', '"']) || n.starts_with('#') || n == "*" {
                format!("\"{}\"", n.replace('"', "'"))
            } else {
                n.to_string()
            }
        };
        let mut s =
            format!("# materials used by {source}, in order of first use, as a --map file\n");
        for (label, want) in [
            ("# mapped", How::Mapped),
            ("# not in the map: given the map's '*' code", How::Fallback),
            (
                "# not in the map: passed through as safe identifiers",
                How::PassedThrough,
            ),
        ] {
            let rows: Vec<_> = self.seen.iter().filter(|r| r.2 == want).collect();
            if rows.is_empty() {
                continue;
            }
            s.push_str(label);
            s.push('\n');
            for (n, c, _) in rows {
                s.push_str(&quote(n));
                s.push(' ');
                s.push_str(c);
                s.push('\n');
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_file_reads_names_quotes_and_fallback() {
        let m = MaterialMap::parse(
            "# c\nwood 00012\n\"Brushed Metal\"\t00010\n* 00001\n",
            "m.map",
        )
        .unwrap();
        assert_eq!(m.get("wood"), Some("00012"));
        assert_eq!(m.get("Brushed Metal"), Some("00010"));
        let mut r = Resolver::new(m);
        assert_eq!(r.code("other"), "00001");
        assert_eq!(r.seen()[0].2, How::Fallback);
    }

    #[test]
    fn map_errors_are_located() {
        let e = MaterialMap::parse("wood 00012\nwood 00013\n", "m.map").unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.map:2:1: 'wood' is mapped twice (first on line 1)"
        );
        let e = MaterialMap::parse("  wood\n", "m.map").unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.map:1:3: name 'wood' has no code; expected 'NAME CODE'"
        );
        let e = MaterialMap::parse("wood a#b\n", "m.map").unwrap_err();
        assert_eq!((e.line, e.col), (1, 6), "{e}");
        let e = MaterialMap::parse("Brushed Metal 00010\n", "m.map").unwrap_err();
        assert_eq!((e.line, e.col), (1, 15), "{e}");
    }

    #[test]
    fn unmapped_names_are_safe_and_distinct() {
        let mut r = Resolver::new(MaterialMap::default());
        assert_eq!(r.code("a b"), "a_b");
        assert_eq!(r.code("a_b"), "a_b.2");
        assert_eq!(r.code("a b"), "a_b");
        assert_eq!(r.code(""), "unnamed");
        assert_eq!(r.code("Glas#1 \"x\"/ü"), "Glas_1__x___");
    }

    #[test]
    fn passed_through_names_never_take_a_mapped_code() {
        let m = MaterialMap::parse("wood glass\n", "m").unwrap();
        let mut r = Resolver::new(m);
        assert_eq!(r.code("glass"), "glass.2");
        assert_eq!(r.code("wood"), "glass");
    }

    #[test]
    fn listing_reads_back_as_a_map() {
        let mut r = Resolver::new(MaterialMap::parse("wood 00012\n", "m").unwrap());
        r.code("Brushed Metal");
        r.code("wood");
        let text = r.listing("x.obj");
        let back = MaterialMap::parse(&text, "listing").unwrap();
        assert_eq!(back.get("wood"), Some("00012"));
        assert_eq!(back.get("Brushed Metal"), Some("Brushed_Metal"));
    }
}
