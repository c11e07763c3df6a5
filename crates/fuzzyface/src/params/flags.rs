//! The flag groups several commands share (the rule system, the
//! emotions, the display rules, speech) and the system they build.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use clap::Args;
use expression::{
    Config, DisplayRules, Emotion, Esv, RuleBase, Selection, System, DEFAULT_SEED,
    DEFAULT_THRESHOLD,
};
use fuzzy::{Defuzzifier, Integration};

use crate::params::{defuzz, intensity, seed, threshold};

#[derive(Args, Clone)]
pub struct SystemArgs {
    /// Rule directory replacing the embedded tables: `.table` files (see
    /// `rules init`) or the `.fll` files `rules export --format fll` writes.
    #[arg(long, value_name = "DIR")]
    pub rules: Option<PathBuf>,
    /// Defuzzifier: `exact` centroid or `sampled:N` (fuzzylite's Centroid N).
    /// Default: exact, or what the FLL files say.
    #[arg(long, value_parser = defuzz)]
    pub defuzz: Option<Defuzzifier>,
    /// Mode-selection threshold: an emotion counts when strictly above it.
    #[arg(long, default_value_t = DEFAULT_THRESHOLD, value_parser = threshold, allow_negative_numbers = true)]
    pub threshold: f64,
    /// Seed of the tie-breaking choice between equally strong emotions
    /// (with --strict-paper; the smooth default shares ties), and of the
    /// living face's blinks, gaze and head motion.
    #[arg(long, default_value_t = DEFAULT_SEED, value_parser = seed, allow_negative_numbers = true)]
    pub seed: u64,
    /// The paper's hard mode switch instead of the smooth cross-fade
    /// between modes near the threshold and near ties.
    #[arg(long)]
    pub strict_paper: bool,
    /// The agent's style: a style file (TOML) or a built-in (paper,
    /// expressive, reserved, wry); see `fuzzyface style show NAME`. Its
    /// threshold and selection, where it sets them, replace --threshold and
    /// --strict-paper.
    #[arg(long, value_name = "FILE|NAME")]
    pub style: Option<String>,
}

/// Every frame of the timeline at `path` at `fps`, with display rules,
/// speech and the living face's behaviour (seeded by the system's
/// `--seed`): what `animate`, `export --timeline` and `stream --timeline`
/// show. Errors name the file.
pub fn timeline_states(
    path: &Path,
    fps: u32,
    system: &System,
    display: Option<&DisplayRules>,
    speech: &SpeechArgs,
    live: expression::Liveliness,
) -> Result<Vec<crate::scene::frames::FrameState>> {
    let set = expression::EmotionSet::built_in();
    Ok(timeline_performance(path, fps, system, display, speech, live, &set)?.0)
}

/// [`timeline_states`] and the speech they say (the flags' track, or a
/// BML block's `<speech>`); the timeline may name the emotions of `set`.
pub fn timeline_performance(
    path: &Path,
    fps: u32,
    system: &System,
    display: Option<&DisplayRules>,
    speech: &SpeechArgs,
    live: expression::Liveliness,
    set: &expression::EmotionSet,
) -> Result<(
    Vec<crate::scene::frames::FrameState>,
    Option<expression::VisemeTrack>,
)> {
    if is_bml(path) {
        return bml_states(path, fps, system, display, speech, live, set);
    }
    let timeline =
        expression::Timeline::load_with(path, &set.names()).map_err(|e| anyhow::anyhow!("{e}"))?;
    crate::scene::frames::check_length(&timeline, fps)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let visemes = speech.load()?;
    let states = crate::scene::frames::Script {
        system,
        timeline: &timeline,
        display,
        visemes: visemes.as_ref(),
        live,
        seed: system.config().seed,
        emotions: Some(set),
    }
    .states(fps);
    Ok((states, visemes))
}

/// Whether a timeline path is a BML block (`.xml`).
pub fn is_bml(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
}

