//! The glTF JSON as a checked, typed document.
//!
//! Every index, enum value, stride and byte range that the conversion will
//! trust is checked here, once, against the rules of the glTF 2.0
//! specification and its validator (index ranges, componentTypes allowed per
//! semantic, stride >= element size and a multiple of 4, accessor within its
//! bufferView, view within its buffer). Each failure is one error naming the
//! place as a JSON path (`meshes[0].primitives[0].attributes.POSITION`), so
//! nothing later can index out of range or read outside a buffer: the reading
//! code in [`crate::data`] relies on these checks and never panics.
//!
//! Only what the conversion uses is modelled; everything else (textures,
//! images, animations, skins, extensions) is left unread, so a texture
//! without `source` (legal when an extension supplies the image) is no error.

use serde_json::{Map, Value};

/// A JSON path into the document, built as the checks descend.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Path(pub String);

impl Path {
    pub fn root(key: &str) -> Path {
        Path(key.to_string())
    }
    pub fn key(&self, k: &str) -> Path {
        if k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            Path(format!("{}.{k}", self.0))
        } else {
            Path(format!("{}[{k:?}]", self.0))
        }
    }
    pub fn at(&self, i: usize) -> Path {
        Path(format!("{}[{i}]", self.0))
    }
}

/// A check that failed: where, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    pub path: Path,
    pub message: String,
}

type R<T> = Result<T, Invalid>;

fn bad<T>(path: &Path, message: impl Into<String>) -> R<T> {
    Err(Invalid {
        path: path.clone(),
        message: message.into(),
    })
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn object<'a>(v: &'a Value, p: &Path) -> R<&'a Map<String, Value>> {
    v.as_object().map_or_else(
        || bad(p, format!("expected an object, found {}", kind(v))),
        Ok,
    )
}

fn array<'a>(v: &'a Value, p: &Path) -> R<&'a Vec<Value>> {
    v.as_array().map_or_else(
        || bad(p, format!("expected an array, found {}", kind(v))),
        Ok,
    )
}

/// A non-negative integer (JSON `1.0` counts, as the validator allows).
fn uint(v: &Value, p: &Path) -> R<u64> {
    if let Some(u) = v.as_u64() {
        return Ok(u);
    }
    if let Some(f) = v.as_f64() {
        if f >= 0.0 && f.fract() == 0.0 && f < 1.8e19 {
            return Ok(f as u64);
        }
        return bad(p, format!("expected a non-negative integer, found {v}"));
    }
    bad(
        p,
        format!("expected a non-negative integer, found {}", kind(v)),
    )
}

/// A number as glTF readers hold it: an f32 (what the `gltf` crate did).
fn float(v: &Value, p: &Path) -> R<f32> {
    match v.as_f64() {
        Some(f) => Ok(f as f32),
        None => bad(p, format!("expected a number, found {}", kind(v))),
    }
}

fn floats<const N: usize>(v: &Value, p: &Path) -> R<[f32; N]> {
    let a = array(v, p)?;
    if a.len() != N {
        return bad(p, format!("expected {N} numbers, found {}", a.len()));
    }
    let mut out = [0.0f32; N];
    for (i, x) in a.iter().enumerate() {
        out[i] = float(x, &p.at(i))?;
    }
    Ok(out)
}

fn string(v: &Value, p: &Path) -> R<String> {
    match v.as_str() {
        Some(s) => Ok(s.to_string()),
        None => bad(p, format!("expected a string, found {}", kind(v))),
    }
}

/// The object's optional member `k`, checked by `f`.
fn opt<T>(
    o: &Map<String, Value>,
    p: &Path,
    k: &str,
    f: impl Fn(&Value, &Path) -> R<T>,
) -> R<Option<T>> {
    match o.get(k) {
        None => Ok(None),
        Some(v) => f(v, &p.key(k)).map(Some),
    }
}

