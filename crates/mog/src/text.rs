//! The text of a vertex table's positions, carried beside the numbers so
//! that a text writer downstream copies it instead of printing every
//! coordinate again. Printing floats was most of what `obj2mog | mog2rad`
//! did, and a large mesh's vertex is written once per table it appears in.
//!
//! The text is [`numtext::canonical_decimal`]'s: the bytes both writers
//! (MOG's and Radiance's) print for the same f64, so a copy is
//! byte-identical to a print. A vertex with a number outside that domain
//! (an exponent, more than six places, ...) has no text and is printed from
//! its numbers as before.

/// Text of each position of one vertex table, `x y z`, or none for a
/// vertex outside [`numtext::canonical_decimal`]'s domain. Index `i` is
/// the table's vertex `i`.
#[derive(Debug, Clone)]
pub struct VertexText {
    /// All texts one after another, no separators, then [`WINDOW`] zero
    /// bytes: every text starts a window of that many bytes. What follows
    /// a text within its window is unspecified.
    bytes: Vec<u8>,
    /// End of vertex i's text in `bytes`; equal to the previous end when it
    /// has none.
    ends: Vec<u32>,
}

/// Bytes of a window ([`VertexText::window`]); the longest text is 53
/// (three numbers of a sign, nine whole and six decimal places).
pub const WINDOW: usize = 64;

impl Default for VertexText {
    fn default() -> VertexText {
        VertexText {
            bytes: vec![0; WINDOW],
            ends: Vec::new(),
        }
    }
}

impl VertexText {
    /// An empty table.
    pub fn new() -> VertexText {
        VertexText::default()
    }

    /// Forgets every vertex, keeping the memory.
    pub fn clear(&mut self) {
        self.bytes.clear();
        self.bytes.resize(WINDOW, 0);
        self.ends.clear();
    }

    /// Vertex `i`'s text as the start of a [`WINDOW`]-byte window, with
    /// its length: a copy of a constant length is a few vector moves where
    /// one of the text's own length is a call to `memcpy`, and a mesh
    /// copies three texts a face.
    #[inline]
    pub fn window(&self, i: usize) -> Option<(&[u8; WINDOW], usize)> {
        let end = *self.ends.get(i)? as usize;
        let start = if i == 0 { 0 } else { self.ends[i - 1] as usize };
        let w = self.bytes.get(start..start + WINDOW)?;
        let w: &[u8; WINDOW] = w.try_into().ok()?;
        (end > start).then_some((w, end - start))
    }

