//! The study file (TOML): the faces to show, their answer options and
//! intended answers, and the study-wide settings. `fuzzyface study init`
//! writes the paper's study ([`PAPER_STUDY`]).
//!
//! Errors name the file, the line and column, and the field
//! (`study.toml:12:9: item[2].intended: ...`).

use std::ops::Range;
use std::path::{Path, PathBuf};

use expression::{Emotion, Esv, FileError};
use serde::Deserialize;
use toml::Spanned;

use crate::scene::draw::View;

/// The largest number of items, and of options per item.
pub const MAX_ITEMS: usize = 500;
pub const MAX_OPTIONS: usize = 12;

/// A parsed, checked study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub title: String,
    pub instructions: String,
    /// Shown with an "I agree" button before the first face; empty: none.
    pub consent: String,
    pub thanks: String,
    /// Item order per participant: shuffled with a seed drawn from this
    /// and the participant's number (and recorded), or file order.
    pub randomize: bool,
    pub seed: u64,
    /// Whether a participant may change an answer once given.
    pub allow_changes: bool,
    /// Ask for an intensity rating from 1 to 7 with each answer.
    pub rating: bool,
    /// Offer a free-text comment with each answer.
    pub comment: bool,
    /// The rule directory for ESV items (relative paths: to the study
    /// file), as `--rules`; none: the embedded tables.
    pub rules: Option<PathBuf>,
    pub strict_paper: bool,
    pub view: View,
    pub size: u32,
    pub items: Vec<Item>,
}

/// One face and its question.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// Letters, digits and `-_+.`; unique in the study.
    pub id: String,
    pub question: String,
    pub options: Vec<String>,
    pub intended: String,
    pub stimulus: Stimulus,
}

/// What an item shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Stimulus {
    /// Rendered by fuzzyface with the study's rules, view and size.
    Esv(Esv),
    /// A PNG file (relative paths: to the study file).
    Image(PathBuf),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    title: Option<String>,
    instructions: Option<String>,
    consent: Option<String>,
    thanks: Option<String>,
    randomize: Option<bool>,
    seed: Option<Spanned<i64>>,
    allow_changes: Option<bool>,
    rating: Option<bool>,
    comment: Option<bool>,
    rules: Option<String>,
    strict_paper: Option<bool>,
    view: Option<Spanned<String>>,
    size: Option<Spanned<i64>>,
    question: Option<String>,
    /// The options of every item that gives none.
    options: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    item: Vec<Spanned<RawItem>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawItem {
    id: Spanned<String>,
    question: Option<String>,
    options: Option<Spanned<Vec<Spanned<String>>>>,
    intended: Spanned<String>,
    esv: Option<Spanned<RawEsv>>,
    image: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEsv {
    sadness: Option<Spanned<f64>>,
    happiness: Option<Spanned<f64>>,
    anger: Option<Spanned<f64>>,
    fear: Option<Spanned<f64>>,
    disgust: Option<Spanned<f64>>,
    surprise: Option<Spanned<f64>>,
}

struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> FileError {
        FileError::at(self.file, self.text, span.start, field.into(), message)
    }
}

/// Whether `s` can be an item id (it appears in URLs and CSV files).
pub fn is_item_id(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 64
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_+.".contains(c))
}