fn req<T>(o: &Map<String, Value>, p: &Path, k: &str, f: impl Fn(&Value, &Path) -> R<T>) -> R<T> {
    match o.get(k) {
        None => bad(p, format!("missing required '{k}'")),
        Some(v) => f(v, &p.key(k)),
    }
}

/// An index into an array of `len` items named `what`.
fn index(v: &Value, p: &Path, what: &str, len: usize) -> R<usize> {
    let i = uint(v, p)?;
    if i >= len as u64 {
        return bad(
            p,
            match len {
                0 => format!("{what} {i} does not exist: the file has no {what}s"),
                1 => format!("{what} {i} does not exist: the file has 1 {what}"),
                _ => format!("{what} {i} does not exist: the file has {len} {what}s"),
            },
        );
    }
    Ok(i as usize)
}

/// The top-level array `k` (absent = empty).
fn top<'a>(root: &'a Map<String, Value>, k: &str) -> R<&'a [Value]> {
    match root.get(k) {
        None => Ok(&[]),
        Some(v) => array(v, &Path::root(k)).map(|a| &a[..]),
    }
}

pub struct Buffer {
    pub byte_length: u64,
    pub uri: Option<String>,
}

pub struct View {
    pub buffer: usize,
    pub offset: u64,
    pub length: u64,
    pub stride: Option<u64>,
}

/// glTF componentType: 5120 i8, 5121 u8, 5122 i16, 5123 u16, 5125 u32, 5126 f32.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    I8,
    U8,
    I16,
    U16,
    U32,
    F32,
}

impl Component {
    fn from_code(c: u64) -> Option<Component> {
        Some(match c {
            5120 => Component::I8,
            5121 => Component::U8,
            5122 => Component::I16,
            5123 => Component::U16,
            5125 => Component::U32,
            5126 => Component::F32,
            _ => return None,
        })
    }
    pub fn size(self) -> u64 {
        match self {
            Component::I8 | Component::U8 => 1,
            Component::I16 | Component::U16 => 2,
            Component::U32 | Component::F32 => 4,
        }
    }
    fn name(self) -> &'static str {
        match self {
            Component::I8 => "BYTE (5120)",
            Component::U8 => "UNSIGNED_BYTE (5121)",
            Component::I16 => "SHORT (5122)",
            Component::U16 => "UNSIGNED_SHORT (5123)",
            Component::U32 => "UNSIGNED_INT (5125)",
            Component::F32 => "FLOAT (5126)",
        }
    }
}

pub struct Sparse {
    pub count: u64,
    pub indices_view: usize,
    pub indices_offset: u64,
    pub indices_component: Component,
    pub values_view: usize,
    pub values_offset: u64,
}

pub struct Accessor {
    pub view: Option<usize>,
    pub offset: u64,
    pub count: u64,
    pub component: Component,
    /// Components per element: 1 SCALAR .. 16 MAT4.
    pub components: u64,
    pub type_name: &'static str,
    pub normalized: bool,
    pub sparse: Option<Sparse>,
}

impl Accessor {
    pub fn element_size(&self) -> u64 {
        self.components * self.component.size()
    }
}

/// glTF primitive modes 0..=6.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// 0
    Points,
    /// 1
    Lines,
    /// 2
    LineLoop,
    /// 3
    LineStrip,
    /// 4, the default
    Triangles,
    /// 5
    TriangleStrip,
    /// 6
    TriangleFan,
}

pub struct Primitive {
    pub position: usize,
    pub normal: Option<usize>,
    pub texcoord: Option<usize>,
    pub indices: Option<usize>,
    pub material: Option<usize>,
    pub mode: Mode,
}

pub struct Mesh {
    pub name: Option<String>,
    pub primitives: Vec<Primitive>,
}

pub enum Transform {
    Matrix([f32; 16]),
    Trs {
        t: [f32; 3],
        r: [f32; 4],
        s: [f32; 3],
    },
}

