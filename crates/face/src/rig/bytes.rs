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

/// Bytes a [`Reader`] holds at once: arrays pass through in pieces of
/// about this size, so reading a face from a file touches no buffer the
/// size of the file.
const CHUNK: usize = 1 << 16;

/// Reads what [`Writer`] wrote, from any reader of `left` bytes in all;
/// `None` at the first thing out of place.
pub(super) struct Reader<R> {
    inner: R,
    buf: Vec<u8>,
    /// The unread bytes are `buf[at..]`.
    at: usize,
    /// Bytes not yet read from `inner`.
    left: u64,
}

impl<R: std::io::Read> Reader<R> {
    pub fn new(inner: R, len: u64) -> Reader<R> {
        Reader {
            inner,
            buf: Vec::with_capacity(CHUNK.min(usize::try_from(len).unwrap_or(CHUNK))),
            at: 0,
            left: len,
        }
    }

    /// Bytes still to come, buffered or not.
    fn remaining(&self) -> u64 {
        self.left + (self.buf.len() - self.at) as u64
    }

    /// Whether every byte has been read.
    pub fn is_done(&self) -> bool {
        self.remaining() == 0
    }

    /// The next `n` bytes (`n` at most [`CHUNK`]).
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        if (self.buf.len() - self.at) < n {
            self.buf.drain(..self.at);
            self.at = 0;
            let want = (CHUNK.max(n) - self.buf.len()).min(usize::try_from(self.left).ok()?);
            if self.buf.len() + want < n {
                return None;
            }
            let start = self.buf.len();
            self.buf.resize(start + want, 0);
            self.inner.read_exact(&mut self.buf[start..]).ok()?;
            self.left -= want as u64;
        }
        let head = &self.buf[self.at..self.at + n];
        self.at += n;
        Some(head)
    }

    /// `n` items of `N` bytes each, decoded by `item` in order (fixed-size
    /// chunks: the decoding loop has no bounds checks and vectorises).
    fn items<const N: usize, T>(
        &mut self,
        n: usize,
        item: impl Fn(&[u8; N]) -> T,
    ) -> Option<Vec<T>> {
        let mut out = Vec::with_capacity(n);
        let per = (CHUNK / N).max(1);
        let mut done = 0;
        while done < n {
            let k = per.min(n - done);
            let (chunks, _) = self.take(k * N)?.as_chunks::<N>();
            out.extend(chunks.iter().map(&item));
            done += k;
        }
        Some(out)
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
        (n.checked_mul(item)? as u64 <= self.remaining()).then_some(n)
    }
    pub fn u32s(&mut self) -> Option<Vec<u32>> {
        let n = self.len(4)?;
        self.items::<4, _>(n, |c| u32::from_le_bytes(*c))
    }
    pub fn f32s(&mut self) -> Option<Vec<f32>> {
        let n = self.len(4)?;
        self.items::<4, _>(n, |c| f32::from_le_bytes(*c))
    }
    pub fn vec3s(&mut self) -> Option<Vec<Vec3>> {
        let n = self.len(12)?;
        self.items::<12, _>(n, |c| {
            let [x, y, z] = words(c).map(f32::from_bits);
            Vec3::new(x, y, z)
        })
    }
    pub fn bools(&mut self) -> Option<Vec<bool>> {
        let n = self.len(1)?;
        self.items::<1, _>(n, |c| c[0])?
            .into_iter()
            .map(|b| match b {
                0 => Some(false),
                1 => Some(true),
                _ => None,
            })
            .collect()
    }
    pub fn pairs(&mut self) -> Option<Vec<(u32, u32)>> {
        let n = self.len(8)?;
        self.items::<8, _>(n, |c| {
            let [a, b] = words(c);
            (a, b)
        })
    }
    pub fn triangles(&mut self) -> Option<Vec<[u32; 3]>> {
        let n = self.len(12)?;
        self.items::<12, _>(n, words)
    }
}

/// The little-endian words of `N` bytes (`N` = 4 `K`).
fn words<const N: usize, const K: usize>(c: &[u8; N]) -> [u32; K] {
    const { assert!(N == 4 * K) };
    std::array::from_fn(|i| {
        u32::from_le_bytes([c[4 * i], c[4 * i + 1], c[4 * i + 2], c[4 * i + 3]])
    })
}
