//! The reader's tools: a place in the text as line and column, attributes
//! read and checked with errors that name them, and sync references.

use roxmltree::{Document, Node};

use super::At;
use crate::source::FileError;

pub(super) struct Reader<'a> {
    pub(super) doc: &'a Document<'a>,
    pub(super) file: &'a str,
}

impl Reader<'_> {
    pub(super) fn at(&self, pos: usize) -> (usize, usize) {
        let p = self.doc.text_pos_at(pos);
        (p.row as usize, p.col as usize)
    }

    pub(super) fn error(&self, pos: usize, field: &str, message: String) -> FileError {
        let (line, column) = self.at(pos);
        FileError {
            file: self.file.to_string(),
            line,
            column,
            field: field.to_string(),
            message,
        }
    }

    /// An attribute's value and where it is.
    pub(super) fn attr<'n>(&self, node: Node<'n, 'n>, name: &str) -> Option<(&'n str, usize)> {
        node.attributes()
            .find(|a| a.name() == name && a.namespace().is_none())
            .map(|a| (a.value(), a.range().start))
    }

    pub(super) fn number(
        &self,
        node: Node,
        name: &str,
        default: f64,
        lo: f64,
        hi: f64,
    ) -> Result<f64, FileError> {
        let Some((v, pos)) = self.attr(node, name) else {
            return Ok(default);
        };
        match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() && (lo..=hi).contains(&x) => Ok(x),
            _ => Err(self.error(
                pos,
                name,
                format!("`{}` is not a number from {lo} to {hi}", cut(v)),
            )),
        }
    }

    pub(super) fn text<'n>(
        &self,
        node: Node<'n, 'n>,
        name: &str,
        what: &str,
    ) -> Result<&'n str, FileError> {
        match self.attr(node, name) {
            Some((v, _)) if !v.trim().is_empty() => Ok(v.trim()),
            Some((_, pos)) => Err(self.error(pos, name, format!("is empty; it names {what}"))),
            None => Err(self.error(
                node.range().start,
                name,
                format!(
                    "<{}> needs {} `{name}` attribute: {what}",
                    node.tag_name().name(),
                    if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
                        "an"
                    } else {
                        "a"
                    }
                ),
            )),
        }
    }
}

pub(super) use crate::source::cut;

/// A sync reference: `1.5`, `id:sync`, `id:sync+1.5`, `id:sync-0.3`, or
/// `block:id:sync` with the same offsets.
pub(super) fn parse_at(s: &str) -> Result<At, String> {
    let s = s.trim();
    if let Ok(t) = s.parse::<f64>() {
        return if t.is_finite() && t >= 0.0 {
            Ok(At::Time(t))
        } else {
            Err(format!("`{s}` is not a time in seconds >= 0"))
        };
    }
    let (path, offset) = match s.rfind(['+', '-']) {
        Some(k) if k > 0 => {
            let off = s[k..].trim();
            match off.parse::<f64>() {
                Ok(x) if x.is_finite() => (s[..k].trim(), x),
                _ => {
                    return Err(format!(
                        "`{off}` in `{s}` is not an offset in seconds such as +1.5 or -0.3"
                    ))
                }
            }
        }
        _ => (s, 0.0),
    };
    let parts: Vec<&str> = path.split(':').map(str::trim).collect();
    let ok = |p: &&str| !p.is_empty();
    match parts.as_slice() {
        [b, s] if ok(b) && ok(s) => Ok(At::Ref {
            block: None,
            behaviour: b.to_string(),
            sync: s.to_string(),
            offset,
        }),
        [k, b, s] if ok(k) && ok(b) && ok(s) => Ok(At::Ref {
            block: Some(k.to_string()),
            behaviour: b.to_string(),
            sync: s.to_string(),
            offset,
        }),
        _ => Err(format!(
            "`{}` is neither a time nor a sync reference (id:sync, id:sync+1.5, block:id:sync)",
            cut(s)
        )),
    }
}
