//! gltf2mog: glTF 2.0 (`.gltf` with embedded or external buffers, `.glb`) to
//! MOG.
//!
//! The `gltf` crate parses and validates the document; this crate walks the
//! scene's node hierarchy itself (so it can refuse a node cycle, which the
//! crate's validation does not catch, instead of recursing forever), composes
//! the matrix and TRS transforms in f64, turns glTF's Y-up into MOG's Z-up
//! (a quarter turn about +X: glTF (x, y, z) is MOG (x, -z, y)) and writes each
//! triangle primitive as a shared-vertex mesh. Strips and fans become
//! triangles; points and lines have no surface and are counted. Cameras
//! become `# view` comment lines holding Radiance view options, since MOG has
//! no view record and comments travel down every MOG pipeline.
//!
//! Everything is checked and converted before the first record is written:
//! a broken file writes nothing.

use glam::{DMat3, DMat4, DQuat, DVec3};
use gltf::mesh::Mode;
use mog::{Face, MatInfo, Record, Vertices};
use obj2mog::matmap::{MaterialMap, Resolver};
use std::fmt;
use std::path::Path;

/// Code of primitives with no material (glTF's default material).
pub const NO_MATERIAL: &str = "default";

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub message: String,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    pub kind: &'static str,
    pub message: String,
}

#[derive(Debug, Clone, Default)]
pub struct Options {
    pub map: MaterialMap,
    /// Keep each mesh once as a MOG `define` and place it with `instance`
    /// records, instead of writing it transformed at every node using it.
    pub keep_instances: bool,
}

pub struct Conversion {
    pub records: Vec<Record>,
    pub resolver: Resolver,
    pub warnings: Vec<Warning>,
}

/// An f32 from the file as the f64 of its shortest decimal text: glTF holds
/// authored decimals in f32, so 0.1 comes back as 0.1, not
/// 0.10000000149011612 (the two differ by less than half an f32 step).
pub fn widen(x: f32) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    x.to_string().parse().unwrap_or(x as f64)
}

fn widen3(p: [f32; 3]) -> DVec3 {
    DVec3::new(widen(p[0]), widen(p[1]), widen(p[2]))
}

/// glTF's Y-up frame to MOG's Z-up frame.
pub fn y_up_to_z_up() -> DMat4 {
    DMat4::from_cols_array(&[
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ])
}

/// Reads `path` (`.gltf` or `.glb`); external buffers are found beside it.
pub fn convert_path(path: &Path, opts: &Options) -> Result<Conversion, Error> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error {
        message: format!("{name}: cannot read: {e}"),
    })?;
    convert_bytes(&bytes, &name, path.parent(), opts)
}

/// Deepest node hierarchy accepted. The walk recurses once per level (and
/// names each object by its path), so a hostile file nesting 100 000 nodes
/// would overflow the stack; real scenes nest tens of levels.
pub const MAX_NODE_DEPTH: usize = 1000;

/// Converts a file's bytes; `base` is where relative buffer URIs are looked up
/// (`None`: only embedded buffers are allowed).
pub fn convert_bytes(
    bytes: &[u8],
    name: &str,
    base: Option<&Path>,
    opts: &Options,
) -> Result<Conversion, Error> {
    let err = |m: String| Error {
        message: format!("{name}: {m}"),
    };
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| err(describe(&e, bytes)))?;
    let doc = &gltf.document;
    let base = base.map(|b| {
        if b.as_os_str().is_empty() {
            Path::new(".")
        } else {
            b
        }
    });
    let buffers = match base {
        Some(b) => gltf::import_buffers(doc, Some(b), gltf.blob.clone()),
        None => {
            if let Some(buf) = doc.buffers().find(|b| matches!(b.source(), gltf::buffer::Source::Uri(u) if !u.starts_with("data:"))) {
                return Err(err(format!("buffer {} refers to the file '{}', which cannot be found from standard input; give the file name instead", buf.index(), uri_of(&buf))));
            }
            gltf::import_buffers(doc, None, gltf.blob.clone())
        }
    }
    .map_err(|e| err(buffer_error(doc, &e)))?;
    let mut c = Converter {
        name,
        buffers: &buffers,
        resolver: Resolver::new(opts.map.clone()),
        out: Vec::new(),
        header: vec![Record::Units(mog::Units::Metre), Record::Up(mog::UpAxis::Z)],
        warnings: Vec::new(),
        skipped: Default::default(),
        infos: Vec::new(),
        defined: Vec::new(),
        keep: opts.keep_instances,
    };
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().collect(),
        None => {
            // No scene: every node that is nobody's child is a root.
            let mut child = vec![false; doc.nodes().len()];
            for n in doc.nodes() {
                for ch in n.children() {
                    child[ch.index()] = true;
                }
            }
            doc.nodes().filter(|n| !child[n.index()]).collect()
        }
    };
    let mut visited = vec![false; doc.nodes().len()];
    let mut stack = Vec::new();
    for n in roots {
        c.node(&n, &y_up_to_z_up(), "", &mut stack, &mut visited)?;
    }
    let total: usize = c.skipped.iter().map(|(_, n)| n).sum();
    if total > 0 {
        let parts: Vec<String> = c.skipped.iter().map(|(m, n)| format!("{n} {m}")).collect();
        c.warnings.push(Warning {
            kind: "no-surface",
            message: format!(
                "{name}: skipped {total} primitive(s) without a surface ({})",
                parts.join(", ")
            ),
        });
    }
    let mut records = c.header;
    records.extend(c.infos);
    records.append(&mut c.defined);
    records.append(&mut c.out);
    Ok(Conversion {
        records,
        resolver: c.resolver,
        warnings: c.warnings,
    })
}