pub struct Node {
    pub name: Option<String>,
    pub children: Vec<usize>,
    pub mesh: Option<usize>,
    pub camera: Option<usize>,
    pub transform: Transform,
}

pub struct Material {
    pub name: Option<String>,
    pub base_colour: [f32; 4],
    pub metallic: f32,
    pub roughness: f32,
    pub blend: bool,
}

pub enum Projection {
    Perspective { yfov: f32, aspect: Option<f32> },
    Orthographic { xmag: f32, ymag: f32 },
}

pub struct Camera {
    pub name: Option<String>,
    pub projection: Projection,
}

/// The checked document.
pub struct Doc {
    pub buffers: Vec<Buffer>,
    pub views: Vec<View>,
    pub accessors: Vec<Accessor>,
    pub meshes: Vec<Mesh>,
    pub nodes: Vec<Node>,
    pub materials: Vec<Material>,
    pub cameras: Vec<Camera>,
    /// The root nodes of the scene to convert.
    pub roots: Vec<usize>,
}

/// Most elements an accessor without a bufferView (all zeros, or a sparse
/// overlay on zeros) may declare. Such an accessor costs memory the file does
/// not hold, so a hostile `count` of 10^9 would allocate gigabytes; four
/// million elements (about 100 MB as f64 VEC3) is far beyond any one
/// primitive of a real model read this way.
pub const MAX_UNBACKED_COUNT: u64 = 1 << 22;

