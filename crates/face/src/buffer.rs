//! The face's large arrays, owned or borrowed in place.
//!
//! A built face owns its arrays ([`Vec`]s). A face read back with
//! [`crate::Face::from_shared`] borrows them from the bytes it was given,
//! for example a mapped cache file: the positions, colours, triangles,
//! muscle fields and normal regions (about 8 MB) are then neither copied
//! nor decoded, and the pages of a mapped file cost almost nothing to
//! reach, where fresh memory costs a page fault per 4 KiB.
//!
//! Borrowing needs the bytes in the host's order (little-endian, the
//! file's) and each array's start aligned for its item; otherwise the
//! array is decoded into a [`Vec`], so the face is the same either way.

use std::marker::PhantomData;
use std::sync::Arc;

use glam::Vec3;

/// Bytes that stay where they are for as long as the value lives.
///
/// # Safety
///
/// [`StableBytes::bytes`] returns the same slice (address and length) on
/// every call, and its contents never change while the value is alive.
/// A `Vec<u8>` that is never touched again qualifies; so does a mapped
/// file that nothing truncates or rewrites in place.
pub unsafe trait StableBytes: Send + Sync + 'static {
    fn bytes(&self) -> &[u8];
}

// SAFETY: behind an `Arc` the vector is never changed again, so its
// buffer neither moves nor changes.
unsafe impl StableBytes for Vec<u8> {
    fn bytes(&self) -> &[u8] {
        self
    }
}

// SAFETY: as for `Vec<u8>`.
unsafe impl StableBytes for Box<[u8]> {
    fn bytes(&self) -> &[u8] {
        self
    }
}

/// Shared bytes a face may borrow its arrays from.
pub type SharedBytes = Arc<dyn StableBytes>;

/// Items a [`Buffer`] may borrow from bytes.
///
/// # Safety
///
/// Every bit pattern of `size_of::<Self>()` bytes is a valid `Self`, it
/// has no padding, and its little-endian encoding is the one
/// [`crate::Face::to_bytes`] writes (each `u32`/`f32` word in order).
pub unsafe trait Plain: Copy + Send + Sync + 'static {}
// SAFETY: plain words.
unsafe impl Plain for u32 {}
// SAFETY: every bit pattern is some f32 (NaNs included).
unsafe impl Plain for f32 {}
// SAFETY: `[u32; 3]` is three words in order, no padding.
unsafe impl Plain for [u32; 3] {}
// SAFETY: glam's `Vec3` is `repr(C)` { x, y, z: f32 } (checked below).
unsafe impl Plain for Vec3 {}
const _: () = assert!(std::mem::size_of::<Vec3>() == 12 && std::mem::align_of::<Vec3>() == 4);

/// An array of the face: owned, or borrowed from [`SharedBytes`]. It
/// reads as a slice (`Deref<Target = [T]>`); `to_vec` (the slice's) gives an
/// owned copy.
pub struct Buffer<T: Plain>(Repr<T>);

enum Repr<T> {
    Owned(Vec<T>),
    Shared {
        /// Keeps the bytes `ptr` points into alive.
        _bytes: SharedBytes,
        ptr: *const T,
        len: usize,
        _item: PhantomData<T>,
    },
}

// SAFETY: a shared buffer is a read-only view into bytes that are
// `Send + Sync` and kept alive by the `Arc`; `T: Plain` is `Send + Sync`.
unsafe impl<T: Plain> Send for Buffer<T> {}
// SAFETY: as above; nothing is ever written through `ptr`.
unsafe impl<T: Plain> Sync for Buffer<T> {}

impl<T: Plain> Buffer<T> {
    /// An empty buffer.
    pub const fn new() -> Buffer<T> {
        Buffer(Repr::Owned(Vec::new()))
    }

    /// The `len` items at byte `start` of `bytes`, borrowed if the bytes
    /// there are aligned for `T` and the host is little-endian, else
    /// decoded by `decode` from each item's bytes. `None` if they do not
    /// fit in `bytes`.
    pub(crate) fn from_shared(
        bytes: &SharedBytes,
        start: usize,
        len: usize,
        decode: impl Fn(&[u8]) -> T,
    ) -> Option<Buffer<T>> {
        let size = std::mem::size_of::<T>();
        let all = bytes.bytes();
        let end = len.checked_mul(size)?.checked_add(start)?;
        let raw = all.get(start..end)?;
        let aligned = (raw.as_ptr() as usize).is_multiple_of(std::mem::align_of::<T>());
        if cfg!(target_endian = "little") && aligned {
            return Some(Buffer(Repr::Shared {
                _bytes: Arc::clone(bytes),
                ptr: raw.as_ptr().cast::<T>(),
                len,
                _item: PhantomData,
            }));
        }
        Some(Buffer(Repr::Owned(
            raw.chunks_exact(size).map(decode).collect(),
        )))
    }

    /// The items as a vector to change: an owned buffer's own, a borrowed
    /// one's copied first.
    pub fn make_mut(&mut self) -> &mut Vec<T> {
        if let Repr::Shared { .. } = self.0 {
            self.0 = Repr::Owned(self.to_vec());
        }
        match &mut self.0 {
            Repr::Owned(v) => v,
            Repr::Shared { .. } => unreachable!("made owned above"),
        }
    }

    /// Whether the items are borrowed from shared bytes.
    pub fn is_borrowed(&self) -> bool {
        matches!(self.0, Repr::Shared { .. })
    }
}

impl<T: Plain> std::ops::Deref for Buffer<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        match &self.0 {
            Repr::Owned(v) => v,
            // SAFETY: `ptr` is aligned and points at `len` items inside
            // bytes that `_bytes` keeps alive and unchanged
            // (`StableBytes`); every bit pattern is a valid `T` (`Plain`).
            Repr::Shared { ptr, len, .. } => unsafe { std::slice::from_raw_parts(*ptr, *len) },
        }
    }
}

impl<T: Plain> Default for Buffer<T> {
    fn default() -> Self {
        Buffer::new()
    }
}

impl<T: Plain> From<Vec<T>> for Buffer<T> {
    fn from(v: Vec<T>) -> Self {
        Buffer(Repr::Owned(v))
    }
}

impl<T: Plain> FromIterator<T> for Buffer<T> {
    fn from_iter<I: IntoIterator<Item = T>>(items: I) -> Self {
        Buffer(Repr::Owned(items.into_iter().collect()))
    }
}

impl<T: Plain> Clone for Buffer<T> {
    fn clone(&self) -> Self {
        match &self.0 {
            Repr::Owned(v) => Buffer(Repr::Owned(v.clone())),
            Repr::Shared {
                _bytes, ptr, len, ..
            } => Buffer(Repr::Shared {
                _bytes: Arc::clone(_bytes),
                ptr: *ptr,
                len: *len,
                _item: PhantomData,
            }),
        }
    }
}

impl<T: Plain + std::fmt::Debug> std::fmt::Debug for Buffer<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<T: Plain + PartialEq> PartialEq for Buffer<T> {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl<T: Plain + PartialEq> PartialEq<Vec<T>> for Buffer<T> {
    fn eq(&self, other: &Vec<T>) -> bool {
        **self == **other
    }
}

impl<T: Plain + PartialEq> PartialEq<Buffer<T>> for Vec<T> {
    fn eq(&self, other: &Buffer<T>) -> bool {
        **self == **other
    }
}

impl<'a, T: Plain> IntoIterator for &'a Buffer<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}