impl Study {
    /// Reads and checks a study file.
    pub fn load(path: &Path) -> Result<Study, FileError> {
        let (file, text) = FileError::read(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Study::parse(&text, &file, base)
    }

    /// Parses study text; `file` names it in errors, relative paths are
    /// taken from `base`.
    pub fn parse(text: &str, file: &str, base: &Path) -> Result<Study, FileError> {
        let cx = Ctx { file, text };
        let raw: Raw = toml::from_str(text).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            cx.err(span, "", e.message().trim().to_string())
        })?;
        let view = match &raw.view {
            None => View::Front,
            Some(v) => {
                crate::params::view(v.get_ref()).map_err(|e| cx.err(v.span(), "view", e.0))?
            }
        };
        // The faces are drawn supersampled, so the largest size is the
        // renderer's largest over the supersampling (4096 / 3 = 1365).
        let largest = crate::params::SIZE.end() / crate::params::RENDER_SUPERSAMPLE;
        let size = match &raw.size {
            None => 384,
            Some(s) => u32::try_from(*s.get_ref())
                .ok()
                .filter(|n| (*crate::params::SIZE.start()..=largest).contains(n))
                .ok_or_else(|| {
                    cx.err(
                        s.span(),
                        "size",
                        format!(
                            "expected a pixel size from {} to {largest}, found {}",
                            crate::params::SIZE.start(),
                            s.get_ref()
                        ),
                    )
                })?,
        };
        let seed = match &raw.seed {
            None => 2001,
            Some(s) => u64::try_from(*s.get_ref()).map_err(|_| {
                cx.err(
                    s.span(),
                    "seed",
                    format!("expected a whole number >= 0, found {}", s.get_ref()),
                )
            })?,
        };
        let defaults = match &raw.options {
            Some(o) => Some(options(&cx, o, "options")?),
            None => None,
        };
        if raw.item.is_empty() {
            return Err(FileError::new(
                file,
                0,
                0,
                "the study has no items; add at least one [[item]] with an id, options, an intended answer and an esv or an image",
            ));
        }
        if raw.item.len() > MAX_ITEMS {
            let span = raw.item[MAX_ITEMS].span();
            return Err(cx.err(
                span,
                format!("item[{MAX_ITEMS}]"),
                format!("more than {MAX_ITEMS} items"),
            ));
        }
        let question = raw
            .question
            .unwrap_or_else(|| "Which emotion does this face show?".into());
        let mut items: Vec<Item> = Vec::with_capacity(raw.item.len());
        for (k, spanned) in raw.item.iter().enumerate() {
            let it = spanned.get_ref();
            let field = |f: &str| format!("item[{k}].{f}");
            let id = it.id.get_ref().trim().to_string();
            if !is_item_id(&id) {
                return Err(cx.err(
                    it.id.span(),
                    field("id"),
                    format!("`{id}` is not an item id; use 1 to 64 letters, digits and - _ + ."),
                ));
            }
            if let Some(j) = items.iter().position(|i| i.id == id) {
                return Err(cx.err(
                    it.id.span(),
                    field("id"),
                    format!("`{id}` is already the id of item[{j}]; ids must be unique"),
                ));
            }
            let opts = match (&it.options, &defaults) {
                (Some(o), _) => options(&cx, o, &field("options"))?,
                (None, Some(d)) => d.clone(),
                (None, None) => {
                    return Err(cx.err(
                        spanned.span(),
                        field("options"),
                        "no answer options; give `options = [...]` here or for the whole study at the top",
                    ))
                }
            };
            let intended = it.intended.get_ref().trim().to_string();
            if !opts.contains(&intended) {
                return Err(cx.err(
                    it.intended.span(),
                    field("intended"),
                    format!(
                        "`{intended}` is not one of the item's options: {}",
                        opts.join(", ")
                    ),
                ));
            }
            let stimulus = match (&it.esv, &it.image) {
                (Some(e), None) => Stimulus::Esv(esv(&cx, e, &field("esv"))?),
                (None, Some(p)) => {
                    let path = base.join(p.get_ref());
                    check_png(&path).map_err(|m| cx.err(p.span(), field("image"), m))?;
                    Stimulus::Image(path)
                }
                (Some(_), Some(p)) => {
                    return Err(cx.err(p.span(), field("image"), "an item shows an esv or an image, not both"))
                }
                (None, None) => {
                    return Err(cx.err(
                        spanned.span(),
                        field("esv"),
                        "the item shows nothing; give `esv = { anger = 0.9 }` (rendered with the study's rules) or `image = \"face.png\"`",
                    ))
                }
            };
            items.push(Item {
                id,
                question: it.question.clone().unwrap_or_else(|| question.clone()),
                options: opts,
                intended,
                stimulus,
            });
        }
        Ok(Study {
            title: raw.title.unwrap_or_else(|| "Facial expressions".into()),
            instructions: raw.instructions.unwrap_or_default(),
            consent: raw.consent.unwrap_or_default(),
            thanks: raw
                .thanks
                .unwrap_or_else(|| "Thank you. Your answers are saved.".into()),
            randomize: raw.randomize.unwrap_or(true),
            seed,
            allow_changes: raw.allow_changes.unwrap_or(false),
            rating: raw.rating.unwrap_or(false),
            comment: raw.comment.unwrap_or(false),
            rules: raw.rules.map(|r| base.join(r)),
            strict_paper: raw.strict_paper.unwrap_or(false),
            view,
            size,
            items,
        })
    }
}

