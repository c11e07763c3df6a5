//! The reader: XML (roxmltree, which keeps every node's place in the text)
//! to a [`Block`]. Errors carry the line and column of the element or
//! attribute at fault and say what would be valid.

use roxmltree::{Document, Node};

use super::xml::{cut, parse_at, Reader};
use super::{At, Behaviour, Block, Composition, Kind, Warning, SYNC_POINTS};
use crate::source::FileError;

/// BML 1.0's namespace.
pub const BML_NAMESPACE: &str = "http://www.bml-initiative.org/bml/bml-1.0";
/// fuzzyface's extension namespace (`<ff:emotion>`).
pub const FF_NAMESPACE: &str = "urn:fuzzyface:bml";

/// Largest block read, in bytes.
pub const MAX_BLOCK_BYTES: usize = 4 << 20;
/// Most behaviours in one block.
const MAX_BEHAVIOURS: usize = 10_000;
/// Most `<ff:target>`s in one block.
const MAX_TARGETS: usize = 1_000;

/// The sync points each element names (face ones say attackPeak).
fn sync_names(element: &str) -> &'static [&'static str] {
    match element {
        "faceLexeme" | "faceFacs" | "ff:emotion" | "emotion" => {
            &["start", "attackPeak", "relax", "end"]
        }
        "gaze" => &["start", "ready", "relax", "end"],
        "head" => &SYNC_POINTS,
        _ => &["start", "end"],
    }
}