fn uri_of(b: &gltf::Buffer) -> String {
    match b.source() {
        gltf::buffer::Source::Uri(u) => u.to_string(),
        gltf::buffer::Source::Bin => "<glb binary chunk>".to_string(),
    }
}

fn describe(e: &gltf::Error, bytes: &[u8]) -> String {
    match e {
        gltf::Error::Binary(b) => format!(
            "not a valid .glb ({b}); the file may be truncated ({} bytes)",
            bytes.len()
        ),
        gltf::Error::Deserialize(d) => format!("not valid glTF JSON: {d}"),
        gltf::Error::Validation(v) => {
            let list: Vec<String> = v
                .iter()
                .take(5)
                .map(|(path, why)| format!("{}: {why}", path.as_str()))
                .collect();
            format!(
                "invalid glTF: {}{}",
                list.join("; "),
                if v.len() > 5 {
                    format!("; and {} more", v.len() - 5)
                } else {
                    String::new()
                }
            )
        }
        other => other.to_string(),
    }
}

fn buffer_error(doc: &gltf::Document, e: &gltf::Error) -> String {
    match e {
        gltf::Error::BufferLength {
            buffer,
            expected,
            actual,
        } => {
            format!("buffer {buffer} holds {actual} bytes but declares {expected}; the file or its buffer is truncated")
        }
        gltf::Error::Io(io) => {
            let files: Vec<String> = doc
                .buffers()
                .filter_map(|b| match b.source() {
                    gltf::buffer::Source::Uri(u) if !u.starts_with("data:") => {
                        Some(format!("buffer {} '{u}'", b.index()))
                    }
                    _ => None,
                })
                .collect();
            format!(
                "cannot load {}: {io}",
                if files.is_empty() {
                    "a buffer".to_string()
                } else {
                    files.join(", ")
                }
            )
        }
        gltf::Error::MissingBlob => {
            "the document uses the .glb binary chunk, but there is none".to_string()
        }
        other => format!("cannot load buffers: {other}"),
    }
}

struct Converter<'a> {
    name: &'a str,
    buffers: &'a [gltf::buffer::Data],
    resolver: Resolver,
    header: Vec<Record>,
    infos: Vec<Record>,
    /// `define` blocks (with --keep-instances), written before the placements.
    defined: Vec<Record>,
    out: Vec<Record>,
    warnings: Vec<Warning>,
    skipped: Vec<(&'static str, usize)>,
    keep: bool,
}

fn local_matrix(n: &gltf::Node) -> DMat4 {
    match n.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let c: Vec<f64> = matrix.iter().flatten().map(|&x| widen(x)).collect();
            DMat4::from_cols_slice(&c)
        }
        gltf::scene::Transform::Decomposed {
            translation: t,
            rotation: r,
            scale: s,
        } => {
            let q = DQuat::from_xyzw(widen(r[0]), widen(r[1]), widen(r[2]), widen(r[3]));
            let q = if q.length_squared() > 0.0 {
                q.normalize()
            } else {
                DQuat::IDENTITY
            };
            DMat4::from_scale_rotation_translation(widen3(s), q, widen3(t))
        }
    }
}

fn finite_matrix(m: &DMat4) -> bool {
    m.to_cols_array().iter().all(|x| x.is_finite())
}

impl<'a> Converter<'a> {
    fn err(&self, m: String) -> Error {
        Error {
            message: format!("{}: {m}", self.name),
        }
    }