/// Checks and types the document. `glb_bin` is the length of a GLB's binary
/// chunk, if there is one (the buffer without `uri`).
pub fn check(v: &Value, glb_bin: Option<u64>) -> R<Doc> {
    let root = object(v, &Path("the document".into()))?;
    let Some(asset) = root.get("asset") else {
        return bad(
            &Path::root("asset"),
            "missing: every glTF file has an 'asset' with its 'version'",
        );
    };
    let a = object(asset, &Path::root("asset"))?;
    let version = req(a, &Path::root("asset"), "version", string)?;
    if !version.starts_with("2.") {
        return bad(
            &Path::root("asset").key("version"),
            format!("glTF version '{version}' is not supported; expected 2.x"),
        );
    }

    let mut buffers = Vec::new();
    for (i, b) in top(root, "buffers")?.iter().enumerate() {
        let p = Path::root("buffers").at(i);
        let o = object(b, &p)?;
        let byte_length = req(o, &p, "byteLength", uint)?;
        let uri = opt(o, &p, "uri", string)?;
        if byte_length == 0 {
            return bad(&p.key("byteLength"), "byteLength is 0; expected at least 1");
        }
        if uri.is_none() {
            match glb_bin {
                Some(n) if byte_length <= n => {}
                Some(n) => {
                    return bad(
                        &p.key("byteLength"),
                        format!(
                            "byteLength {byte_length} exceeds the GLB binary chunk of {n} bytes"
                        ),
                    )
                }
                None if i == 0 => {
                    return bad(
                        &p,
                        "buffer has no 'uri' and the file is no GLB with a binary chunk",
                    )
                }
                None => return bad(&p, "buffer has no 'uri'"),
            }
        }
        buffers.push(Buffer { byte_length, uri });
    }

    let mut views = Vec::new();
    for (i, bv) in top(root, "bufferViews")?.iter().enumerate() {
        let p = Path::root("bufferViews").at(i);
        let o = object(bv, &p)?;
        let buffer = req(o, &p, "buffer", |v, p| index(v, p, "buffer", buffers.len()))?;
        let offset = opt(o, &p, "byteOffset", uint)?.unwrap_or(0);
        let length = req(o, &p, "byteLength", uint)?;
        if length == 0 {
            return bad(&p.key("byteLength"), "byteLength is 0; expected at least 1");
        }
        let stride = opt(o, &p, "byteStride", uint)?;
        if let Some(s) = stride {
            if !(4..=252).contains(&s) || s % 4 != 0 {
                return bad(
                    &p.key("byteStride"),
                    format!("byteStride {s} is invalid; expected a multiple of 4 from 4 to 252"),
                );
            }
        }
        let blen = buffers[buffer].byte_length;
        if offset.checked_add(length).is_none_or(|end| end > blen) {
            return bad(
                &p,
                format!(
                    "bytes {offset}..{} lie outside buffer {buffer} of {blen} bytes",
                    offset as u128 + length as u128
                ),
            );
        }
        views.push(View {
            buffer,
            offset,
            length,
            stride,
        });
    }

    let mut accessors = Vec::new();
    for (i, a) in top(root, "accessors")?.iter().enumerate() {
        accessors.push(accessor(a, &Path::root("accessors").at(i), &views)?);
    }

    let mut materials = Vec::new();
    for (i, m) in top(root, "materials")?.iter().enumerate() {
        let p = Path::root("materials").at(i);
        let o = object(m, &p)?;
        let name = opt(o, &p, "name", string)?;
        let mut mat = Material {
            name,
            base_colour: [1.0; 4],
            metallic: 1.0,
            roughness: 1.0,
            blend: false,
        };
        if let Some(pbr) = opt(o, &p, "pbrMetallicRoughness", |v, p| object(v, p).cloned())? {
            let pp = p.key("pbrMetallicRoughness");
            if let Some(c) = opt(&pbr, &pp, "baseColorFactor", floats::<4>)? {
                mat.base_colour = c;
            }
            if let Some(x) = opt(&pbr, &pp, "metallicFactor", float)? {
                mat.metallic = x;
            }
            if let Some(x) = opt(&pbr, &pp, "roughnessFactor", float)? {
                mat.roughness = x;
            }
        }
        if let Some(m) = opt(o, &p, "alphaMode", string)? {
            match m.as_str() {
                "OPAQUE" | "MASK" => {}
                "BLEND" => mat.blend = true,
                _ => {
                    return bad(
                        &p.key("alphaMode"),
                        format!("alphaMode '{m}' is unknown; expected OPAQUE, MASK or BLEND"),
                    )
                }
            }
        }
        materials.push(mat);
    }

    let mut meshes = Vec::new();
    for (i, m) in top(root, "meshes")?.iter().enumerate() {
        let p = Path::root("meshes").at(i);
        let o = object(m, &p)?;
        let name = opt(o, &p, "name", string)?;
        let prims = req(o, &p, "primitives", |v, p| array(v, p).cloned())?;
        let mut primitives = Vec::with_capacity(prims.len());
        for (j, pr) in prims.iter().enumerate() {
            let pp = p.key("primitives").at(j);
            primitives.push(primitive(pr, &pp, &accessors, materials.len())?);
        }
        meshes.push(Mesh { name, primitives });
    }

    let mut cameras = Vec::new();
    for (i, c) in top(root, "cameras")?.iter().enumerate() {
        let p = Path::root("cameras").at(i);
        let o = object(c, &p)?;
        let name = opt(o, &p, "name", string)?;
        let t = req(o, &p, "type", string)?;
        let projection = match t.as_str() {
            "perspective" => {
                let q = req(o, &p, "perspective", |v, p| object(v, p).cloned())?;
                let qp = p.key("perspective");
                Projection::Perspective {
                    yfov: req(&q, &qp, "yfov", float)?,
                    aspect: opt(&q, &qp, "aspectRatio", float)?,
                }
            }
            "orthographic" => {
                let q = req(o, &p, "orthographic", |v, p| object(v, p).cloned())?;
                let qp = p.key("orthographic");
                Projection::Orthographic {
                    xmag: req(&q, &qp, "xmag", float)?,
                    ymag: req(&q, &qp, "ymag", float)?,
                }
            }
            _ => {
                return bad(
                    &p.key("type"),
                    format!("camera type '{t}' is unknown; expected perspective or orthographic"),
                )
            }
        };
        cameras.push(Camera { name, projection });
    }

    let nodes_json = top(root, "nodes")?;
    let n_nodes = nodes_json.len();
    let mut nodes = Vec::with_capacity(n_nodes);
    for (i, n) in nodes_json.iter().enumerate() {
        let p = Path::root("nodes").at(i);
        let o = object(n, &p)?;
        let name = opt(o, &p, "name", string)?;
        let mut children = Vec::new();
        if let Some(ch) = o.get("children") {
            let cp = p.key("children");
            for (k, c) in array(ch, &cp)?.iter().enumerate() {
                children.push(index(c, &cp.at(k), "node", n_nodes)?);
            }
        }
        let mesh = opt(o, &p, "mesh", |v, p| index(v, p, "mesh", meshes.len()))?;
        let camera = opt(o, &p, "camera", |v, p| index(v, p, "camera", cameras.len()))?;
        let transform = match opt(o, &p, "matrix", floats::<16>)? {
            Some(m) => Transform::Matrix(m),
            None => Transform::Trs {
                t: opt(o, &p, "translation", floats::<3>)?.unwrap_or([0.0; 3]),
                r: opt(o, &p, "rotation", floats::<4>)?.unwrap_or([0.0, 0.0, 0.0, 1.0]),
                s: opt(o, &p, "scale", floats::<3>)?.unwrap_or([1.0; 3]),
            },
        };
        nodes.push(Node {
            name,
            children,
            mesh,
            camera,
            transform,
        });
    }

    let scenes = top(root, "scenes")?;
    let mut scene_roots = Vec::with_capacity(scenes.len());
    for (i, s) in scenes.iter().enumerate() {
        let p = Path::root("scenes").at(i);
        let o = object(s, &p)?;
        let mut r = Vec::new();
        if let Some(ns) = o.get("nodes") {
            let np = p.key("nodes");
            for (k, n) in array(ns, &np)?.iter().enumerate() {
                r.push(index(n, &np.at(k), "node", n_nodes)?);
            }
        }
        scene_roots.push(r);
    }
    let scene = match root.get("scene") {
        None => None,
        Some(v) => Some(index(v, &Path::root("scene"), "scene", scenes.len())?),
    };
    let roots = match scene.or(if scenes.is_empty() { None } else { Some(0) }) {
        Some(s) => std::mem::take(&mut scene_roots[s]),
        None => {
            // No scene: every node that is nobody's child is a root.
            let mut child = vec![false; n_nodes];
            for n in &nodes {
                for &c in &n.children {
                    child[c] = true;
                }
            }
            (0..n_nodes).filter(|&i| !child[i]).collect()
        }
    };
    Ok(Doc {
        buffers,
        views,
        accessors,
        meshes,
        nodes,
        materials,
        cameras,
        roots,
    })
}