pub(super) fn parse(text: &str, file: &str) -> Result<Block, FileError> {
    if text.len() > MAX_BLOCK_BYTES {
        return Err(FileError::new(
            file,
            0,
            0,
            format!(
                "is {} bytes, more than the {MAX_BLOCK_BYTES} a block may be",
                text.len()
            ),
        ));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        FileError::new(
            file,
            p.row as usize,
            p.col as usize,
            format!("not XML: {e}"),
        )
    })?;
    let r = Reader { doc: &doc, file };
    let top = doc.root_element();
    // Greta's FML-APML: a <bml> block and an <fml> part with <emotion>s.
    let (root, fml) = if top.tag_name().name() == "fml-apml" {
        let part = |name: &str| {
            top.children()
                .find(|c| c.is_element() && c.tag_name().name() == name)
        };
        let bml = part("bml").ok_or_else(|| {
            r.error(
                top.range().start,
                "",
                "an <fml-apml> document holds a <bml> block; there is none".into(),
            )
        })?;
        (bml, part("fml"))
    } else {
        (top, None)
    };
    if root.tag_name().name() != "bml" {
        return Err(r.error(
            root.range().start,
            "",
            format!(
                "the root element is <{}>; a BML block is <bml>",
                root.tag_name().name()
            ),
        ));
    }
    if let Some(ns) = root.tag_name().namespace() {
        if ns != BML_NAMESPACE {
            return Err(r.error(
                root.range().start,
                "xmlns",
                format!("<bml> is in the namespace `{ns}`; BML 1.0's is `{BML_NAMESPACE}`"),
            ));
        }
    }
    let id = r
        .text(root, "id", "the block (every block has one)")?
        .to_string();
    let composition = match r.attr(root, "composition") {
        None => Composition::Merge,
        Some((v, pos)) => match v.trim().to_ascii_uppercase().as_str() {
            "MERGE" => Composition::Merge,
            "APPEND" => Composition::Append,
            "REPLACE" => Composition::Replace,
            _ => {
                return Err(r.error(
                    pos,
                    "composition",
                    format!("`{}` is not MERGE, APPEND or REPLACE", cut(v)),
                ))
            }
        },
    };
    let mut block = Block {
        id,
        character_id: r.attr(root, "characterId").map(|(v, _)| v.to_string()),
        composition,
        behaviours: Vec::new(),
        orders: Vec::new(),
        targets: Vec::new(),
        warnings: Vec::new(),
        file: file.to_string(),
    };
    // `<synchronize>` in constraints: (behaviour, sync, where, its place).
    let mut syncs_from_constraints: Vec<(String, String, At, (usize, usize))> = Vec::new();
    let fml_nodes = fml.into_iter().flat_map(|f| f.children());
    for node in root.children().chain(fml_nodes).filter(Node::is_element) {
        if block.behaviours.len() >= MAX_BEHAVIOURS {
            return Err(r.error(
                node.range().start,
                "",
                format!("more than {MAX_BEHAVIOURS} behaviours in one block"),
            ));
        }
        let (line, column) = r.at(node.range().start);
        let local = node.tag_name().name();
        let element = match node.tag_name().namespace() {
            Some(FF_NAMESPACE) => format!("ff:{local}"),
            Some(BML_NAMESPACE) | None => local.to_string(),
            Some(other) => {
                block.warnings.push(Warning {
                    line,
                    column,
                    message: format!("<{local}> of the namespace `{other}` skipped: fuzzyface knows BML 1.0's and `{FF_NAMESPACE}`"),
                });
                continue;
            }
        };
        let kind = match element.as_str() {
            "faceLexeme" | "faceShift" => {
                let lexeme = r
                    .text(node, "lexeme", "the face lexeme (e.g. RAISE_BROWS)")?
                    .to_string();
                let amount = r.number(node, "amount", 0.5, 0.0, 1.0)?;
                if element == "faceLexeme" {
                    Kind::FaceLexeme { lexeme, amount }
                } else {
                    Kind::FaceShift { lexeme, amount }
                }
            }
            "faceFacs" => {
                let (v, pos) = r.attr(node, "au").ok_or_else(|| {
                    r.error(
                        node.range().start,
                        "au",
                        "<faceFacs> needs an `au` attribute: the action unit's number (e.g. 12)"
                            .into(),
                    )
                })?;
                let au = v.trim().parse::<u32>().map_err(|_| {
                    r.error(
                        pos,
                        "au",
                        format!("`{}` is not an action unit's number such as 12", cut(v)),
                    )
                })?;
                let side = r
                    .attr(node, "side")
                    .map_or("BOTH", |a| a.0)
                    .to_ascii_uppercase();
                if !["BOTH", "LEFT", "RIGHT"].contains(&side.as_str()) {
                    let pos = r.attr(node, "side").map_or(node.range().start, |a| a.1);
                    return Err(r.error(
                        pos,
                        "side",
                        format!("`{side}` is not BOTH, LEFT or RIGHT"),
                    ));
                }
                Kind::FaceFacs {
                    au,
                    side,
                    amount: r.number(node, "amount", 0.5, 0.0, 1.0)?,
                }
            }
            "gaze" | "gazeShift" => {
                let target = r.text(node, "target", "what the eyes go to")?.to_string();
                let influence = r
                    .attr(node, "influence")
                    .map_or("EYES", |a| a.0)
                    .to_string();
                if element == "gaze" {
                    Kind::Gaze { target, influence }
                } else {
                    Kind::GazeShift { target, influence }
                }
            }
            "head" => {
                let repetition = r.number(node, "repetition", 1.0, 1.0, 100.0)?;
                Kind::Head {
                    lexeme: r
                        .text(node, "lexeme", "the head movement (e.g. NOD, SHAKE)")?
                        .to_string(),
                    repetition: repetition.round() as u32,
                    amount: r.number(node, "amount", 0.5, 0.0, 1.0)?,
                }
            }
            "headDirectionShift" => Kind::HeadDirectionShift {
                lexeme: r
                    .text(node, "target", "where the head turns to")?
                    .to_string(),
            },
            "speech" => speech(&r, node)?,
            "wait" => Kind::Wait {
                duration: match r.attr(node, "duration") {
                    None => None,
                    Some(_) => Some(r.number(node, "duration", 0.0, 0.0, 3600.0)?),
                },
            },
            // A named gaze and head target of this block (an extension).
            "ff:target" => {
                if block.targets.len() >= MAX_TARGETS {
                    return Err(r.error(
                        node.range().start,
                        "",
                        format!("more than {MAX_TARGETS} targets in one block"),
                    ));
                }
                let name = r
                    .text(node, "id", "the target's name, e.g. door")?
                    .to_string();
                if crate::GAZE_TARGETS
                    .iter()
                    .any(|g| g.0.eq_ignore_ascii_case(&name))
                    || block
                        .targets
                        .iter()
                        .any(|t| t.0.eq_ignore_ascii_case(&name))
                {
                    return Err(r.error(node.range().start, "id", format!("the target `{}` is declared already (the built-in ones are interlocutor, ahead, left, right, up, down, ...)", cut(&name))));
                }
                let yaw = r.number(node, "yaw", 0.0, -90.0, 90.0)?;
                let pitch = r.number(node, "pitch", 0.0, -60.0, 60.0)?;
                block.targets.push((name, yaw, pitch));
                continue;
            }
            "constraint" => {
                super::constraint::constraint(
                    &r,
                    node,
                    &mut block.warnings,
                    &mut block.orders,
                    &mut syncs_from_constraints,
                )?;
                continue;
            }
            // FML-APML's emotion (Greta) names it by `type`.
            "emotion" | "ff:emotion" => Kind::Emotion {
                name: r
                    .text(
                        node,
                        if element == "emotion" { "type" } else { "name" },
                        "the emotion (e.g. anger)",
                    )?
                    .to_string(),
                intensity: r.number(node, "intensity", 1.0, 0.0, 1.0)?,
            },
            _ => {
                block.warnings.push(Warning {
                    line,
                    column,
                    message: format!(
                        "<{element}> skipped: fuzzyface realizes the face, gaze, head and speech"
                    ),
                });
                continue;
            }
        };
        let id = r
            .text(node, "id", "the behaviour (every behaviour has one)")?
            .to_string();
        if block.behaviours.iter().any(|b| b.id == id) {
            let pos = r.attr(node, "id").map_or(node.range().start, |a| a.1);
            return Err(r.error(
                pos,
                "id",
                format!("`{id}` is the id of an earlier behaviour too"),
            ));
        }
        let names = sync_names(&element);
        let mut syncs = Vec::new();
        for a in node.attributes().filter(|a| a.namespace().is_none()) {
            let is_sync = SYNC_POINTS.contains(&a.name()) || a.name() == "attackPeak";
            if !is_sync {
                continue;
            }
            if !names.contains(&a.name()) {
                return Err(r.error(
                    a.range().start,
                    a.name(),
                    format!(
                        "<{element}> has no sync point `{}`; it has {}",
                        a.name(),
                        names.join(", ")
                    ),
                ));
            }
            let at = parse_at(a.value()).map_err(|m| r.error(a.range().start, a.name(), m))?;
            syncs.push((a.name().to_string(), at, r.at(a.range().start)));
        }
        block.behaviours.push(Behaviour {
            id,
            element,
            kind,
            syncs,
            line,
            column,
        });
    }
    for (id, sync, at, pos) in syncs_from_constraints {
        let err = |m: String| FileError {
            file: file.to_string(),
            line: pos.0,
            column: pos.1,
            field: "ref".into(),
            message: m,
        };
        let Some(b) = block.behaviours.iter_mut().find(|b| b.id == id) else {
            return Err(err(format!(
                "`{id}:{sync}`: `{id}` is no behaviour of this block"
            )));
        };
        if b.syncs.iter().any(|s| s.0 == sync) {
            return Err(err(format!("`{id}:{sync}` is placed by an attribute of `{id}` and by this constraint; keep one")));
        }
        let names = sync_names(&b.element);
        if !names.contains(&sync.as_str()) {
            return Err(err(format!(
                "`{id}` (<{}>) has no sync point `{sync}`; it has {}",
                b.element,
                names.join(", ")
            )));
        }
        b.syncs.push((sync, at, pos));
    }
    // The sync points themselves are checked where the orders are solved.
    for o in &block.orders {
        for p in [&o.earlier, &o.later] {
            if !block.behaviours.iter().any(|b| b.id == p.behaviour) {
                return Err(FileError {
                    file: file.to_string(),
                    line: o.line,
                    column: o.column,
                    field: "ref".into(),
                    message: format!(
                        "`{}:{}`: `{}` is no behaviour of this block",
                        p.behaviour, p.sync, p.behaviour
                    ),
                });
            }
        }
    }
    Ok(block)
}

