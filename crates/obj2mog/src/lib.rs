//! obj2mog: Wavefront OBJ (with its `.mtl` libraries) to MOG.
//!
//! Two passes over the text, both before anything is written. Our own scan
//! ([`scan`]) checks every statement and reports errors at `file:line:col`
//! (tobj's errors carry no location), counts what MOG cannot keep (free-form
//! curves, `l`/`p` elements, smoothing groups) and collects the `mtllib` and
//! `usemtl` names. Then tobj builds the meshes (f64 positions: a coordinate in
//! the millions keeps its millimetres), one per group/object and material,
//! each with one vertex table for the distinct (position, uv, normal)
//! combinations its faces use. Faces stay n-gons: MOG's `mogtri` triangulates
//! concave faces correctly where a fan (obj2rad's way) does not.

pub use mog::import as matmap;
pub mod scan;

use glam::DVec3;
use matmap::{MaterialMap, Resolver};
use mog::{Face, MatInfo, Record, Units, UpAxis, Vertices};
use std::fmt;
use std::io::{self, BufReader, Read};
use std::path::{Path, PathBuf};

/// The code of faces that follow no `usemtl`.
pub const NO_MATERIAL: &str = "default";

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// `file:line:col: ` or `file: ` prefix included.
    pub message: String,
}

impl Error {
    fn at(file: &str, line: usize, col: usize, msg: impl fmt::Display) -> Error {
        Error {
            message: format!("{file}:{line}:{col}: {msg}"),
        }
    }
    fn file(file: &str, msg: impl fmt::Display) -> Error {
        Error {
            message: format!("{file}: {msg}"),
        }
    }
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
    /// Header: the unit of the file's numbers (OBJ does not say).
    pub units: Units,
    /// Header: the file's up axis (OBJ does not say; obj2rad keeps Z).
    pub up: UpAxis,
    /// Where `mtllib` names are looked up: the OBJ file's directory.
    pub base_dir: PathBuf,
}

/// A converted file, ready to be written.
pub struct Conversion {
    pub header: Vec<Record>,
    pub meshes: Vec<Mesh>,
    pub resolver: Resolver,
    pub warnings: Vec<Warning>,
}

/// One tobj model: a group/object with one material.
pub struct Mesh {
    pub object: String,
    pub material: String,
    pub vertices: Vertices,
    /// Vertex count of each face, in order; the indices are in `indices`.
    pub arities: Vec<u32>,
    pub indices: Vec<u32>,
}

impl Conversion {
    /// Every record in order, handed to `sink` one at a time so a million
    /// faces need no million-record vector. Consumes the conversion: each
    /// vertex table moves into its record instead of being copied.
    pub fn for_each_record(
        self,
        mut sink: impl FnMut(&Record) -> io::Result<()>,
    ) -> io::Result<()> {
        for r in &self.header {
            sink(r)?;
        }
        let mut object: Option<String> = None;
        let mut material: Option<String> = None;
        let mut rec = Record::Face(Face {
            indices: Vec::with_capacity(8),
        });
        for m in self.meshes {
            if object.as_ref() != Some(&m.object) {
                sink(&Record::Object(m.object.clone()))?;
                object = Some(m.object);
            }
            if material.as_ref() != Some(&m.material) {
                sink(&Record::Material(m.material.clone()))?;
                material = Some(m.material);
            }
            sink(&Record::Vertices(m.vertices))?;
            let mut at = 0usize;
            for &n in &m.arities {
                if let Record::Face(f) = &mut rec {
                    f.indices.clear();
                    f.indices.extend_from_slice(&m.indices[at..at + n as usize]);
                }
                at += n as usize;
                sink(&rec)?;
            }
        }
        Ok(())
    }
}

