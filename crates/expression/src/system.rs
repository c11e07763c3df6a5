//! The two fuzzy rule systems of the paper over one rule base, fed by
//! Expression Mode Selection ([`selection`]).

use std::sync::{Arc, OnceLock};

use fuzzy::{
    Defuzzifier, Engine, Expr, InputVariable, Integration, Operators, OutputVariable, Rule, Scratch,
};

use crate::style::Style;
use crate::tables::{RuleBase, Table, TableKind};
use model::{Emotion, Esv, Fmcv, Muscle};

pub(crate) mod selection;

pub use selection::{select_mode, Mode, Parts, Selection, DEFAULT_GAP, DEFAULT_RAMP};

/// The paper's threshold (footnote 1).
pub const DEFAULT_THRESHOLD: f64 = 0.1;

/// The seed of the tie-breaking generator unless one is given.
pub const DEFAULT_SEED: u64 = 2001;

/// How ESVs become FMCVs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    pub defuzzifier: Defuzzifier,
    pub threshold: f64,
    /// Tie-breaking seed of the strict selection (smooth selection has no
    /// ties to break: tied emotions share).
    pub seed: u64,
    pub selection: Selection,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            defuzzifier: Defuzzifier::Centroid(Integration::Exact),
            threshold: DEFAULT_THRESHOLD,
            seed: DEFAULT_SEED,
            selection: Selection::SMOOTH,
        }
    }
}

impl Config {
    /// The paper's system exactly: hard mode switch.
    pub fn strict_paper() -> Config {
        Config {
            selection: Selection::StrictPaper,
            ..Config::default()
        }
    }
}

/// The result of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expression {
    pub mode: Mode,
    pub fmcv: Fmcv,
}

/// The paper's system: mode selection, the single-expression FRBS and the
/// blend-expression FRBS, over one rule base.
///
/// ```
/// use expression::{Emotion, Esv, Muscle, System, Mode};
///
/// let system = System::default();
/// let esv = Esv::single(Emotion::Happiness, 0.8)?;
/// let out = system.evaluate(&esv);
/// assert_eq!(out.mode, Mode::Single(Emotion::Happiness));
/// assert!(out.fmcv.get(Muscle::ZygomaticMajor) > 0.6);
/// assert_eq!(out.fmcv.get(Muscle::CorrugatorSupercilii), 0.0);
/// # Ok::<(), expression::OutOfRange>(())
/// ```
#[derive(Debug, Clone)]
pub struct System {
    config: Config,
    /// In [`TableKind::all`] order: 6 singles then 15 blends. Each is
    /// built from `rules` when first used, so that a program that
    /// evaluates one ESV builds only the collections it mixes.
    engines: Vec<OnceLock<Engine>>,
    /// Where unbuilt engines come from (`None`: all are built).
    rules: Option<Arc<RuleBase>>,
    /// The agent's style, unless it is the identity ([`System::with_style`]).
    style: Option<Box<Style>>,
}

impl Default for System {
    fn default() -> Self {
        System::new(&RuleBase::embedded(), Config::default())
    }
}

/// Why engines cannot form a [`System`]: one line per problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .0.join("\n"))]
pub struct EngineMismatch(pub Vec<String>);

/// A collection's muscle value with NaN (no rule fired and a NaN default)
/// read as 0, the muscle at rest.
pub(crate) fn at_rest_if_nan(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v
    }
}

/// The inputs of collection `kind` from `esv`: its emotions' intensities.
pub fn inputs_of(kind: TableKind, esv: &Esv) -> ([f64; 2], usize) {
    match kind {
        TableKind::Single(e) => ([esv.get(e), 0.0], 1),
        TableKind::Blend(a, b) => ([esv.get(a), esv.get(b)], 2),
    }
}

/// Reusable buffers for [`System::evaluate_with`].
#[derive(Debug, Clone)]
pub struct SystemScratch(Scratch);

impl System {
    pub fn new(rules: &RuleBase, config: Config) -> System {
        System {
            config,
            engines: TableKind::all().iter().map(|_| OnceLock::new()).collect(),
            rules: Some(Arc::new(rules.clone())),
            style: None,
        }
    }

