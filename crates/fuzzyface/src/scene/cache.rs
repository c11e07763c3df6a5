//! The built face, kept on disk between runs: building the rig costs a
//! tenth of a second or more of CPU, reading it back a millisecond or
//! two, so a command that draws one face (`render`, `figures`, `export`,
//! a study's stimuli) mostly reads.
//!
//! The file is mapped, not read: the face borrows its large arrays from
//! the mapping ([`face::Face::from_shared`]), so its 8 MB cost neither a
//! copy nor a page fault per 4 KiB of fresh memory (mapped pages of a
//! file the system has cached arrive many at a time). The file is never
//! changed in place: a face is written to a temporary file that is then
//! renamed over the name, and other builds' files are unlinked, so the
//! bytes of a mapping stay as they were. (Truncating the file by hand
//! while a command has it mapped would end that command with SIGBUS.)
//!
//! The file is `face-ID.bin` (ID: [`face::BUILD_ID`], a hash of the code
//! that builds the face) in `$FUZZYFACE_CACHE`, else
//! `$XDG_CACHE_HOME/fuzzyface`, else `~/.cache/fuzzyface`; faces of other
//! builds there are removed. A missing, damaged or foreign file is
//! rebuilt; a cache that cannot be written is only slower.
//! `FUZZYFACE_CACHE=off` builds every time.

use std::path::PathBuf;

use face::{Face, StableBytes};

/// Largest cache file read (the face is about 10 MB).
const MAX_BYTES: u64 = 256 << 20;

/// Where the face is kept, or `None` to build it every time.
fn dir() -> Option<PathBuf> {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    match var("FUZZYFACE_CACHE") {
        Some(v) if v == "off" => None,
        Some(v) => Some(PathBuf::from(v)),
        None => var("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".cache")))
            .map(|d| d.join("fuzzyface")),
    }
}

/// A mapped cache file.
struct Mapped(memmap2::Mmap);

// SAFETY: a mapping's address and length are fixed, and the file behind
// it is only ever replaced by a rename, never rewritten (module docs).
unsafe impl StableBytes for Mapped {
    fn bytes(&self) -> &[u8] {
        &self.0
    }
}

/// The face: read from the cache, or built (and then kept).
pub fn face() -> Face {
    let Some(dir) = dir() else {
        return Face::new();
    };
    let name = format!("face-{}.bin", face::BUILD_ID);
    let path = dir.join(&name);
    let read = std::fs::File::open(&path).ok().and_then(|f| {
        let meta = f.metadata().ok()?;
        (meta.is_file() && meta.len() <= MAX_BYTES).then_some(())?;
        // SAFETY: the file is never changed in place (see the module
        // docs), so the mapped bytes stay as they are while mapped.
        let map = unsafe { memmap2::Mmap::map(&f) }.ok()?;
        Face::from_shared(std::sync::Arc::new(Mapped(map)))
    });
    if let Some(face) = read {
        return face;
    }
    let face = Face::new();
    if std::fs::create_dir_all(&dir).is_ok()
        && crate::io::write_bytes(&path, &face.to_bytes()).is_ok()
    {
        // Faces of other builds will not be read again.
        if let Ok(entries) = std::fs::read_dir(&dir) {
            for e in entries.flatten() {
                let other = e.file_name().to_string_lossy().into_owned();
                if other != name && other.starts_with("face-") && other.ends_with(".bin") {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
    face
}