fn component(v: &Value, p: &Path) -> R<Component> {
    let c = uint(v, p)?;
    Component::from_code(c).map_or_else(
        || {
            bad(
                p,
                format!(
                    "componentType {c} is unknown; expected 5120, 5121, 5122, 5123, 5125 or 5126"
                ),
            )
        },
        Ok,
    )
}

/// Checks that `count` elements of `elem` bytes, `stride` apart, starting at
/// `offset`, lie inside view `view` of `len` bytes.
fn in_view(
    p: &Path,
    offset: u64,
    count: u64,
    elem: u64,
    stride: u64,
    view: usize,
    len: u64,
) -> R<()> {
    let end = offset as u128 + stride as u128 * (count as u128 - 1) + elem as u128;
    if end > len as u128 {
        return bad(
            p,
            format!(
                "{count} elements of {elem} bytes{} from byte {offset} need {end} bytes, but bufferView {view} has {len}",
                if stride != elem { format!(" every {stride} bytes") } else { String::new() }
            ),
        );
    }
    Ok(())
}

fn accessor(a: &Value, p: &Path, views: &[View]) -> R<Accessor> {
    let o = object(a, p)?;
    let view = opt(o, p, "bufferView", |v, p| {
        index(v, p, "bufferView", views.len())
    })?;
    let offset = opt(o, p, "byteOffset", uint)?.unwrap_or(0);
    let count = req(o, p, "count", uint)?;
    let comp = req(o, p, "componentType", component)?;
    let t = req(o, p, "type", string)?;
    let (components, type_name) = match t.as_str() {
        "SCALAR" => (1, "SCALAR"),
        "VEC2" => (2, "VEC2"),
        "VEC3" => (3, "VEC3"),
        "VEC4" => (4, "VEC4"),
        "MAT2" => (4, "MAT2"),
        "MAT3" => (9, "MAT3"),
        "MAT4" => (16, "MAT4"),
        _ => {
            return bad(
                &p.key("type"),
                format!(
                    "type '{t}' is unknown; expected SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4"
                ),
            )
        }
    };
    let normalized = match o.get("normalized") {
        None => false,
        Some(Value::Bool(b)) => *b,
        Some(v) => {
            return bad(
                &p.key("normalized"),
                format!("expected a boolean, found {}", kind(v)),
            )
        }
    };
    if count == 0 {
        return bad(&p.key("count"), "count is 0; expected at least 1");
    }
    let mut acc = Accessor {
        view,
        offset,
        count,
        component: comp,
        components,
        type_name,
        normalized,
        sparse: None,
    };
    let elem = acc.element_size();
    if offset % comp.size() != 0 {
        return bad(
            &p.key("byteOffset"),
            format!(
                "byteOffset {offset} is not a multiple of the component size {}",
                comp.size()
            ),
        );
    }
    match view {
        Some(vi) => {
            let v = &views[vi];
            let stride = v.stride.unwrap_or(elem);
            if stride < elem {
                return bad(
                    &Path::root("bufferViews").at(vi).key("byteStride"),
                    format!(
                        "byteStride {stride} is smaller than the {elem}-byte {type_name} {} element of {}",
                        comp.name(),
                        p.0
                    ),
                );
            }
            in_view(p, offset, count, elem, stride, vi, v.length)?;
        }
        None => {
            if o.contains_key("byteOffset") && offset != 0 {
                return bad(&p.key("byteOffset"), "byteOffset without a bufferView");
            }
            if count > MAX_UNBACKED_COUNT {
                return bad(
                    &p.key("count"),
                    format!("{count} elements without a bufferView (all zeros) are more than the limit of {MAX_UNBACKED_COUNT}"),
                );
            }
        }
    }
    if let Some(s) = o.get("sparse") {
        let sp = p.key("sparse");
        let so = object(s, &sp)?;
        let scount = req(so, &sp, "count", uint)?;
        if scount == 0 || scount > count {
            return bad(
                &sp.key("count"),
                format!(
                    "sparse count {scount} is invalid; expected 1 to the accessor's count {count}"
                ),
            );
        }
        let ip = sp.key("indices");
        let io = req(so, &sp, "indices", |v, p| object(v, p).cloned())?;
        let iview = req(&io, &ip, "bufferView", |v, p| {
            index(v, p, "bufferView", views.len())
        })?;
        let ioff = opt(&io, &ip, "byteOffset", uint)?.unwrap_or(0);
        let icomp = req(&io, &ip, "componentType", component)?;
        if !matches!(icomp, Component::U8 | Component::U16 | Component::U32) {
            return bad(
                &ip.key("componentType"),
                format!(
                    "sparse indices of componentType {}; expected UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                    icomp.name()
                ),
            );
        }
        in_view(
            &ip,
            ioff,
            scount,
            icomp.size(),
            icomp.size(),
            iview,
            views[iview].length,
        )?;
        let vp = sp.key("values");
        let vo = req(so, &sp, "values", |v, p| object(v, p).cloned())?;
        let vview = req(&vo, &vp, "bufferView", |v, p| {
            index(v, p, "bufferView", views.len())
        })?;
        let voff = opt(&vo, &vp, "byteOffset", uint)?.unwrap_or(0);
        in_view(&vp, voff, scount, elem, elem, vview, views[vview].length)?;
        acc.sparse = Some(Sparse {
            count: scount,
            indices_view: iview,
            indices_offset: ioff,
            indices_component: icomp,
            values_view: vview,
            values_offset: voff,
        });
    }
    Ok(acc)
}