    /// A system over engines read elsewhere (e.g. [`crate::load_fll_dir`]),
    /// one per collection in [`TableKind::all`] order. Their defuzzifiers
    /// are kept; `config.defuzzifier` is not applied. Each engine must take
    /// its collection's emotions on [0, 1] and give the 18 muscles in
    /// Table 1 order; every mismatch is reported, named by collection.
    pub fn from_engines(engines: Vec<Engine>, config: Config) -> Result<System, EngineMismatch> {
        let kinds = TableKind::all();
        let mut problems = Vec::new();
        if engines.len() != kinds.len() {
            problems.push(format!(
                "{} engines given; expected {}, one per rule collection",
                engines.len(),
                kinds.len()
            ));
        }
        for (kind, engine) in kinds.into_iter().zip(&engines) {
            for p in crate::fll_dir::engine_problems(kind, engine) {
                problems.push(format!("{}: {p}", kind.stem()));
            }
        }
        if problems.is_empty() {
            Ok(System {
                config,
                engines: engines.into_iter().map(OnceLock::from).collect(),
                rules: None,
                style: None,
            })
        } else {
            Err(EngineMismatch(problems))
        }
    }

    pub fn config(&self) -> Config {
        self.config
    }

    /// This system in `style`: its threshold and blend policy, where it
    /// sets them, replace the config's; its shaping acts before and after
    /// the rules ([`crate::style`]). The `paper` style (the identity)
    /// leaves the system as it was.
    pub fn with_style(mut self, style: Style) -> System {
        if let Some(t) = style.threshold {
            self.config.threshold = t;
        }
        if let Some(p) = style.policy {
            self.config.selection = p.selection();
        }
        // Breakpoints replace the intensity sets of the emotion's inputs
        // (of five sets, as the rule base's are) in every collection.
        for (k, kind) in TableKind::all().into_iter().enumerate() {
            for (input, e) in kind.emotions().into_iter().enumerate() {
                let Some(b) = style.emotions[e.index()].breakpoints else {
                    continue;
                };
                let engine = self.engine_at(k);
                let names: Vec<&str> = engine.inputs()[input]
                    .terms
                    .iter()
                    .map(|t| t.name.as_str())
                    .collect();
                let Ok(names) = <[&str; 5]>::try_from(names) else {
                    continue;
                };
                if let Ok(e) = engine.with_input_terms(input, crate::EmotionStyle::sets(&b, &names))
                {
                    self.engines[k] = OnceLock::from(e);
                }
            }
        }
        self.style = (!style.is_identity()).then(|| Box::new(style));
        self
    }

    /// This system with no style (its config as the style left it).
    pub fn without_style(&self) -> System {
        System {
            config: self.config,
            engines: self.engines.clone(),
            rules: self.rules.clone(),
            style: None,
        }
    }

    /// The style, when it is not the identity.
    pub fn style(&self) -> Option<&Style> {
        self.style.as_deref()
    }

    /// The ESV the rules see for `esv`: the style's input shaping.
    pub fn styled(&self, esv: &Esv) -> Esv {
        self.style.as_ref().map_or(*esv, |s| s.pre(esv))
    }

    /// The fuzzy engine of one rule collection.
    pub fn engine(&self, kind: TableKind) -> &Engine {
        let i = match kind {
            TableKind::Single(e) => e.index(),
            TableKind::Blend(a, b) => 6 + Emotion::pair_index(a, b),
        };
        self.engine_at(i)
    }

    /// The engine at index `i` of [`TableKind::all`], built if need be.
    fn engine_at(&self, i: usize) -> &Engine {
        self.engines[i].get_or_init(|| {
            let rules = self
                .rules
                .as_deref()
                .expect("a system without rules was given every engine");
            let kind = TableKind::all()[i];
            engine_for(rules, rules.table(kind), self.config.defuzzifier)
        })
    }

