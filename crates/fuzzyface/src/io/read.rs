//! Files read whole, with a cap: a device such as `/dev/zero`, or a file
//! far larger than its kind ever is, is an error naming the file instead
//! of a read that fills the memory.

use std::io::Read;
use std::path::Path;

use anyhow::{bail, Context, Result};

/// The bytes of `path`, at most `limit`; `what` names the kind of file
/// in the error (`an avatar`).
pub fn read_capped(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    let meta = file
        .metadata()
        .with_context(|| format!("cannot read {}", path.display()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let kind = meta.file_type();
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            bail!(
                "{} is a device, not a file; {what} is a file",
                path.display()
            );
        }
    }
    if meta.is_file() && meta.len() > limit {
        bail!(
            "{} is {} MiB, more than the {} MiB {what} may be",
            path.display(),
            meta.len() >> 20,
            limit >> 20
        );
    }
    // Sized once for a regular file (no regrowing and copying).
    let mut bytes = Vec::with_capacity(if meta.is_file() {
        usize::try_from(meta.len().min(limit) + 1).unwrap_or(0)
    } else {
        0
    });
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("cannot read {}", path.display()))?;
    if bytes.len() as u64 > limit {
        bail!(
            "{} is larger than {} MiB, more than {what} may be",
            path.display(),
            limit >> 20
        );
    }
    Ok(bytes)
}

/// [`read_capped`] of a UTF-8 text file.
pub fn read_text_capped(path: &Path, limit: u64, what: &str) -> Result<String> {
    String::from_utf8(read_capped(path, limit, what)?).map_err(|e| {
        anyhow::anyhow!(
            "{}: not UTF-8 text (byte {} is not valid UTF-8)",
            path.display(),
            e.utf8_error().valid_up_to() + 1
        )
    })
}