fn primitive(v: &Value, p: &Path, accessors: &[Accessor], n_materials: usize) -> R<Primitive> {
    let o = object(v, p)?;
    let ap = p.key("attributes");
    let attrs = req(o, p, "attributes", |v, p| object(v, p).cloned())?;
    let mut position = None;
    let mut normal = None;
    let mut texcoord = None;
    for (k, a) in &attrs {
        let kp = ap.key(k);
        let i = index(a, &kp, "accessor", accessors.len())?;
        let acc = &accessors[i];
        let want: Option<(&str, &[Component])> = match k.as_str() {
            "POSITION" | "NORMAL" => Some(("VEC3", &[Component::F32])),
            "TEXCOORD_0" => Some(("VEC2", &[Component::F32, Component::U8, Component::U16])),
            _ => None,
        };
        if let Some((t, comps)) = want {
            if acc.type_name != t || !comps.contains(&acc.component) {
                let list: Vec<&str> = comps.iter().map(|c| c.name()).collect();
                return bad(
                    &kp,
                    format!(
                        "{k} accessor {i} is {} {}; expected {t} of {}",
                        acc.type_name,
                        acc.component.name(),
                        list.join(" or ")
                    ),
                );
            }
            if k == "TEXCOORD_0" && acc.component != Component::F32 && !acc.normalized {
                return bad(
                    &kp,
                    format!("TEXCOORD_0 accessor {i} of integers must be normalized"),
                );
            }
        }
        match k.as_str() {
            "POSITION" => position = Some(i),
            "NORMAL" => normal = Some(i),
            "TEXCOORD_0" => texcoord = Some(i),
            _ => {}
        }
    }
    let Some(position) = position else {
        return bad(&ap, "no POSITION attribute");
    };
    let n = accessors[position].count;
    for (k, a) in [("NORMAL", normal), ("TEXCOORD_0", texcoord)] {
        if let Some(i) = a {
            if accessors[i].count != n {
                return bad(
                    &ap.key(k),
                    format!("{k} accessor {i} has {} values but POSITION has {n} vertices; expected one per vertex", accessors[i].count),
                );
            }
        }
    }
    let indices = opt(o, p, "indices", |v, p| {
        index(v, p, "accessor", accessors.len())
    })?;
    if let Some(i) = indices {
        let acc = &accessors[i];
        if acc.type_name != "SCALAR"
            || !matches!(
                acc.component,
                Component::U8 | Component::U16 | Component::U32
            )
        {
            return bad(
                &p.key("indices"),
                format!(
                    "index accessor {i} is {} {}; expected SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                    acc.type_name,
                    acc.component.name()
                ),
            );
        }
    }
    let material = opt(o, p, "material", |v, p| {
        index(v, p, "material", n_materials)
    })?;
    let mode = match opt(o, p, "mode", uint)?.unwrap_or(4) {
        0 => Mode::Points,
        1 => Mode::Lines,
        2 => Mode::LineLoop,
        3 => Mode::LineStrip,
        4 => Mode::Triangles,
        5 => Mode::TriangleStrip,
        6 => Mode::TriangleFan,
        m => {
            return bad(
                &p.key("mode"),
                format!("mode {m} is unknown; expected 0 to 6"),
            )
        }
    };
    Ok(Primitive {
        position,
        normal,
        texcoord,
        indices,
        material,
        mode,
    })
}