    /// Every collection's engine, in [`TableKind::all`] order.
    pub fn engines(&self) -> impl ExactSizeIterator<Item = &Engine> + '_ {
        (0..self.engines.len()).map(|i| self.engine_at(i))
    }

    /// Buffers for every collection's engine (one scratch serves all).
    /// They grow to fit each engine the first time it runs with them, so
    /// no engine is built for them and later evaluations do not allocate.
    pub fn scratch(&self) -> SystemScratch {
        SystemScratch(Scratch::default())
    }

    pub fn select_mode(&self, esv: &Esv) -> Mode {
        select_mode(esv, self.config.threshold, self.config.seed)
    }

    /// ESV -> FMCV, allocation-free with a reused scratch.
    ///
    /// With [`Selection::StrictPaper`] this is the paper: [`select_mode`],
    /// then that one collection's rules.
    ///
    /// With [`Selection::Smooth`] (the default) the FMCV is a weighted mix
    /// of collections, continuous in the ESV, that equals the paper's
    /// output wherever the paper's choice is clear:
    ///
    /// - `v1 >= v2` are the largest and second largest intensities and
    ///   `a_k = clamp((v_k - threshold) / ramp, 0, 1)` how far each is into
    ///   the band above the threshold (with the defaults 0.1 to 0.3: as in
    ///   the paper nothing at or below the threshold shows, and from 0.3 up
    ///   an emotion shows fully).
    /// - Single part, weight `a1 - a2`: `Σ_i ρ_i Single_i(v_i)`, where
    ///   `ρ_i ∝ a(v_i) Π_{k≠i} ahead(v_i, v_k)` is a soft "emotion i is the
    ///   strongest" among those above the threshold (`a` as above; `ahead`
    ///   is 1 when leading by `gap`, 0 when trailing by `gap`, linear
    ///   between), normalised to sum 1.
    /// - Blend part, weight `a2`: `Σ_{i<j} π_ij Blend_ij(v_i, v_j)` with
    ///   `π_ij ∝ a(v_i) a(v_j) Π_{k≠i,j} ahead(min(v_i, v_j), v_k)`, a soft
    ///   "i and j are the top two", normalised.
    /// - Neutral takes the rest (`1 - a1`), contributing zeros.
    ///
    /// Far from the threshold and from ties every weight is 0 or 1 and the
    /// result is the paper's. Tied emotions share equally, so a tie cannot
    /// flicker. The reported mode is the single or blend part and
    /// candidate with the largest weight (ties to the first in the paper's
    /// order), neutral only when nothing shows.
    pub fn evaluate_with(&self, esv: &Esv, scratch: &mut SystemScratch) -> Expression {
        match &self.style {
            None => self.mix(esv, &self.parts(esv), scratch),
            Some(style) => {
                let seen = style.pre(esv);
                let x = self.mix(&seen, &self.parts(&seen), scratch);
                Expression {
                    fmcv: style.post(&x.fmcv),
                    ..x
                }
            }
        }
    }

    /// The weighted sum of `parts` at `esv`, clamped: the FMCV.
    pub(crate) fn mix(&self, esv: &Esv, parts: &Parts, scratch: &mut SystemScratch) -> Expression {
        let mut acc = [0.0f64; 18];
        for (kind, w) in parts.iter() {
            let (inputs, n) = inputs_of(kind, esv);
            let out = self.run(kind, &inputs[..n], scratch);
            for (a, o) in acc.iter_mut().zip(out) {
                *a += w * o;
            }
        }
        Expression {
            mode: parts.mode,
            fmcv: Fmcv::clamped(acc),
        }
    }

    /// The rule collections the FMCV of `esv` mixes, with their weights
    /// (see [`System::evaluate_with`]): under [`Selection::StrictPaper`] the
    /// one collection [`select_mode`] chooses, with weight 1; none for the
    /// neutral face.
    pub fn parts(&self, esv: &Esv) -> Parts {
        match self.config.selection {
            Selection::StrictPaper => {
                selection::strict_parts(esv, self.config.threshold, self.config.seed)
            }
            Selection::Smooth { ramp, gap } => {
                selection::smooth_parts(esv, self.config.threshold, ramp, gap)
            }
            Selection::Single => selection::single_parts(esv, self.config.threshold),
        }
    }

    /// The single-emotion collection of `e` at intensity `x`: its 18
    /// muscle values (NaN read as 0), before any style.
    pub fn single(&self, e: Emotion, x: f64) -> [f64; 18] {
        self.run(
            TableKind::Single(e),
            &[x.clamp(0.0, 1.0)],
            &mut self.scratch(),
        )
    }

    /// The muscle values of one collection at `esv`, NaN read as 0.
    fn run(&self, kind: TableKind, inputs: &[f64], scratch: &mut SystemScratch) -> [f64; 18] {
        let mut out = [0.0; 18];
        let result = self.engine(kind).evaluate(inputs, &mut out, &mut scratch.0);
        // Inputs come from a validated ESV and the engines are checked.
        debug_assert!(result.is_ok());
        // A muscle no rule concludes is at rest, whatever the engine's
        // default (fuzzylite's usual `default: nan` included), before the
        // smooth selection weighs collections together: 0 x NaN would
        // poison the sum.
        out.map(at_rest_if_nan)
    }

    /// Many ESVs at once: `out[i]` is the expression of `esvs[i]`, as
    /// [`System::evaluate_with`] gives it, through one scratch; allocation
    /// free. Panics if the slices differ in length.
    pub fn evaluate_many(&self, esvs: &[Esv], out: &mut [Expression], scratch: &mut SystemScratch) {
        assert_eq!(esvs.len(), out.len(), "one output per ESV");
        for (esv, x) in esvs.iter().zip(out) {
            *x = self.evaluate_with(esv, scratch);
        }
    }

    /// ESV -> FMCV.
    pub fn evaluate(&self, esv: &Esv) -> Expression {
        self.evaluate_with(esv, &mut self.scratch())
    }
}

