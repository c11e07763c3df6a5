//! Errors in the text files this crate reads (timelines, display rules,
//! viseme tracks), with the place they point at.

use std::fmt;
use std::path::Path;

/// A problem in a file: where it is and what would be valid.
#[derive(Debug, Clone, PartialEq)]
pub struct FileError {
    pub file: String,
    /// 1-based; 0 when the whole file is concerned (e.g. unreadable).
    pub line: usize,
    pub column: usize,
    /// The field, e.g. `key[2].time` (empty when none applies).
    pub field: String,
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        if !self.field.is_empty() {
            write!(f, ": {}", self.field)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for FileError {}

impl FileError {
    /// A problem at `line:column` of `file` (line 0: the whole file), with
    /// no field.
    pub fn new(
        file: impl Into<String>,
        line: usize,
        column: usize,
        message: impl Into<String>,
    ) -> FileError {
        FileError {
            file: file.into(),
            line,
            column,
            field: String::new(),
            message: message.into(),
        }
    }

    /// An error at byte `offset` of `text`.
    pub fn at(
        file: &str,
        text: &str,
        offset: usize,
        field: String,
        message: impl Into<String>,
    ) -> FileError {
        let (line, column) = line_col(text, offset);
        FileError {
            file: file.to_string(),
            line,
            column,
            field,
            message: message.into(),
        }
    }

    /// Reads `path`; returns its name for messages and its text.
    pub fn read(path: &Path) -> Result<(String, String), FileError> {
        let file = path.display().to_string();
        match read_text(path) {
            Ok(text) => Ok((file, text)),
            Err(message) => Err(FileError::new(file, 0, 0, message)),
        }
    }
}

/// The largest text file read (16 MiB): rule tables, FLL files,
/// timelines, display rules and viseme tracks are far smaller, and a file
/// that never ends (a device) must not hang the loader.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// Reads a UTF-8 text file of at most [`MAX_FILE_BYTES`]; the error says
/// why not, without the path.
pub(crate) fn read_text(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!(
            "larger than {} MiB; these files are small text files",
            MAX_FILE_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "not UTF-8 text (byte {} is not valid UTF-8)",
            e.utf8_error().valid_up_to() + 1
        )
    })
}

/// 1-based line and column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// `s` as an error echoes it: whole up to 60 characters, else cut there
/// with its length in bytes.
pub(crate) fn cut(s: &str) -> String {
    match s.char_indices().nth(60) {
        None => s.to_string(),
        Some((end, _)) => format!("{}... ({} bytes)", &s[..end], s.len()),
    }
}