/// A BML block's frames (see [`expression::bml`]): read, scheduled and
/// realized, its warnings on stderr.
fn bml_states(
    path: &Path,
    fps: u32,
    system: &System,
    display: Option<&DisplayRules>,
    speech: &SpeechArgs,
    live: expression::Liveliness,
    set: &expression::EmotionSet,
) -> Result<(
    Vec<crate::scene::frames::FrameState>,
    Option<expression::VisemeTrack>,
)> {
    if speech.say.is_some() {
        anyhow::bail!("--say: a BML block speaks in its own <speech> elements (a --visemes track may time its visemes)");
    }
    let text = crate::io::read::read_text_capped(
        path,
        expression::bml::MAX_BLOCK_BYTES as u64,
        "a BML block",
    )?;
    let name = path.display().to_string();
    let block = expression::bml::Block::parse(&text, &name).map_err(|e| anyhow::anyhow!("{e}"))?;
    let schedule = block.schedule().map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut r = block
        .realize_with(&schedule, &set.names())
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    // A viseme track beside the block (from an aligner or a TTS) times the
    // speech's mouth instead of the spelling rules: its times count from
    // the speech's start.
    if let Some(track) = speech.load()? {
        let start = schedule
            .behaviours
            .iter()
            .find(|b| b.element == "speech")
            .and_then(|b| b.at("start"))
            .ok_or_else(|| {
                anyhow::anyhow!("--visemes: {name} has no <speech> for the track to time")
            })?;
        let track = expression::VisemeTrack {
            entries: track.entries.iter().map(|&(t, v)| (t + start, v)).collect(),
        };
        r.timeline.duration = r.timeline.duration.max(track.extent().1);
        r.speech = Some(track);
    }
    for w in &r.warnings {
        crate::errln!("warning: {name}:{}:{}: {}", w.line, w.column, w.message);
    }
    crate::scene::frames::check_length(&r.timeline, fps)
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    let performer = expression::Performer::new(system)
        .with_display(display)
        .with_liveliness(live, system.config().seed)
        .with_emotions(Some(set));
    let frames = r.frames(&performer, f64::from(fps));
    Ok((frames, r.speech))
}

/// Speech over a timeline: a viseme track, or text read into one.
#[derive(Args, Default, Clone)]
pub struct SpeechArgs {
    /// Viseme track (`TIME VISEME` lines); `fuzzyface examples` writes one.
    #[arg(long, value_name = "TRACK", conflicts_with = "say")]
    pub visemes: Option<PathBuf>,
    /// Say this English text (read into visemes by spelling rules); a
    /// --visemes track from an aligner or TTS is more exact.
    #[arg(long, value_name = "TEXT")]
    pub say: Option<String>,
    /// When --say starts, in seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 0.0,
        requires = "say",
        allow_negative_numbers = true
    )]
    pub say_at: f64,
}

impl SpeechArgs {
    /// The track the flags ask for, if any.
    pub fn load(&self) -> Result<Option<expression::VisemeTrack>> {
        use expression::VisemeTrack;
        Ok(match (&self.visemes, &self.say) {
            (Some(p), _) => {
                Some(VisemeTrack::load(p).map_err(|e| anyhow::anyhow!("--visemes: {e}"))?)
            }
            (None, Some(text)) => Some(
                VisemeTrack::from_text(text, self.say_at)
                    .map_err(|e| anyhow::anyhow!("--say/--say-at: {e}"))?,
            ),
            (None, None) => None,
        })
    }

    pub fn is_set(&self) -> bool {
        self.visemes.is_some() || self.say.is_some()
    }
}

#[derive(Args, Default, Clone)]
pub struct EmotionFlags {
    /// Intensity of sadness, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = intensity)]
    pub sadness: Option<f64>,
    /// Intensity of happiness, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = intensity)]
    pub happiness: Option<f64>,
    /// Intensity of anger, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = intensity)]
    pub anger: Option<f64>,
    /// Intensity of fear, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = intensity)]
    pub fear: Option<f64>,
    /// Intensity of disgust, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = intensity)]
    pub disgust: Option<f64>,
    /// Intensity of surprise, in [0, 1] (default 0).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = intensity)]
    pub surprise: Option<f64>,
    /// Any declared emotion, the six included, as NAME=X (repeatable):
    /// `--emotion pain=0.7`. `fuzzyface emotions list` names them.
    #[arg(long = "emotion", value_name = "NAME=X")]
    pub emotion: Vec<String>,
    /// An emotion set file (TOML) declaring more emotions; default: the
    /// built-in ones (pain, contempt, embarrassment, pride, amusement).
    #[arg(long = "emotions", value_name = "FILE")]
    pub emotion_set: Option<PathBuf>,
}

