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
    pub(crate) fn new(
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
    pub(crate) fn at(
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
    pub(crate) fn read(path: &Path) -> Result<(String, String), FileError> {
        let file = path.display().to_string();
        match std::fs::read_to_string(path) {
            Ok(text) => Ok((file, text)),
            Err(e) => Err(FileError {
                file,
                line: 0,
                column: 0,
                field: String::new(),
                message: format!("cannot read: {e}"),
            }),
        }
    }
}

/// 1-based line and column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