/// `<speech><text>Hello <sync id="s1"/>world</text></speech>`: the text,
/// and each marker with the text before it.
fn speech(r: &Reader, node: Node) -> Result<Kind, FileError> {
    let Some(text_node) = node
        .children()
        .find(|c| c.is_element() && c.tag_name().name() == "text")
    else {
        return Err(r.error(
            node.range().start,
            "text",
            "<speech> needs a <text> child with what is said".into(),
        ));
    };
    let (mut text, mut markers) = (String::new(), Vec::new());
    for c in text_node.children() {
        if c.is_text() {
            text.push_str(c.text().unwrap_or(""));
        } else if c.is_element() && c.tag_name().name() == "sync" {
            let id = r.text(c, "id", "the sync point, for references such as speech1:ID")?;
            if markers.iter().any(|(m, _): &(String, String)| m == id) {
                return Err(r.error(
                    c.range().start,
                    "id",
                    format!("`{id}` marks two places of the text"),
                ));
            }
            markers.push((id.to_string(), text.clone()));
        }
    }
    if !text.chars().any(|c| c.is_ascii_alphabetic()) {
        return Err(r.error(
            text_node.range().start,
            "text",
            "has no letters to say".into(),
        ));
    }
    Ok(Kind::Speech { text, markers })
}
