//! Bytes: the GLB container, buffer sources (GLB chunk, `data:` URIs,
//! files) and accessor reading.
//!
//! The reading trusts [`crate::doc`]'s checks of every range against the
//! *declared* byte lengths, and checks once here that each loaded buffer
//! really holds its declared length; after that every slice below is in
//! bounds. Nothing is allocated from a count the file declares without the
//! file holding the bytes, except all-zero accessors, which `doc` bounds.

use crate::doc::{Accessor, Component, Doc};

/// The two parts of a GLB: the JSON chunk and the binary chunk, if any.
#[derive(Debug)]
pub struct Glb<'a> {
    pub json: &'a [u8],
    pub bin: Option<&'a [u8]>,
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    let s = b.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
}

/// Splits a GLB file; the error says what is wrong with it.
pub fn glb(bytes: &[u8]) -> Result<Glb<'_>, String> {
    if bytes.len() < 12 {
        return Err(format!(
            "not a valid .glb: {} bytes, shorter than the 12-byte header; the file may be truncated",
            bytes.len()
        ));
    }
    let version = u32_at(bytes, 4).unwrap_or(0);
    if version != 2 {
        return Err(format!(
            "GLB version {version} is not supported; expected 2"
        ));
    }
    let length = u32_at(bytes, 8).unwrap_or(0) as usize;
    if length > bytes.len() {
        return Err(format!(
            "not a valid .glb: the header says {length} bytes but the file has {}; the file may be truncated",
            bytes.len()
        ));
    }
    let body = &bytes[..length];
    let mut at = 12usize;
    let mut json = None;
    let mut bin = None;
    while at < body.len() {
        let (Some(len), Some(kind)) = (u32_at(body, at), u32_at(body, at + 4)) else {
            return Err(format!(
                "not a valid .glb: chunk header at byte {at} is cut off; the file may be truncated"
            ));
        };
        let start = at + 8;
        let Some(data) = start
            .checked_add(len as usize)
            .and_then(|end| body.get(start..end))
        else {
            return Err(format!(
                "not a valid .glb: chunk at byte {at} declares {len} bytes but the file ends at {}; the file may be truncated",
                body.len()
            ));
        };
        match kind {
            0x4E4F_534A if json.is_none() && at == 12 => json = Some(data),
            0x004E_4942 if json.is_some() && bin.is_none() => bin = Some(data),
            0x4E4F_534A | 0x004E_4942 => {
                return Err(format!("not a valid .glb: unexpected chunk at byte {at}; expected one JSON chunk, then at most one BIN chunk"))
            }
            _ => {} // Unknown chunk types are skipped, as the spec says.
        }
        // Chunks are 4-byte aligned.
        at = start + (len as usize).div_ceil(4) * 4;
    }
    match json {
        Some(json) => Ok(Glb { json, bin }),
        None => Err("not a valid .glb: no JSON chunk".to_string()),
    }
}

/// Decodes standard base64 (padding optional); `None` if malformed.
pub fn base64(text: &str) -> Option<Vec<u8>> {
    let t = text.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(t.len() * 3 / 4);
    let mut acc = 0u32;
    let mut bits = 0;
    for &c in t {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        } as u32;
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits >= 6 {
        return None;
    }
    Some(out)
}

/// The payload of a `data:` URI, or why it cannot be read.
pub fn data_uri(uri: &str) -> Result<Vec<u8>, String> {
    let rest = &uri["data:".len()..];
    let Some(comma) = rest.find(',') else {
        return Err("a data URI without ','".to_string());
    };
    let (head, payload) = (&rest[..comma], &rest[comma + 1..]);
    if !head.ends_with(";base64") {
        return Err("a data URI that is not base64".to_string());
    }
    base64(payload).ok_or_else(|| "a data URI whose base64 is malformed".to_string())
}

