//! The face as bytes: decoded, it is the built face to the bit; damaged,
//! it is refused, never a panic.

use face::Face;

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
    other[6] = 2;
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
    let tri_at = tags_at + 8 + vertices + 8;
    let mut bad = bytes.clone();
    bad[tri_at..tri_at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(Face::from_bytes(&bad).is_none());
    assert_eq!(face::BUILD_ID.len(), 16);
}

/// Read from a stream that gives a few bytes at a time (as a pipe or a
/// slow disk may), the face is the same; a stream shorter or longer than
/// the length it was said to have is refused.
#[test]
fn a_face_read_in_pieces_is_the_same() {
    struct Trickle<'a>(&'a [u8]);
    impl std::io::Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            let n = buf.len().min(self.0.len()).min(997);
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }
    let bytes = Face::new().to_bytes();
    let n = bytes.len() as u64;
    let read = Face::read_from(Trickle(&bytes), n).expect("the pieces decode");
    assert_eq!(read.to_bytes(), bytes);
    assert!(Face::read_from(Trickle(&bytes), n + 1).is_none());
    assert!(Face::read_from(Trickle(&bytes), n - 1).is_none());
    assert!(Face::read_from(Trickle(&bytes[..bytes.len() - 5]), n).is_none());
}