    /// Number of vertices (with or without text).
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// True when the table has no vertex.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Vertex `i`'s text, `None` when it has none or `i` is past the end.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&[u8]> {
        self.window(i).map(|(w, n)| &w[..n])
    }

    /// Appends a vertex from the tokens of its three coordinates as read
    /// (any spelling `f64::from_str` takes); true when it got text. A
    /// token outside the domain, e.g. `1e-7`, leaves the vertex without.
    pub fn push_tokens(&mut self, xyz: [&[u8]; 3]) -> bool {
        fn c(t: &[u8]) -> Option<&[u8]> {
            numtext::canonical_decimal(t).map(|(c, _)| c)
        }
        let (Some(x), Some(y), Some(z)) = (c(xyz[0]), c(xyz[1]), c(xyz[2])) else {
            self.push_none();
            return false;
        };
        self.push_canonical([x, y, z])
    }

    /// Appends a vertex whose three coordinates have the texts `xyz`,
    /// each one [`numtext::canonical_decimal`] returned (a reader that
    /// needs the values too calls it once per token, then this); true
    /// when it got text.
    pub fn push_canonical(&mut self, xyz: [&[u8]; 3]) -> bool {
        debug_assert!(xyz
            .iter()
            .all(|t| numtext::canonical_decimal(t).is_some_and(|(c, _)| c == *t)));
        let [x, y, z] = xyz;
        let start = self.text_end();
        let n = x.len() + y.len() + z.len() + 2;
        let Ok(end) = u32::try_from(start + n) else {
            self.push_none();
            return false;
        };
        self.bytes.truncate(start);
        self.bytes.reserve(n + WINDOW);
        self.bytes.extend_from_slice(x);
        self.bytes.push(b' ');
        self.bytes.extend_from_slice(y);
        self.bytes.push(b' ');
        self.bytes.extend_from_slice(z);
        self.bytes.extend_from_slice(&[0; WINDOW]);
        self.ends.push(end);
        true
    }

    /// Appends a vertex with no text.
    pub fn push_none(&mut self) {
        let end = self.ends.last().copied().unwrap_or(0);
        self.ends.push(end);
    }

    /// Keeps the first `n` vertices.
    pub fn truncate(&mut self, n: usize) {
        if n < self.ends.len() {
            self.ends.truncate(n);
            let end = self.text_end();
            self.bytes.truncate(end);
            self.bytes.resize(end + WINDOW, 0);
        }
    }

    /// Appends every vertex of `other` (a table made in parallel, in
    /// pieces).
    pub fn append(&mut self, other: &VertexText) {
        let base = self.text_end();
        let fits = other
            .ends
            .last()
            .is_none_or(|&e| u32::try_from(base + e as usize).is_ok());
        if !fits {
            // Past 4 GiB of text: one by one, the rest without text.
            for i in 0..other.len() {
                self.push_from(other, i);
            }
            return;
        }
        self.bytes.truncate(base);
        // Its texts and its zero window after them.
        self.bytes.extend_from_slice(&other.bytes);
        self.ends
            .extend(other.ends.iter().map(|&e| e + base as u32));
    }

    /// Where the next text starts (the zero window after the last).
    fn text_end(&self) -> usize {
        self.ends.last().map_or(0, |&e| e as usize)
    }

    /// Appends vertex `i` of `other` (the text an importer made once for a
    /// vertex it writes into several tables).
    #[inline]
    pub fn push_from(&mut self, other: &VertexText, i: usize) {
        match other.window(i) {
            Some((w, n)) => {
                self.push_window(w, n);
            }
            None => self.push_none(),
        }
    }

    /// Appends the text of `n` bytes at the start of window `w` (another
    /// table's, so canonical); false (and no text) past 4 GiB of text,
    /// where the offsets end.
    fn push_window(&mut self, w: &[u8; WINDOW], n: usize) -> bool {
        let start = self.text_end();
        match u32::try_from(start + n) {
            Ok(e) => {
                // Constant-length copies: the whole window, then a window
                // of zeros after the text (the bytes between are the other
                // table's, and no text's).
                self.bytes.truncate(start);
                self.bytes.extend_from_slice(w);
                self.bytes.extend_from_slice(&[0; WINDOW]);
                self.bytes.truncate(start + n + WINDOW);
                self.ends.push(e);
                true
            }
            Err(_) => {
                self.push_none();
                false
            }
        }
    }

    /// True when every vertex with text has the text of the position
    /// given: the contract a producer keeps, checked in debug builds and
    /// tests.
    pub fn agrees_with(&self, positions: &[glam::DVec3]) -> bool {
        self.len() == positions.len()
            && positions.iter().enumerate().all(|(i, p)| {
                let Some(t) = self.get(i) else { return true };
                let Ok(s) = std::str::from_utf8(t) else {
                    return false;
                };
                let v: Vec<f64> = s.split(' ').filter_map(|x| x.parse().ok()).collect();
                v.len() == 3
                    && [p.x, p.y, p.z]
                        .iter()
                        .zip(&v)
                        .all(|(a, b)| a.to_bits() == b.to_bits())
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn texts_and_gaps() {
        let mut t = VertexText::new();
        assert!(t.push_tokens([b"1.000000", b"-0.50", b"0"]));
        assert!(!t.push_tokens([b"1e-7", b"0", b"0"]));
        assert!(t.push_tokens([b"007", b"2.5", b"3"]));
        assert_eq!(t.len(), 3);
        assert_eq!(t.get(0), Some(&b"1 -0.5 0"[..]));
        assert_eq!(t.get(1), None);
        assert_eq!(t.get(2), Some(&b"7 2.5 3"[..]));
        assert_eq!(t.get(3), None);
        let (w, n) = t.window(2).unwrap();
        assert_eq!(&w[..n], b"7 2.5 3");
        let mut u = VertexText::new();
        u.push_from(&t, 2);
        u.push_from(&t, 1);
        assert_eq!(u.get(0), Some(&b"7 2.5 3"[..]));
        assert_eq!(u.get(1), None);
        // Appended: u's vertices, then t's.
        u.append(&t);
        assert_eq!(u.len(), 5);
        let got: Vec<Option<&[u8]>> = (0..5).map(|i| u.get(i)).collect();
        assert_eq!(
            got,
            [
                Some(&b"7 2.5 3"[..]),
                None,
                Some(b"1 -0.5 0"),
                None,
                Some(b"7 2.5 3")
            ]
        );
        assert!(u.window(4).is_some());
        u.truncate(3);
        assert_eq!((u.len(), u.get(2)), (3, Some(&b"1 -0.5 0"[..])));
        assert!(u.push_tokens([b"4", b"5", b"6"]));
        assert_eq!(u.get(3), Some(&b"4 5 6"[..]));
        let pts = [
            DVec3::new(1.0, -0.5, 0.0),
            DVec3::new(1e-7, 0.0, 0.0),
            DVec3::new(7.0, 2.5, 3.0),
        ];
        assert!(t.agrees_with(&pts));
        assert!(!t.agrees_with(&[pts[0], pts[1], DVec3::new(7.0, 2.5, 3.5)]));
        t.clear();
        assert!(t.is_empty());
    }
}