    fn node(
        &mut self,
        n: &gltf::Node,
        parent: &DMat4,
        path: &str,
        stack: &mut Vec<usize>,
        visited: &mut [bool],
    ) -> Result<(), Error> {
        let i = n.index();
        if let Some(pos) = stack.iter().position(|&s| s == i) {
            let cycle: Vec<String> = stack[pos..]
                .iter()
                .chain(std::iter::once(&i))
                .map(|k| k.to_string())
                .collect();
            return Err(self.err(format!(
                "node cycle: nodes {} form a loop; expected a tree",
                cycle.join(" -> ")
            )));
        }
        if visited[i] {
            return Err(self.err(format!("node {i} is reached twice (it has two parents or is listed twice); glTF nodes form disjoint trees")));
        }
        if stack.len() >= MAX_NODE_DEPTH {
            return Err(self.err(format!(
                "node {i} is nested {} deep, more than the limit of {MAX_NODE_DEPTH}",
                stack.len() + 1
            )));
        }
        visited[i] = true;
        let local = local_matrix(n);
        if !finite_matrix(&local) {
            return Err(self.err(format!("node {i} has a NaN or infinite transform")));
        }
        let world = *parent * local;
        let label = match n.name() {
            Some(s) if !s.trim().is_empty() => s.trim().replace('/', "_"),
            _ => format!("node{i}"),
        };
        let path = if path.is_empty() {
            label
        } else {
            format!("{path}/{label}")
        };
        let path: String = path
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
        if let Some(cam) = n.camera() {
            self.camera(&cam, &world, &path);
        }
        if let Some(mesh) = n.mesh() {
            self.out.push(Record::Object(path.clone()));
            if self.keep {
                let dname = self.define_mesh(&mesh)?;
                // glTF says nothing of a material at the placement: the
                // define's own `material` records carry it.
                self.out
                    .push(Record::Instance(mog::Instance::from_dmat4(dname, &world)));
            } else {
                let prims = self.mesh_records(&mesh, &world)?;
                self.out.extend(prims);
            }
        }
        stack.push(i);
        for ch in n.children() {
            self.node(&ch, &world, &path, stack, visited)?;
        }
        stack.pop();
        Ok(())
    }

    fn define_mesh(&mut self, mesh: &gltf::Mesh) -> Result<String, Error> {
        let dname = match mesh.name() {
            Some(s) => format!(
                "mesh{}_{}",
                mesh.index(),
                obj2mog::matmap::safe_identifier(s)
            ),
            None => format!("mesh{}", mesh.index()),
        };
        if !self
            .defined
            .iter()
            .any(|r| matches!(r, Record::Define(d) if *d == dname))
        {
            let recs = self.mesh_records(mesh, &DMat4::IDENTITY)?;
            self.defined.push(Record::Define(dname.clone()));
            self.defined.extend(recs);
            self.defined.push(Record::EndDef);
        }
        Ok(dname)
    }

    fn material_code(&mut self, m: gltf::Material) -> String {
        let name = match (m.name(), m.index()) {
            (Some(n), _) => n.to_string(),
            (None, Some(i)) => format!("material{i}"),
            (None, None) => return NO_MATERIAL.to_string(),
        };
        let code = self.resolver.code(&name).to_string();
        if !self
            .infos
            .iter()
            .any(|r| matches!(r, Record::MatInfo(i) if i.code == code))
        {
            let pbr = m.pbr_metallic_roughness();
            let c = pbr.base_color_factor();
            let mut mi = MatInfo {
                code: code.clone(),
                colour: Some([widen(c[0]), widen(c[1]), widen(c[2])]),
                metallic: Some(widen(pbr.metallic_factor())),
                roughness: Some(widen(pbr.roughness_factor())),
                ..Default::default()
            };
            if m.alpha_mode() == gltf::material::AlphaMode::Blend && c[3] < 1.0 {
                mi.transmission = Some(1.0 - widen(c[3]));
            }
            if name != code {
                if mog::check_token_name("source", &name).is_ok() {
                    mi.source = Some(name.clone());
                } else {
                    self.infos.push(Record::Comment(format!(
                        " material '{}' of {} is written as {code}",
                        name.replace(['\n', '\r'], " "),
                        self.name
                    )));
                }
            }
            self.infos.push(Record::MatInfo(mi));
        }
        code
    }

