//! A plain little-endian encoding of the rig's arrays, for
//! [`super::Face::to_bytes`]: each array its length (u64) and then its
//! items, floats as their bits, so that a decoded face is the same face
//! to the bit.

use glam::Vec3;

#[derive(Default)]
pub(super) struct Writer(pub Vec<u8>);

impl Writer {
    pub fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f32(&mut self, x: f32) {
        self.u32(x.to_bits());
    }
    pub fn vec3(&mut self, v: Vec3) {
        self.f32(v.x);
        self.f32(v.y);
        self.f32(v.z);
    }
    pub fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }
    pub fn u32s(&mut self, xs: &[u32]) {
        self.len(xs.len());
        for &x in xs {
            self.u32(x);
        }
    }
    pub fn f32s(&mut self, xs: &[f32]) {
        self.len(xs.len());
        for &x in xs {
            self.f32(x);
        }
    }
    pub fn vec3s(&mut self, xs: &[Vec3]) {
        self.len(xs.len());
        for &x in xs {
            self.vec3(x);
        }
    }
    pub fn bools(&mut self, xs: &[bool]) {
        self.len(xs.len());
        self.0.extend(xs.iter().map(|&b| u8::from(b)));
    }
    pub fn pairs(&mut self, xs: &[(u32, u32)]) {
        self.len(xs.len());
        for &(a, b) in xs {
            self.u32(a);
            self.u32(b);
        }
    }
    pub fn triangles(&mut self, xs: &[[u32; 3]]) {
        self.len(xs.len());
        for t in xs {
            for &v in t {
                self.u32(v);
            }
        }
    }
}

/// Reads what [`Writer`] wrote; `None` at the first thing out of place.
pub(super) struct Reader<'a>(pub &'a [u8]);

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        if self.0.len() < n {
            return None;
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Some(head)
    }
    pub fn u8(&mut self) -> Option<u8> {
        Some(self.take(1)?[0])
    }
    pub fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    pub fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    pub fn f32(&mut self) -> Option<f32> {
        Some(f32::from_bits(self.u32()?))
    }
    pub fn vec3(&mut self) -> Option<Vec3> {
        Some(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }
    /// A length, no more than the bytes left could hold at `item` bytes
    /// each (a damaged length cannot ask for gigabytes).
    pub fn len(&mut self, item: usize) -> Option<usize> {
        let n = usize::try_from(self.u64()?).ok()?;
        (n.checked_mul(item)? <= self.0.len()).then_some(n)
    }
    /// `n` little-endian words, in one pass over the bytes.
    fn words(&mut self, n: usize) -> Option<impl Iterator<Item = u32> + '_> {
        let bytes = self.take(n.checked_mul(4)?)?;
        Some(
            bytes
                .chunks_exact(4)
                .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])),
        )
    }
    pub fn u32s(&mut self) -> Option<Vec<u32>> {
        let n = self.len(4)?;
        Some(self.words(n)?.collect())
    }
    pub fn f32s(&mut self) -> Option<Vec<f32>> {
        let n = self.len(4)?;
        Some(self.words(n)?.map(f32::from_bits).collect())
    }
    pub fn vec3s(&mut self) -> Option<Vec<Vec3>> {
        let n = self.len(12)?;
        let f = |c: &[u8]| f32::from_bits(u32::from_le_bytes([c[0], c[1], c[2], c[3]]));
        let bytes = self.take(n * 12)?;
        Some(
            bytes
                .chunks_exact(12)
                .map(|c| Vec3::new(f(&c[..4]), f(&c[4..8]), f(&c[8..])))
                .collect(),
        )
    }
    pub fn bools(&mut self) -> Option<Vec<bool>> {
        let n = self.len(1)?;
        self.take(n)?
            .iter()
            .map(|&b| match b {
                0 => Some(false),
                1 => Some(true),
                _ => None,
            })
            .collect()
    }
    pub fn pairs(&mut self) -> Option<Vec<(u32, u32)>> {
        let n = self.len(8)?;
        (0..n).map(|_| Some((self.u32()?, self.u32()?))).collect()
    }
    pub fn triangles(&mut self) -> Option<Vec<[u32; 3]>> {
        let n = self.len(12)?;
        let w = |c: &[u8]| u32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        let bytes = self.take(n * 12)?;
        Some(
            bytes
                .chunks_exact(12)
                .map(|c| [w(&c[..4]), w(&c[4..8]), w(&c[8..])])
                .collect(),
        )
    }
}
