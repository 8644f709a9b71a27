//! The rules that span records: header directives first and once each,
//! `define`/`enddef` pairing, instances of known definitions (or of the
//! luminaire library's `lum.NAME`) only, faces
//! inside their vertex table. The reader and the writer share this one
//! checker, so a writer can never produce a stream the reader refuses.
//!
//! It keeps only counts and the set of definition names, so checking a
//! stream costs constant memory per record.

use crate::record::Record;
use std::collections::BTreeSet;

#[derive(Debug, Default, Clone)]
pub(crate) struct Grammar {
    body_started: bool,
    header_seen: [bool; 4],
    define: Option<String>,
    defined: BTreeSet<String>,
    vertex_count: Option<usize>,
    outer_vertex_count: Option<usize>,
}

impl Grammar {
    /// Checks that `rec` may follow the records accepted so far, and notes it.
    pub(crate) fn accept(&mut self, rec: &Record) -> Result<(), String> {
        let slot = match rec {
            Record::Units(_) => Some(0),
            Record::Up(_) => Some(1),
            Record::North(_) => Some(2),
            Record::Origin(_) => Some(3),
            _ => None,
        };
        if let Some(i) = slot {
            let kw = rec.keyword();
            if self.body_started {
                return Err(format!(
                    "header directive '{kw}' after the first context or geometry record; \
                     expected header directives before any other record"
                ));
            }
            if self.header_seen[i] {
                return Err(format!(
                    "second '{kw}' directive; each header directive may appear once"
                ));
            }
            self.header_seen[i] = true;
            return Ok(());
        }
        if matches!(rec, Record::Comment(_)) {
            return Ok(());
        }
        self.body_started = true;
        match rec {
            Record::Define(name) => {
                if let Some(outer) = &self.define {
                    return Err(format!(
                        "'define {name}' inside definition '{outer}'; expected 'enddef' first (definitions do not nest, instances do)"
                    ));
                }
                if self.defined.contains(name) {
                    return Err(format!("definition '{name}' defined twice"));
                }
                self.define = Some(name.clone());
                self.outer_vertex_count = self.vertex_count.take();
            }
            Record::EndDef => match self.define.take() {
                Some(name) => {
                    self.defined.insert(name);
                    self.vertex_count = self.outer_vertex_count.take();
                }
                None => return Err("'enddef' without a 'define'".into()),
            },
            Record::Instance(i)
                if !self.defined.contains(&i.name)
                    && !crate::record::is_library_fixture(&i.name) =>
            {
                let name = &i.name;
                return Err(match &self.define {
                    Some(d) if d == name => {
                        format!("definition '{name}' instances itself; expected an earlier definition")
                    }
                    _ => format!(
                        "instance of unknown definition '{name}'; expected a 'define {name}' ... 'enddef' before it"
                    ),
                });
            }
            Record::Vertices(v) => self.vertex_count = Some(v.positions.len()),
            Record::Face(f) => return self.face_indices(&f.indices),
            _ => {}
        }
        Ok(())
    }

    /// Notes faces whose indices are `indices` (one face or many one
    /// after another): each must be in the current vertex table.
    pub(crate) fn face_indices(&mut self, indices: &[u32]) -> Result<(), String> {
        self.body_started = true;
        match self.vertex_count {
            None => {
                return Err(if self.define.is_some() {
                    "'face' without a 'vertices' table before it in this definition".into()
                } else {
                    "'face' without a 'vertices' table before it".into()
                })
            }
            Some(n) => {
                if let Some(&i) = indices.iter().find(|&&i| i as usize >= n) {
                    return Err(if n == 0 {
                        format!("face index '{i}' but the vertex table is empty")
                    } else {
                        format!("face index '{i}' out of range; the vertex table has {n} vertices (0..{})", n - 1)
                    });
                }
            }
        }
        Ok(())
    }

    /// The size of the vertex table faces index now, if any.
    pub(crate) fn vertex_count(&self) -> Option<usize> {
        self.vertex_count
    }

    /// Checks the end of the stream: no definition left open.
    pub(crate) fn finish(&self) -> Result<(), String> {
        match &self.define {
            Some(name) => Err(format!(
                "definition '{name}' not closed; expected 'enddef' before the end"
            )),
            None => Ok(()),
        }
    }
}
