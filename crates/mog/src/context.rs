//! The state a streaming filter needs to interpret a record: the header,
//! the material and object in force, the current vertex table, and whether
//! the record lies inside a definition.
//!
//! Feed it every record in order with [`Context::update`] *before* handling
//! the record; it copies only vertex tables (which faces need), so a filter
//! stays in constant memory apart from the largest mesh.

use crate::record::*;
use glam::DVec3;
use std::sync::Arc;

/// The material code of surfaces before any `material` record.
pub const DEFAULT_MATERIAL: &str = "default";

#[derive(Debug, Clone)]
struct Scope {
    material: String,
    object: String,
    vertices: Option<Arc<Vertices>>,
    material_set: bool,
}

/// Tracks the header and context of a MOG stream as records go by.
///
/// ```
/// use mog::{context::Context, read::Reader};
/// let text = "mog 1\nunits mm\nmaterial brick\nobject wall 1\nsphere 0 0 0 5\n";
/// let mut ctx = Context::new();
/// for rec in Reader::new(text.as_bytes(), "t.mog") {
///     ctx.update(&rec.unwrap().record);
/// }
/// assert_eq!((ctx.material(), ctx.object()), ("brick", "wall 1"));
/// assert_eq!(ctx.header().units.metres(), 0.001);
/// ```
#[derive(Debug, Clone)]
pub struct Context {
    header: Header,
    scope: Scope,
    /// The top-level scope while inside a definition.
    outer: Option<Scope>,
    definition: Option<String>,
}

impl Default for Context {
    fn default() -> Self {
        Context::new()
    }
}

impl Context {
    /// The context at the start of a stream.
    pub fn new() -> Context {
        Context {
            header: Header::default(),
            scope: Scope {
                material: DEFAULT_MATERIAL.to_string(),
                object: String::new(),
                vertices: None,
                material_set: false,
            },
            outer: None,
            definition: None,
        }
    }

    /// Notes the effect of `rec`. Call it for every record, before using the
    /// context for that record (so a `material` record's own context is the
    /// new material).
    pub fn update(&mut self, rec: &Record) {
        match rec {
            Record::Units(u) => self.header.units = *u,
            Record::Up(a) => self.header.up = *a,
            Record::North(n) => self.header.north = *n,
            Record::Origin(o) => self.header.origin = *o,
            Record::Material(m) => {
                self.scope.material.clone_from(m);
                self.scope.material_set = true;
            }
            Record::Object(o) => self.scope.object.clone_from(o),
            Record::Vertices(v) => self.scope.vertices = Some(Arc::new(v.clone())),
            Record::Define(name) => {
                let inner = Scope {
                    // Until the definition sets its own, its surfaces take the
                    // material of each instance; the outer one stands in here.
                    material: self.scope.material.clone(),
                    object: String::new(),
                    vertices: None,
                    material_set: false,
                };
                self.outer = Some(std::mem::replace(&mut self.scope, inner));
                self.definition = Some(name.clone());
            }
            Record::EndDef => {
                if let Some(s) = self.outer.take() {
                    self.scope = s;
                }
                self.definition = None;
            }
            _ => {}
        }
    }

    /// The header directives seen so far (defaults for the missing ones).
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The material code in force: the last `material`, or
    /// [`DEFAULT_MATERIAL`]. Inside a definition that has set no material of
    /// its own this is the material outside it; see
    /// [`Context::material_is_inherited`].
    pub fn material(&self) -> &str {
        &self.scope.material
    }

    /// True inside a definition before its first `material`: such surfaces
    /// take the material of each instance (the whole-scene loader resolves it).
    pub fn material_is_inherited(&self) -> bool {
        self.definition.is_some() && !self.scope.material_set
    }

    /// The object name in force (empty before the first `object`).
    pub fn object(&self) -> &str {
        &self.scope.object
    }

    /// The name of the definition being read, if inside `define`..`enddef`.
    pub fn definition(&self) -> Option<&str> {
        self.definition.as_deref()
    }

    /// The current vertex table, if any.
    pub fn vertices(&self) -> Option<&Arc<Vertices>> {
        self.scope.vertices.as_ref()
    }

    /// The positions of a face's vertices, in the face's order.
    pub fn face_positions(&self, face: &Face) -> Result<Vec<DVec3>, String> {
        let v = self
            .scope
            .vertices
            .as_ref()
            .ok_or("'face' without a 'vertices' table before it")?;
        face.indices
            .iter()
            .map(|&i| {
                v.positions.get(i as usize).copied().ok_or_else(|| {
                    format!(
                        "face index '{i}' out of range; the vertex table has {} vertices",
                        v.positions.len()
                    )
                })
            })
            .collect()
    }
}
