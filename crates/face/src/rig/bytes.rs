//! A plain little-endian encoding of the rig's arrays, for
//! [`super::Face::to_bytes`]: each array its length (u64) and then its
//! items, floats as their bits, so that a decoded face is the same face
//! to the bit. Byte arrays are padded with zeros to a multiple of 4
//! bytes, so every array of words starts 4-aligned and
//! [`crate::Buffer`] can borrow it in place.

use glam::Vec3;

use crate::buffer::{Buffer, Plain, SharedBytes};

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
    /// A length and then that many bytes, then [`Writer::pad`] (what
    /// [`Reader::byte_array`] reads).
    pub fn byte_array(&mut self, xs: impl ExactSizeIterator<Item = u8>) {
        self.len(xs.len());
        self.0.extend(xs);
        self.pad();
    }
    pub fn bools(&mut self, xs: &[bool]) {
        self.byte_array(xs.iter().map(|&b| u8::from(b)));
    }
    /// Zeros up to the next multiple of 4 bytes, so that every array of
    /// words starts aligned for borrowing in place.
    pub fn pad(&mut self) {
        while !self.0.len().is_multiple_of(4) {
            self.0.push(0);
        }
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

/// Reads what [`Writer`] wrote, from shared bytes whose word arrays it
/// borrows ([`Buffer::from_shared`]); `None` at the first thing out of
/// place.
pub(super) struct Reader<'a> {
    shared: &'a SharedBytes,
    bytes: &'a [u8],
    /// The unread bytes are `bytes[at..]`.
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader from byte `at` of `shared`.
    pub fn new(shared: &'a SharedBytes, at: usize) -> Reader<'a> {
        Reader {
            shared,
            bytes: shared.bytes(),
            at,
        }
    }

    /// Bytes still to come.
    fn remaining(&self) -> usize {
        self.bytes.len().saturating_sub(self.at)
    }

    /// Whether every byte has been read.
    pub fn is_done(&self) -> bool {
        self.remaining() == 0
    }

    /// The next `n` bytes.
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let head = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(head)
    }

    /// Skips [`Writer::pad`]'s zeros.
    pub fn pad(&mut self) -> Option<()> {
        while !self.at.is_multiple_of(4) {
            (self.take(1)?[0] == 0).then_some(())?;
        }
        Some(())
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
        (n.checked_mul(item)? <= self.remaining()).then_some(n)
    }

    /// A length and then that many items of `T`, borrowed or decoded.
    fn array<T: Plain>(&mut self, decode: impl Fn(&[u8]) -> T) -> Option<Buffer<T>> {
        let size = std::mem::size_of::<T>();
        let n = self.len(size)?;
        let out = Buffer::from_shared(self.shared, self.at, n, decode)?;
        self.at += n * size;
        Some(out)
    }

    pub fn u32s(&mut self) -> Option<Buffer<u32>> {
        self.array(|c| words::<4, 1>(c)[0])
    }
    pub fn f32s(&mut self) -> Option<Buffer<f32>> {
        self.array(|c| f32::from_bits(words::<4, 1>(c)[0]))
    }
    pub fn vec3s(&mut self) -> Option<Buffer<Vec3>> {
        self.array(|c| {
            let [x, y, z] = words::<12, 3>(c).map(f32::from_bits);
            Vec3::new(x, y, z)
        })
    }
    pub fn triangles(&mut self) -> Option<Buffer<[u32; 3]>> {
        self.array(words::<12, 3>)
    }
    /// A length and then that many bytes, then [`Reader::pad`].
    pub fn byte_array(&mut self) -> Option<&'a [u8]> {
        let n = self.len(1)?;
        let bytes = self.take(n)?;
        self.pad()?;
        Some(bytes)
    }
    pub fn bools(&mut self) -> Option<Vec<bool>> {
        self.byte_array()?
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
        let bytes = self.take(n * 8)?;
        Some(
            bytes
                .chunks_exact(8)
                .map(|c| {
                    let [a, b] = words::<8, 2>(c);
                    (a, b)
                })
                .collect(),
        )
    }
}

/// The little-endian words of `N` bytes (`N` = 4 `K`; `c` has `N`).
fn words<const N: usize, const K: usize>(c: &[u8]) -> [u32; K] {
    const { assert!(N == 4 * K) };
    std::array::from_fn(|i| {
        u32::from_le_bytes([c[4 * i], c[4 * i + 1], c[4 * i + 2], c[4 * i + 3]])
    })
}