/// `%20` and friends in a relative URI, decoded to the file name.
pub fn percent_decode(uri: &str) -> String {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            let h = |c: u8| (c as char).to_digit(16);
            if let (Some(x), Some(y)) = (h(b[i + 1]), h(b[i + 2])) {
                out.push((x * 16 + y) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8(out).unwrap_or_else(|_| uri.to_string())
}

/// Reads accessors once the buffers they use are loaded (`bufs[i]` holds at
/// least `doc.buffers[i].byte_length` bytes for every buffer read).
pub struct Reader<'a> {
    pub doc: &'a Doc,
    pub bufs: &'a [Option<Vec<u8>>],
}

impl Reader<'_> {
    fn view_bytes(&self, view: usize) -> &[u8] {
        let v = &self.doc.views[view];
        let b = self.bufs[v.buffer]
            .as_deref()
            .expect("the caller loaded every buffer this accessor uses");
        &b[v.offset as usize..(v.offset + v.length) as usize]
    }

    /// The element components of accessor `a` as f64, `components` per
    /// element, normalized integers scaled to [0, 1] / [-1, 1]; f32 stays
    /// exactly its f32 value.
    pub fn read(&self, a: &Accessor) -> Vec<f64> {
        let n = a.components as usize;
        let count = a.count as usize;
        let mut out = vec![0.0f64; count * n];
        let size = a.component.size() as usize;
        let comp = |bytes: &[u8]| -> f64 {
            let v = match a.component {
                Component::I8 => bytes[0] as i8 as f64,
                Component::U8 => bytes[0] as f64,
                Component::I16 => i16::from_le_bytes([bytes[0], bytes[1]]) as f64,
                Component::U16 => u16::from_le_bytes([bytes[0], bytes[1]]) as f64,
                Component::U32 => {
                    u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f64
                }
                Component::F32 => {
                    return f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f64
                }
            };
            if !a.normalized {
                return v;
            }
            match a.component {
                Component::I8 => (v / 127.0).max(-1.0),
                Component::U8 => v / 255.0,
                Component::I16 => (v / 32767.0).max(-1.0),
                Component::U16 => v / 65535.0,
                _ => v / 4294967295.0,
            }
        };
        if let Some(view) = a.view {
            let bytes = self.view_bytes(view);
            let elem = a.element_size() as usize;
            let stride = self.doc.views[view].stride.map_or(elem, |s| s as usize);
            for i in 0..count {
                let at = a.offset as usize + i * stride;
                for k in 0..n {
                    out[i * n + k] = comp(&bytes[at + k * size..at + (k + 1) * size]);
                }
            }
        }
        if let Some(s) = &a.sparse {
            let ib = self.view_bytes(s.indices_view);
            let vb = self.view_bytes(s.values_view);
            let isz = s.indices_component.size() as usize;
            let elem = a.element_size() as usize;
            for j in 0..s.count as usize {
                let at = s.indices_offset as usize + j * isz;
                let idx = match s.indices_component {
                    Component::U8 => ib[at] as usize,
                    Component::U16 => u16::from_le_bytes([ib[at], ib[at + 1]]) as usize,
                    _ => u32::from_le_bytes([ib[at], ib[at + 1], ib[at + 2], ib[at + 3]]) as usize,
                };
                // An index past the end is checked by the caller (it knows
                // the JSON path); skip it here so reading never panics.
                if idx >= count {
                    continue;
                }
                let vat = s.values_offset as usize + j * elem;
                for k in 0..n {
                    out[idx * n + k] = comp(&vb[vat + k * size..vat + (k + 1) * size]);
                }
            }
        }
        out
    }

    /// The first sparse index of `a` past its count, if any.
    pub fn bad_sparse_index(&self, a: &Accessor) -> Option<u64> {
        let s = a.sparse.as_ref()?;
        let ib = self.view_bytes(s.indices_view);
        let isz = s.indices_component.size() as usize;
        (0..s.count as usize)
            .map(|j| {
                let at = s.indices_offset as usize + j * isz;
                match s.indices_component {
                    Component::U8 => ib[at] as u64,
                    Component::U16 => u16::from_le_bytes([ib[at], ib[at + 1]]) as u64,
                    _ => u32::from_le_bytes([ib[at], ib[at + 1], ib[at + 2], ib[at + 3]]) as u64,
                }
            })
            .find(|&i| i >= a.count)
    }
}

/// The buffers accessor `a` reads from.
pub fn buffers_of(doc: &Doc, a: &Accessor) -> Vec<usize> {
    let mut v: Vec<usize> = a.view.iter().map(|&i| doc.views[i].buffer).collect();
    if let Some(s) = &a.sparse {
        v.push(doc.views[s.indices_view].buffer);
        v.push(doc.views[s.values_view].buffer);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_and_refuses() {
        assert_eq!(base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(base64("aGVsbG8").unwrap(), b"hello");
        assert_eq!(base64("").unwrap(), b"");
        assert!(base64("a$b").is_none());
        assert!(base64("a").is_none());
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("my%20file.bin"), "my file.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("a%2"), "a%2");
    }

    #[test]
    fn glb_header_errors() {
        assert!(glb(b"glTF")
            .unwrap_err()
            .contains("shorter than the 12-byte header"));
        let mut h = b"glTF".to_vec();
        h.extend(2u32.to_le_bytes());
        h.extend(100u32.to_le_bytes());
        assert!(glb(&h)
            .unwrap_err()
            .contains("header says 100 bytes but the file has 12"));
    }
}