impl EmotionFlags {
    pub fn any(&self) -> bool {
        self.values().iter().any(|v| v.is_some()) || !self.emotion.is_empty()
    }

    /// The emotion set: `--emotions FILE`, else the built-in one.
    pub fn set(&self) -> Result<expression::EmotionSet> {
        emotion_set(self.emotion_set.as_deref())
    }

    /// What is felt when a declared emotion beyond the six is given (the
    /// set, and the six's flags and every `--emotion NAME=X` in it);
    /// `None` for the six alone.
    pub fn declared_felt(&self) -> Result<Option<(expression::EmotionSet, expression::Felt)>> {
        if self.emotion.is_empty() && self.emotion_set.is_none() {
            return Ok(None);
        }
        let set = self.set()?;
        let felt = self.felt(&set)?;
        Ok(felt.extra.iter().any(|&x| x > 0.0).then_some((set, felt)))
    }

    /// Everything felt: the six's flags and every `--emotion NAME=X`, in
    /// the set.
    pub fn felt(&self, set: &expression::EmotionSet) -> Result<expression::Felt> {
        let mut pairs: Vec<(String, f64)> = Emotion::ALL
            .iter()
            .zip(self.values())
            .filter_map(|(e, v)| v.map(|v| (e.id().to_string(), v)))
            .collect();
        for item in &self.emotion {
            let Some((name, x)) = item.split_once('=') else {
                bail!(
                    "--emotion {}: expected NAME=X such as pain=0.7",
                    crate::params::cut(item)
                );
            };
            let name = name.trim();
            if pairs.iter().any(|(n, _)| n == name) {
                bail!(
                    "--emotion {}: {name} is given twice",
                    crate::params::cut(item)
                );
            }
            let x = crate::params::unit_text(x, crate::params::Unit::Intensity)
                .map_err(|e| anyhow::anyhow!("--emotion {}: {e}", crate::params::cut(item)))?;
            pairs.push((name.to_string(), x));
        }
        set.felt(&pairs)
            .map_err(|e| anyhow::anyhow!("--emotion: {e}"))
    }

    /// What the flags' emotions show through `performer` (a still at 0 s),
    /// declared emotions beyond the six included.
    pub fn show(&self, performer: expression::Performer) -> Result<expression::Performed> {
        let Some((set, felt)) = self.declared_felt()? else {
            return Ok(performer.show(&self.esv()?));
        };
        let declared: Vec<(String, f64)> = set
            .declared
            .iter()
            .zip(&felt.extra)
            .filter(|(_, &x)| x > 0.0)
            .map(|(d, &x)| (d.name.clone(), x))
            .collect();
        let p = performer.with_emotions(Some(&set));
        Ok(p.perform_declared(&felt.esv, &declared, 0.0, &mut p.system.scratch()))
    }

    pub fn values(&self) -> [Option<f64>; 6] {
        [
            self.sadness,
            self.happiness,
            self.anger,
            self.fear,
            self.disgust,
            self.surprise,
        ]
    }
    /// The ESV of the flags (each checked by [`crate::params::intensity`]);
    /// `--emotion` may name the six here, and a declared emotion is an
    /// error (this command shows the six only).
    pub fn esv(&self) -> Result<Esv> {
        if self.emotion.is_empty() && self.emotion_set.is_none() {
            let values = self.values().map(|v| v.unwrap_or(0.0));
            return Esv::new(values).map_err(|e| anyhow::anyhow!("--{}: {e}", e.name));
        }
        let felt = self.felt(&self.set()?)?;
        if let Some(k) = felt.extra.iter().position(|&x| x > 0.0) {
            let set = self.set()?;
            bail!("--emotion {}: this command shows the six basic emotions; `fmcv`, `render` and `explain` show declared ones", set.declared[k].name);
        }
        Ok(felt.esv)
    }
}