    /// The records of a mesh's primitives, transformed by `t`.
    fn mesh_records(&mut self, mesh: &gltf::Mesh, t: &DMat4) -> Result<Vec<Record>, Error> {
        let lin = DMat3::from_mat4(*t);
        let normal_m = lin.inverse().transpose();
        let mirror = lin.determinant() < 0.0;
        let mut out = Vec::new();
        for prim in mesh.primitives() {
            let what = format!("mesh {} primitive {}", mesh.index(), prim.index());
            let mode = prim.mode();
            let skip = match mode {
                Mode::Points => Some("points"),
                Mode::Lines | Mode::LineLoop | Mode::LineStrip => Some("lines"),
                _ => None,
            };
            if let Some(k) = skip {
                match self.skipped.iter_mut().find(|(m, _)| *m == k) {
                    Some((_, n)) => *n += 1,
                    None => self.skipped.push((k, 1)),
                }
                continue;
            }
            let reader = prim.reader(|b| self.buffers.get(b.index()).map(|d| &d.0[..]));
            let pos_acc = prim
                .get(&gltf::Semantic::Positions)
                .ok_or_else(|| self.err(format!("{what} has no POSITION attribute")))?;
            let positions: Vec<[f32; 3]> = reader
                .read_positions()
                .ok_or_else(|| {
                    self.err(format!(
                        "{what}: POSITION accessor {} reads outside its buffer",
                        pos_acc.index()
                    ))
                })?
                .collect();
            if positions.len() != pos_acc.count() {
                return Err(self.err(format!(
                    "{what}: POSITION accessor {} is shorter than its count {}",
                    pos_acc.index(),
                    pos_acc.count()
                )));
            }
            if let Some(k) = positions
                .iter()
                .position(|p| p.iter().any(|x| !x.is_finite()))
            {
                return Err(self.err(format!(
                    "{what}: vertex {k} has a NaN or infinite coordinate"
                )));
            }
            let nv = positions.len();
            let read_attr = |sem: gltf::Semantic, n: usize| -> Option<usize> {
                prim.get(&sem).map(|a| a.count()).filter(|&c| c != n)
            };
            let normals: Option<Vec<[f32; 3]>> = reader.read_normals().map(|r| r.collect());
            let uvs: Option<Vec<[f32; 2]>> =
                reader.read_tex_coords(0).map(|r| r.into_f32().collect());
            for (sem, got) in [
                (gltf::Semantic::Normals, normals.as_ref().map(Vec::len)),
                (gltf::Semantic::TexCoords(0), uvs.as_ref().map(Vec::len)),
            ] {
                if read_attr(sem.clone(), nv).is_some() || got.is_some_and(|g| g != nv) {
                    return Err(self.err(format!(
                        "{what}: attribute {sem:?} does not have one value per vertex ({nv})"
                    )));
                }
            }
            let indices: Vec<u32> = match reader.read_indices() {
                Some(r) => r.into_u32().collect(),
                None if prim.indices().is_some() => {
                    return Err(self.err(format!("{what}: index accessor reads outside its buffer")))
                }
                None => (0..nv as u32).collect(),
            };
            if let Some(acc) = prim.indices() {
                if indices.len() != acc.count() {
                    return Err(self.err(format!(
                        "{what}: index accessor {} is shorter than its count {}",
                        acc.index(),
                        acc.count()
                    )));
                }
            }
            if let Some(&bad) = indices.iter().find(|&&i| i as usize >= nv) {
                return Err(self.err(format!(
                    "{what}: index {bad} is out of range; the primitive has {nv} vertices"
                )));
            }
            let tris = triangles(mode, &indices);
            let material = self.material_code(prim.material());
            let mut vt = Vertices {
                positions: positions
                    .iter()
                    .map(|p| t.transform_point3(widen3(*p)) + DVec3::ZERO)
                    .collect(),
                normals: normals.map(|ns| {
                    ns.iter()
                        .map(|n| {
                            let v = normal_m * widen3(*n);
                            let l = v.length();
                            if l > 0.0 && l.is_finite() {
                                v / l + DVec3::ZERO
                            } else {
                                DVec3::Z
                            }
                        })
                        .collect()
                }),
                uvs: uvs.map(|u| u.iter().map(|u| [widen(u[0]), widen(u[1])]).collect()),
            };
            if vt
                .normals
                .as_ref()
                .is_some_and(|ns| ns.iter().flat_map(|n| n.to_array()).any(|x| !x.is_finite()))
            {
                vt.normals = None;
            }
            if tris.is_empty() {
                continue;
            }
            out.push(Record::Material(material));
            out.push(Record::Vertices(vt));
            for [a, b, c] in tris {
                let indices = if mirror { vec![a, c, b] } else { vec![a, b, c] };
                out.push(Record::Face(Face { indices }));
            }
        }
        Ok(out)
    }