fn options(
    cx: &Ctx,
    o: &Spanned<Vec<Spanned<String>>>,
    field: &str,
) -> Result<Vec<String>, FileError> {
    let list = o.get_ref();
    if list.len() < 2 || list.len() > MAX_OPTIONS {
        return Err(cx.err(
            o.span(),
            field,
            format!("{} option(s); an item has 2 to {MAX_OPTIONS}", list.len()),
        ));
    }
    let mut out: Vec<String> = Vec::with_capacity(list.len());
    for (k, s) in list.iter().enumerate() {
        let v = s.get_ref().trim().to_string();
        if v.is_empty() || v.len() > 80 || v.contains(['\n', '\r', '\t']) {
            return Err(cx.err(
                s.span(),
                format!("{field}[{k}]"),
                "an option is 1 to 80 characters on one line",
            ));
        }
        if out.contains(&v) {
            return Err(cx.err(
                s.span(),
                format!("{field}[{k}]"),
                format!("`{v}` is given twice"),
            ));
        }
        out.push(v);
    }
    Ok(out)
}

fn esv(cx: &Ctx, e: &Spanned<RawEsv>, field: &str) -> Result<Esv, FileError> {
    let r = e.get_ref();
    let fields = [
        &r.sadness,
        &r.happiness,
        &r.anger,
        &r.fear,
        &r.disgust,
        &r.surprise,
    ];
    let mut esv = Esv::NEUTRAL;
    for (emotion, v) in Emotion::ALL.into_iter().zip(fields) {
        if let Some(v) = v {
            let x = *v.get_ref();
            esv = esv.with(emotion, x).map_err(|_| {
                cx.err(
                    v.span(),
                    format!("{field}.{emotion}"),
                    format!("{x} is out of range; an intensity is in [0, 1]"),
                )
            })?;
        }
    }
    Ok(esv)
}

/// Checks that `path` is a readable PNG file.
fn check_png(path: &Path) -> Result<(), String> {
    use std::io::Read;
    let mut head = [0u8; 8];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if head != *b"\x89PNG\r\n\x1a\n" {
        return Err(format!(
            "{} is not a PNG file; images must be PNG",
            path.display()
        ));
    }
    Ok(())
}

/// The paper's study, as `fuzzyface study init` writes it: the seven faces
/// of Figure 5 (Table 4) and the anger + disgust blend of Figure 7 with
/// the seven answers the paper offered.
pub const PAPER_STUDY: &str = r#"# A recognition study: fuzzyface study serve study.toml --db study.sqlite
#
# The default is the study of Bui, Heylen, Poel and Nijholt (2001): 20
# people named the emotion of each face of Figure 5 (Table 4), then chose
# one of seven answers for the anger + disgust blend of Figure 7.
# Faces given as an ESV are rendered by fuzzyface with the rules, view and
# size below, so a changed rule base gives new stimuli; `image = "x.png"`
# shows a picture instead.

title = "Which emotion does this face show?"
instructions = """
You will see 8 faces, one at a time. For each face, choose the answer that
fits it best. There are no right or wrong answers; go with your first
impression. It takes about two minutes."""
consent = """
Your answers are stored without your name or any other detail about you,
and are used only to evaluate these faces. You may stop at any time."""
thanks = "Thank you! Your answers are saved. You may close this page."