/// `--emotions FILE`'s emotion set, else the built-in one.
pub fn emotion_set(path: Option<&Path>) -> Result<expression::EmotionSet> {
    match path {
        None => Ok(expression::EmotionSet::built_in()),
        Some(p) => expression::EmotionSet::load(p).map_err(|e| anyhow::anyhow!("--emotions: {e}")),
    }
}

#[derive(Args, Clone, Default)]
pub struct DisplayArgs {
    /// Display rules (TOML) turning the felt ESV into the displayed one;
    /// see `fuzzyface examples` for one.
    #[arg(long, value_name = "FILE")]
    pub display_rules: Option<PathBuf>,
}

impl DisplayArgs {
    pub fn load(&self) -> Result<Option<DisplayRules>> {
        match &self.display_rules {
            None => Ok(None),
            Some(p) => Ok(Some(
                DisplayRules::load(p).map_err(|e| anyhow::anyhow!("--display-rules: {e}"))?,
            )),
        }
    }
}

pub fn load_rules(dir: Option<&Path>) -> Result<RuleBase> {
    match dir {
        None => Ok(RuleBase::embedded()),
        Some(d) => RuleBase::from_dir(d)
            .map_err(|e| anyhow::anyhow!("the rule directory has problems:\n{e}")),
    }
}

pub fn system(args: &SystemArgs) -> Result<System> {
    let config = Config {
        defuzzifier: args.defuzz.unwrap_or(EXACT),
        threshold: args.threshold,
        seed: args.seed,
        selection: if args.strict_paper {
            Selection::StrictPaper
        } else {
            Selection::SMOOTH
        },
    };
    let system = system_from(args.rules.as_deref(), args.defuzz, config)?;
    Ok(match &args.style {
        None => system,
        Some(s) => system
            .with_style(expression::Style::load(s).map_err(|e| anyhow::anyhow!("--style: {e}"))?),
    })
}

pub const EXACT: Defuzzifier = Defuzzifier::Centroid(Integration::Exact);

/// The system over the embedded tables, a table directory, or an FLL
/// directory (whose defuzzifiers stand unless `defuzz` is given).
pub fn system_from(
    dir: Option<&Path>,
    defuzz: Option<Defuzzifier>,
    config: Config,
) -> Result<System> {
    let system = system_from_dir(dir, defuzz, config)?;
    if dir.is_none() && defuzz.is_none() {
        // The embedded tables integrate exactly (a test checks it): no
        // note, and no engine built before one is needed.
        return Ok(system);
    }
    // Never silently: say where the exact centroid has to sample.
    let notes: Vec<(String, String)> = expression::TableKind::all()
        .into_iter()
        .zip(system.engines())
        .flat_map(|(k, e)| {
            e.integration_notes()
                .into_iter()
                .map(move |n| (k.stem(), n))
        })
        .collect();
    if let Some((stem, first)) = notes.first() {
        crate::errln!("note: {stem}: {first}");
        if notes.len() > 1 {
            crate::errln!(
                "note: and {} more output(s) of the rule collections like it",
                notes.len() - 1
            );
        }
    }
    Ok(system)
}

fn system_from_dir(
    dir: Option<&Path>,
    defuzz: Option<Defuzzifier>,
    config: Config,
) -> Result<System> {
    match dir {
        Some(d) if expression::is_fll_dir(d) => {
            let engines = expression::load_fll_dir(d)
                .map_err(|e| anyhow::anyhow!("the FLL rule directory has problems:\n{e}"))?;
            for w in expression::nan_defaults(&engines) {
                crate::errln!("warning: {}/{w}", d.display());
            }
            let engines = match defuzz {
                Some(x) => engines
                    .iter()
                    .map(|e| e.with_defuzzifier(x))
                    .collect::<Result<_, _>>()
                    .map_err(|e| anyhow::anyhow!("--defuzz: {e}"))?,
                None => engines,
            };
            System::from_engines(engines, config)
                .map_err(|e| anyhow::anyhow!("the FLL rule directory has problems:\n{e}"))
        }
        _ => Ok(System::new(&load_rules(dir)?, config)),
    }
}