/// Reads the OBJ file at `path`; `mtllib` files are looked up in
/// `opts.base_dir`. The file is read twice (checked, then built), never held
/// whole in memory.
pub fn convert_path(path: &Path, opts: &Options) -> Result<Conversion, Error> {
    let name = path.display().to_string();
    let open = || -> Result<BufReader<std::fs::File>, Error> {
        std::fs::File::open(path)
            .map(|f| BufReader::with_capacity(1 << 16, f))
            .map_err(|e| Error::file(&name, format!("cannot open: {e}")))
    };
    let sc = scan::scan_reader(open()?, &name)?;
    convert_scanned(sc, open()?, &name, opts)
}

/// Converts OBJ text held in memory (standard input); `file_name` names it
/// in messages.
pub fn convert_text(text: &[u8], file_name: &str, opts: &Options) -> Result<Conversion, Error> {
    let sc = scan::scan_reader(text, file_name)?;
    convert_scanned(sc, text, file_name, opts)
}

fn convert_scanned(
    sc: scan::Scan,
    input: impl Read,
    file_name: &str,
    opts: &Options,
) -> Result<Conversion, Error> {
    let mut warnings = sc.warnings.clone();

    // Load the libraries ourselves, so that a missing or broken one is an
    // error naming it, then hand tobj the parsed result.
    let mut libs: Vec<(PathBuf, tobj::MTLLoadResult)> = Vec::new();
    let mut defined: Vec<String> = Vec::new();
    for (lib, line) in &sc.mtllibs {
        let p = opts.base_dir.join(lib);
        let shown = p.display().to_string();
        let f = std::fs::File::open(&p).map_err(|e| {
            Error::at(
                file_name,
                *line,
                1,
                format!("cannot open material library '{lib}' ({shown}): {e}"),
            )
        })?;
        let res = tobj::load_mtl_buf(&mut BufReader::new(f));
        match &res {
            Ok((mats, _)) => defined.extend(mats.iter().map(|m| m.name.clone())),
            Err(e) => {
                return Err(Error::file(
                    &shown,
                    format!("cannot read material library: {e}"),
                ))
            }
        }
        libs.push((PathBuf::from(lib), res));
    }
    // tobj forgets a `usemtl` name no library defines; give those names an
    // empty definition of our own, so every face keeps its material name.
    let undefined: Vec<String> = sc
        .usemtls
        .iter()
        .filter(|n| !defined.contains(n))
        .cloned()
        .collect();
    if !sc.mtllibs.is_empty() {
        for n in &undefined {
            warnings.push(Warning {
                kind: "undefined-material",
                message: format!("{file_name}: material '{n}' is used but defined in no mtllib; its name is passed on without colours"),
            });
        }
    }
    const SYNTH: &str = "\u{1}obj2mog-names";
    let synth: Vec<tobj::Material> = undefined
        .iter()
        .map(|n| tobj::Material {
            name: n.clone(),
            ..Default::default()
        })
        .collect();
    let prefix = format!("mtllib {SYNTH}\n");
    let mut reader = BufReader::with_capacity(1 << 16, prefix.as_bytes().chain(input));
    let load = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let loader = |p: &Path| -> tobj::MTLLoadResult {
        if p == Path::new(SYNTH) {
            let map = synth
                .iter()
                .enumerate()
                .map(|(i, m)| (m.name.clone(), i))
                .collect();
            return Ok((synth.clone(), map));
        }
        match libs.iter().find(|(q, _)| q == p) {
            Some((_, r)) => r.clone(),
            None => Err(tobj::LoadError::OpenFileFailed),
        }
    };
    let (models, materials) = tobj::load_obj_buf(&mut reader, &load, loader).map_err(|e| {
        Error::file(
            file_name,
            format!("{e} (not located by the scan: please report this file)"),
        )
    })?;
    let materials =
        materials.map_err(|e| Error::file(file_name, format!("material libraries: {e}")))?;

    let mut resolver = Resolver::new(opts.map.clone());
    let mut infos: Vec<Record> = Vec::new();
    let mut meshes = Vec::with_capacity(models.len());
    let mut dropped_normals = 0usize;
    let mut dropped_uvs = 0usize;
    for m in models {
        let mesh = m.mesh;
        if mesh.indices.is_empty() {
            continue;
        }
        let material = match mesh.material_id.and_then(|i| materials.get(i)) {
            None => NO_MATERIAL.to_string(),
            Some(mat) => {
                let code = resolver.code(&mat.name).to_string();
                if !infos
                    .iter()
                    .any(|r| matches!(r, Record::MatInfo(i) if i.code == code))
                {
                    if mat.name != code && mog::check_token_name("source", &mat.name).is_err() {
                        // A name MOG cannot hold as one token: say so in a comment.
                        infos.push(Record::Comment(format!(
                            " material '{}' of {file_name} is written as {code}",
                            mat.name
                        )));
                    }
                    if let Some(mi) = matinfo(&code, mat) {
                        infos.push(Record::MatInfo(mi));
                    }
                }
                code
            }
        };
        let nv = mesh.positions.len() / 3;
        let positions: Vec<DVec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect();
        let normals = if mesh.normals.is_empty() {
            None
        } else if mesh.normals.len() == 3 * nv {
            Some(
                mesh.normals
                    .chunks_exact(3)
                    .map(|c| DVec3::new(c[0], c[1], c[2]))
                    .collect(),
            )
        } else {
            dropped_normals += 1;
            None
        };
        let uvs = if mesh.texcoords.is_empty() {
            None
        } else if mesh.texcoords.len() == 2 * nv {
            Some(
                mesh.texcoords
                    .chunks_exact(2)
                    .map(|c| [c[0], c[1]])
                    .collect(),
            )
        } else {
            dropped_uvs += 1;
            None
        };
        let arities = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities
        };
        meshes.push(Mesh {
            object: m.name,
            material,
            vertices: Vertices {
                positions,
                normals,
                uvs,
            },
            arities,
            indices: mesh.indices,
        });
    }
    for (n, what) in [
        (dropped_normals, "normals"),
        (dropped_uvs, "texture coordinates"),
    ] {
        if n > 0 {
            warnings.push(Warning {
                kind: "partial-attributes",
                message: format!("{file_name}: {n} group(s) give {what} for some face corners but not all; those {what} are dropped"),
            });
        }
    }
    let mut header = vec![Record::Units(opts.units), Record::Up(opts.up)];
    header.extend(infos);
    Ok(Conversion {
        header,
        meshes,
        resolver,
        warnings,
    })
}