randomize = true       # each participant sees the items in their own order (seeded, recorded)
seed = 2001
allow_changes = false  # an answer, once given, is final
rating = false         # true: also ask how intense the expression is (1-7)
comment = false        # true: offer a free-text comment with each answer

# rules = "my-rules"   # a rule directory, as --rules (default: the embedded tables)
strict_paper = false
view = "front"         # or "three-quarter"
size = 384

question = "Which emotion does this face show?"
options = ["neutral", "sadness", "happiness", "anger", "fear", "disgust", "surprise"]

[[item]]
id = "neutral"
intended = "neutral"
esv = {}

[[item]]
id = "sadness"
intended = "sadness"
esv = { sadness = 0.9 }

[[item]]
id = "happiness"
intended = "happiness"
esv = { happiness = 0.9 }

[[item]]
id = "anger"
intended = "anger"
esv = { anger = 0.9 }

[[item]]
id = "fear"
intended = "fear"
esv = { fear = 0.9 }

[[item]]
id = "disgust"
intended = "disgust"
esv = { disgust = 0.9 }

[[item]]
id = "surprise"
intended = "surprise"
esv = { surprise = 0.9 }

[[item]]
id = "anger+disgust"
question = "Which expression does this face show?"
options = ["sadness and disgust", "anger and disgust", "fear and anger", "fear and sadness", "sadness only", "disgust only", "anger only"]
intended = "anger and disgust"
esv = { anger = 0.8, disgust = 0.8 }
"#;

#[cfg(test)]
mod tests {
    use super::{Esv, Path, Stimulus, Study, PAPER_STUDY};

    fn parse(text: &str) -> Result<Study, String> {
        Study::parse(text, "s.toml", Path::new(".")).map_err(|e| e.to_string())
    }

    #[test]
    fn the_paper_study_parses() {
        let s = parse(PAPER_STUDY).unwrap();
        assert_eq!(s.items.len(), 8);
        assert_eq!(s.items[0].stimulus, Stimulus::Esv(Esv::NEUTRAL));
        assert_eq!(s.items[7].options.len(), 7);
        assert_eq!(s.items[7].intended, "anger and disgust");
        assert!(s.randomize && !s.allow_changes);
    }

    #[test]
    fn errors_name_line_column_and_field() {
        let bad = PAPER_STUDY.replace("intended = \"fear\"", "intended = \"terror\"");
        let e = parse(&bad).unwrap_err();
        let line = bad.lines().position(|l| l.contains("terror")).unwrap() + 1;
        assert!(
            e.starts_with(&format!(
                "s.toml:{line}:12: item[4].intended: `terror` is not one of"
            )),
            "{e}"
        );
        let e = parse(&PAPER_STUDY.replace("sadness = 0.9", "sadness = 1.5")).unwrap_err();
        assert!(
            e.contains("item[1].esv.sadness: 1.5 is out of range"),
            "{e}"
        );
        let e = parse(&PAPER_STUDY.replace("id = \"fear\"", "id = \"anger\"")).unwrap_err();
        assert!(
            e.contains("item[4].id: `anger` is already the id of item[3]"),
            "{e}"
        );
        let e = parse(&PAPER_STUDY.replace("esv = { fear = 0.9 }", "esv = { fera = 0.9 }"))
            .unwrap_err();
        assert!(e.contains("unknown field `fera`"), "{e}");
        let e = parse(&PAPER_STUDY.replace("size = 384", "size = 4096")).unwrap_err();
        assert!(e.contains("from 16 to 1365, found 4096"), "{e}");
        let e = parse(&PAPER_STUDY.replace("size = 384", "size = 5")).unwrap_err();
        assert!(
            e.contains("size: expected a pixel size from 16 to 1365, found 5"),
            "{e}"
        );
        let e = parse("title = \"x\"\n").unwrap_err();
        assert!(e.contains("no items"), "{e}");
        let e = parse("[[item]]\nid = \"a\"\nintended = \"x\"\noptions = [\"x\", \"y\"]\n")
            .unwrap_err();
        assert!(e.contains("item[0].esv: the item shows nothing"), "{e}");
    }
}