/// The fuzzy engine of one table: inputs named by emotion, all 18 muscle
/// outputs (default 0: a muscle no rule concludes stays at rest).
pub fn engine_for(rules: &RuleBase, table: &Table, defuzzifier: Defuzzifier) -> Engine {
    let names: Vec<&str> = table.kind().emotions().iter().map(|e| e.id()).collect();
    let description = format!(
        "fuzzyface rule table {}: {}",
        table.kind().stem(),
        match table.kind() {
            TableKind::Single(e) => format!("{e} alone"),
            TableKind::Blend(a, b) => format!("blend of {a} and {b}"),
        }
    );
    engine_of(
        rules.sets(),
        &names,
        table.columns(),
        table.rows(),
        &table.kind().stem().replace('-', "_"),
        &description,
        defuzzifier,
    )
}

/// The fuzzy engine of rows over `columns` with inputs `names`, checked
/// against `sets` when they were parsed.
pub(crate) fn engine_of(
    sets: &crate::tables::Sets,
    names: &[&str],
    columns: &[Muscle],
    rows: &[crate::tables::Row],
    name: &str,
    description: &str,
    defuzzifier: Defuzzifier,
) -> Engine {
    let inputs: Vec<InputVariable> = names
        .iter()
        .map(|e| InputVariable::new(*e, 0.0, 1.0, sets.intensity().terms().to_vec()))
        .collect();
    let outputs: Vec<OutputVariable> = Muscle::ALL
        .iter()
        .map(|m| {
            OutputVariable::new(
                m.id(),
                sets.contraction().min(),
                sets.contraction().max(),
                sets.contraction().terms().to_vec(),
            )
            .with_defuzzifier(defuzzifier)
            .with_default(0.0)
            .with_lock_range(true)
        })
        .collect();
    let rules_: Vec<Rule> = rows
        .iter()
        .map(|row| {
            let mut antecedent = Expr::is(0, row.intensity()[0]);
            for (i, &t) in row.intensity().iter().enumerate().skip(1) {
                antecedent = antecedent.and(Expr::is(i, t));
            }
            let consequents = columns
                .iter()
                .zip(row.cells())
                .map(|(m, &t)| (m.index(), t))
                .collect();
            Rule::new(antecedent, consequents)
        })
        .collect();
    Engine::new(name, inputs, outputs, Operators::default(), rules_)
        .expect("tables were validated against the sets")
        .with_description(description.to_string())
}
