//! `<constraint>`: `<synchronize>`, `<before>` and `<after>` read into
//! sync points and orders.

use roxmltree::Node;

use super::xml::{cut, parse_at, Reader};
use super::{At, Order, SyncRef, Warning};
use crate::source::FileError;

/// `<constraint>`: each `<synchronize>` puts its syncs on one point (its
/// `ref`, else its first `<sync>`); each `<before ref>` puts its `<sync>`s
/// no later than its `ref`, each `<after ref>` no earlier ([`Order`]).
pub(super) fn constraint(
    r: &Reader,
    node: Node,
    warnings: &mut Vec<Warning>,
    orders: &mut Vec<Order>,
    out: &mut Vec<(String, String, At, (usize, usize))>,
) -> Result<(), FileError> {
    for c in node.children().filter(Node::is_element) {
        let (line, column) = r.at(c.range().start);
        let kind = c.tag_name().name();
        match kind {
            "synchronize" | "before" | "after" => {
                let mut refs = Vec::new();
                if let Some((v, pos)) = r.attr(c, "ref") {
                    refs.push((v, pos));
                }
                for s in c
                    .children()
                    .filter(|s| s.is_element() && s.tag_name().name() == "sync")
                {
                    let (v, pos) = r.attr(s, "ref").ok_or_else(|| {
                        r.error(
                            s.range().start,
                            "ref",
                            format!("<sync> in <{kind}> needs a `ref` such as beh1:stroke"),
                        )
                    })?;
                    refs.push((v, pos));
                }
                let mut parsed = Vec::new();
                for (v, pos) in refs {
                    match parse_at(v).map_err(|m| r.error(pos, "ref", m))? {
                        At::Ref {
                            block: None,
                            behaviour,
                            sync,
                            offset,
                        } => parsed.push((behaviour, sync, offset, pos)),
                        _ => {
                            return Err(r.error(
                                pos,
                                "ref",
                                format!(
                                    "`{}` is not a sync point of this block such as beh1:stroke",
                                    cut(v)
                                ),
                            ))
                        }
                    }
                }
                let Some(((anchor, point, shift, _), rest)) = parsed.split_first() else {
                    return Err(r.error(
                        c.range().start,
                        "",
                        format!("<{kind}> names no sync point"),
                    ));
                };
                if kind != "synchronize" {
                    if r.attr(c, "ref").is_none() {
                        return Err(r.error(
                            c.range().start,
                            "ref",
                            format!("<{kind}> needs a `ref`: the sync point its <sync>s come {kind}"),
                        ));
                    }
                    let at = |b: &String, s: &String, offset: &f64| SyncRef {
                        behaviour: b.clone(),
                        sync: s.clone(),
                        offset: *offset,
                    };
                    let reference = at(anchor, point, shift);
                    for (b, s, off, pos) in rest {
                        let (line, column) = r.at(*pos);
                        let (earlier, later) = if kind == "before" {
                            (at(b, s, off), reference.clone())
                        } else {
                            (reference.clone(), at(b, s, off))
                        };
                        orders.push(Order {
                            earlier,
                            later,
                            line,
                            column,
                        });
                    }
                    continue;
                }
                for (b, s, off, pos) in rest {
                    // b:s + off = anchor:point + shift.
                    out.push((
                        b.clone(),
                        s.clone(),
                        At::Ref {
                            block: None,
                            behaviour: anchor.clone(),
                            sync: point.clone(),
                            offset: shift - off,
                        },
                        r.at(*pos),
                    ));
                }
            }
            other => warnings.push(Warning {
                line,
                column,
                message: format!(
                    "<{other}> in <constraint> skipped: fuzzyface solves <synchronize>, <before> and <after>"
                ),
            }),
        }
    }
    Ok(())
}