/// What the `.mtl` says, as a `matinfo`: Kd as the colour, the mean of Ks as
/// the specular fraction, 1 - d as the transmission, Ns as a roughness by the
/// usual Blinn-Phong-to-Beckmann reading sqrt(2 / (Ns + 2)).
fn matinfo(code: &str, m: &tobj::Material) -> Option<MatInfo> {
    let mut mi = MatInfo {
        code: code.to_string(),
        ..Default::default()
    };
    let unit = |x: f64| x.clamp(0.0, 1.0);
    mi.colour = m.diffuse.map(|c| [unit(c[0]), unit(c[1]), unit(c[2])]);
    mi.specular = m.specular.map(|c| unit((c[0] + c[1] + c[2]) / 3.0));
    mi.transmission = m.dissolve.filter(|d| *d < 1.0).map(|d| unit(1.0 - d));
    mi.roughness = m
        .shininess
        .filter(|s| *s >= 0.0)
        .map(|s| (2.0 / (s + 2.0)).sqrt());
    if m.name != code {
        mi.source = Some(m.name.clone()).filter(|n| mog::check_token_name("source", n).is_ok());
    }
    let empty = mi.colour.is_none()
        && mi.specular.is_none()
        && mi.transmission.is_none()
        && mi.roughness.is_none()
        && mi.source.is_none();
    if empty {
        None
    } else {
        Some(mi)
    }
}