    fn camera(&mut self, cam: &gltf::Camera, world: &DMat4, path: &str) {
        let lin = DMat3::from_mat4(*world);
        let vp = world.transform_point3(DVec3::ZERO) + DVec3::ZERO;
        let vd = (lin * -DVec3::Z).normalize() + DVec3::ZERO;
        let vu = (lin * DVec3::Y).normalize() + DVec3::ZERO;
        let f = mog::write::fmt_f64;
        let v3 = |v: DVec3| format!("{} {} {}", f(v.x), f(v.y), f(v.z));
        let name = cam
            .name()
            .map(|s| s.replace(char::is_whitespace, "_"))
            .unwrap_or_else(|| format!("camera{}", cam.index()));
        // A node scaled to zero (or collapsed onto a line) leaves the camera
        // no direction: a view of NaNs would be worse than none.
        if !(vd.is_finite() && vu.is_finite() && vp.is_finite()) || vd.cross(vu).length() < 1e-9 {
            self.warnings.push(Warning {
                kind: "camera",
                message: format!(
                    "{}: camera '{name}' at node '{path}' skipped: its node's transform is degenerate, so it has no view direction",
                    self.name
                ),
            });
            return;
        }
        let view = match cam.projection() {
            gltf::camera::Projection::Perspective(p) => {
                let yfov = widen(p.yfov());
                let mut s = format!(
                    "-vtv -vp {} -vd {} -vu {} -vv {}",
                    v3(vp),
                    v3(vd),
                    v3(vu),
                    f(yfov.to_degrees())
                );
                if let Some(a) = p.aspect_ratio() {
                    let h = 2.0 * ((yfov / 2.0).tan() * widen(a)).atan();
                    s.push_str(&format!(" -vh {}", f(h.to_degrees())));
                }
                s
            }
            gltf::camera::Projection::Orthographic(o) => format!(
                "-vtl -vp {} -vd {} -vu {} -vh {} -vv {}",
                v3(vp),
                v3(vd),
                v3(vu),
                f(2.0 * widen(o.xmag())),
                f(2.0 * widen(o.ymag()))
            ),
        };
        self.header
            .push(Record::Comment(format!(" view {name} {view}")));
    }
}

/// Triangles of a triangle, strip or fan primitive, in glTF's winding;
/// triangles with a repeated index (strip restarts) are dropped.
pub fn triangles(mode: Mode, idx: &[u32]) -> Vec<[u32; 3]> {
    let mut out = Vec::new();
    match mode {
        Mode::Triangles => {
            for c in idx.chunks_exact(3) {
                out.push([c[0], c[1], c[2]]);
            }
        }
        Mode::TriangleStrip => {
            for i in 0..idx.len().saturating_sub(2) {
                // glTF: p_i = (v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}).
                let (b, c) = if i % 2 == 0 {
                    (i + 1, i + 2)
                } else {
                    (i + 2, i + 1)
                };
                out.push([idx[i], idx[b], idx[c]]);
            }
        }
        Mode::TriangleFan => {
            for i in 1..idx.len().saturating_sub(1) {
                out.push([idx[i], idx[i + 1], idx[0]]);
            }
        }
        _ => {}
    }
    out.retain(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_up_becomes_z_up() {
        let m = y_up_to_z_up();
        assert_eq!(m.transform_point3(DVec3::Y), DVec3::Z);
        assert_eq!(m.transform_point3(DVec3::Z), -DVec3::Y);
        assert_eq!(m.transform_point3(DVec3::X), DVec3::X);
        assert!((DMat3::from_mat4(m).determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn f32_values_read_as_their_decimals() {
        assert_eq!(widen(0.1), 0.1);
        assert_eq!(widen(-0.0), 0.0);
        assert_eq!(widen(16777217.0), 16777216.0);
        assert_eq!(widen(f32::MAX) as f32, f32::MAX);
        assert_eq!(widen(1e-42) as f32, 1e-42f32);
    }

    #[test]
    fn strips_and_fans_keep_winding() {
        assert_eq!(
            triangles(Mode::TriangleStrip, &[0, 1, 2, 3]),
            vec![[0, 1, 2], [1, 3, 2]]
        );
        assert_eq!(
            triangles(Mode::TriangleFan, &[0, 1, 2, 3]),
            vec![[1, 2, 0], [2, 3, 0]]
        );
        assert_eq!(
            triangles(Mode::TriangleStrip, &[0, 1, 2, 2, 3, 4]).len(),
            2,
            "restart triangles dropped"
        );
        assert_eq!(triangles(Mode::Triangles, &[0, 1, 2, 3]), vec![[0, 1, 2]]);
    }
}
