//! The face as bytes: decoded, it is the built face to the bit; damaged,
//! it is refused, never a panic.

use face::{Face, Muscle, Side, StableBytes};

#[test]
fn a_face_read_back_is_the_face_built() {
    let built = Face::new();
    let bytes = built.to_bytes();
    let read = Face::from_bytes(&bytes).expect("the bytes decode");
    assert!(read == built, "the decoded face differs from the built one");
    assert_eq!(read.to_bytes(), bytes);
    // Damaged: cut anywhere, another magic, a byte past the end, a huge
    // length.
    for cut in [
        0,
        7,
        8,
        100,
        bytes.len() / 3,
        bytes.len() / 2,
        bytes.len() - 1,
    ] {
        assert!(Face::from_bytes(&bytes[..cut]).is_none(), "cut at {cut}");
    }
    let mut other = bytes.clone();
    other[6] = 1; // the format before byte arrays were padded

    assert!(Face::from_bytes(&other).is_none());
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(Face::from_bytes(&longer).is_none());
    let mut huge = bytes.clone();
    huge[8..16].copy_from_slice(&u64::MAX.to_le_bytes());
    assert!(Face::from_bytes(&huge).is_none());
    // An index out of range (the first triangle's first vertex).
    let vertices = u64::from_le_bytes(bytes[8..16].try_into().unwrap()) as usize;
    let tags_at = 8 + 8 + vertices * 12 + 8 + vertices * 12;
    let tri_at = tags_at + 8 + vertices.next_multiple_of(4) + 8;
    let mut bad = bytes.clone();
    bad[tri_at..tri_at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(Face::from_bytes(&bad).is_none());
    // The tags' padding is zeros; anything else is refused.
    assert!(!vertices.is_multiple_of(4), "this face's tags need padding");
    let mut bad = bytes.clone();
    bad[tags_at + 8 + vertices] = 1;
    assert!(Face::from_bytes(&bad).is_none());
    assert_eq!(face::BUILD_ID.len(), 16);
}

/// Read from shared bytes, the face borrows its large arrays in place
/// (no copy) and is the same face; from bytes one off the alignment its
/// words need, it decodes them instead, and is still the same face.
#[test]
fn a_face_read_from_shared_bytes_borrows_its_arrays() {
    let built = Face::new();
    let bytes = built.to_bytes();
    let shared = Face::from_shared(std::sync::Arc::new(bytes.clone())).expect("decodes");
    assert!(shared.mesh().positions.is_borrowed());
    assert!(shared.mesh().triangles.is_borrowed());
    assert!(shared
        .field(Muscle::ZygomaticMajor, Side::Left)
        .displacements
        .is_borrowed());
    assert!(!built.mesh().positions.is_borrowed());
    assert!(shared == built);
    assert_eq!(shared.to_bytes(), bytes);
    // The same bytes one byte into a buffer: no word is aligned.
    struct Skewed(Vec<u8>);
    // SAFETY: the vector is never changed after construction.
    unsafe impl face::StableBytes for Skewed {
        fn bytes(&self) -> &[u8] {
            &self.0[1..]
        }
    }
    let mut skewed = vec![0u8];
    skewed.extend_from_slice(&bytes);
    let skewed = Skewed(skewed);
    let aligned_at_one = (skewed.bytes().as_ptr() as usize).is_multiple_of(4);
    let copied = Face::from_shared(std::sync::Arc::new(skewed)).expect("decodes");
    assert_eq!(copied.mesh().positions.is_borrowed(), aligned_at_one);
    assert!(copied == built);
    // A clone shares the bytes; changing a borrowed array copies it first.
    let mut field = shared.field(Muscle::ZygomaticMajor, Side::Left).clone();
    assert!(field.displacements.is_borrowed());
    field.displacements.make_mut()[0] += glam::Vec3::X;
    assert!(!field.displacements.is_borrowed());
    assert_ne!(field, *shared.field(Muscle::ZygomaticMajor, Side::Left));
}
