//! Expression Mode Selection and the two fuzzy rule systems.

use fuzzy::{
    Defuzzifier, Engine, Expr, InputVariable, Integration, Operators, OutputVariable, Rule, Scratch,
};

use crate::tables::{RuleBase, Table, TableKind};
use model::{Emotion, Esv, Fmcv, Muscle};

mod select;

pub use select::select_mode;

/// The paper's threshold (footnote 1).
pub const DEFAULT_THRESHOLD: f64 = 0.1;

/// The seed of the tie-breaking generator unless one is given.
pub const DEFAULT_SEED: u64 = 2001;

/// Which rule collection an ESV goes to, and with which emotions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// No emotion above the threshold: every muscle at rest.
    Neutral,
    /// Exactly one emotion above the threshold.
    Single(Emotion),
    /// The two strongest emotions, in the paper's order.
    Blend(Emotion, Emotion),
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Neutral => "neutral",
            Mode::Single(_) => "single",
            Mode::Blend(..) => "blend",
        }
    }

    /// The emotions fed to the rules, in the paper's order.
    pub fn emotions(self) -> Vec<Emotion> {
        match self {
            Mode::Neutral => vec![],
            Mode::Single(e) => vec![e],
            Mode::Blend(a, b) => vec![a, b],
        }
    }

    pub fn table(self) -> Option<TableKind> {
        match self {
            Mode::Neutral => None,
            Mode::Single(e) => Some(TableKind::Single(e)),
            Mode::Blend(a, b) => Some(TableKind::Blend(a, b)),
        }
    }
}

/// Width of the intensity band above the threshold over which a mode
/// fades in (smooth selection).
pub const DEFAULT_RAMP: f64 = 0.2;

/// Intensity gap over which two candidates for a place in the ranking
/// share it (smooth selection).
pub const DEFAULT_GAP: f64 = 0.25;

/// How the mode is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selection {
    /// The paper's hard switch ([`select_mode`]): one rule collection per
    /// ESV; a muscle can jump when an emotion crosses the threshold or the
    /// ranking changes.
    StrictPaper,
    /// A continuous mixture of the collections the paper would choose
    /// near this ESV ([`System::evaluate_with`] explains the weights).
    Smooth { ramp: f64, gap: f64 },
}

impl Selection {
    pub const SMOOTH: Selection = Selection::Smooth {
        ramp: DEFAULT_RAMP,
        gap: DEFAULT_GAP,
    };
}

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

/// `clamp(x, 0, 1)`.
fn unit(x: f64) -> f64 {
    x.clamp(0.0, 1.0)
}

/// Soft "`a` ranks above `b`": 1 when `a` leads by `gap` or more, 0 when it
/// trails by as much, linear between (0.5 for a tie).
fn ahead(a: f64, b: f64, gap: f64) -> f64 {
    unit(0.5 + 0.5 * (a - b) / gap)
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
    /// In [`TableKind::all`] order: 6 singles then 15 blends.
    engines: Vec<Engine>,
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

/// The rule collections one evaluation mixes, with their weights, and the
/// mode reported (see [`System::parts`]). At most the 21 collections; no
/// allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parts {
    pub mode: Mode,
    len: usize,
    kinds: [TableKind; 21],
    weights: [f64; 21],
}

impl Parts {
    fn empty(mode: Mode) -> Parts {
        Parts {
            mode,
            len: 0,
            kinds: [TableKind::Single(Emotion::Sadness); 21],
            weights: [0.0; 21],
        }
    }

    fn push(&mut self, kind: TableKind, weight: f64) {
        self.kinds[self.len] = kind;
        self.weights[self.len] = weight;
        self.len += 1;
    }

    /// Each collection and its weight, singles first, in the paper's order.
    pub fn iter(&self) -> impl Iterator<Item = (TableKind, f64)> + '_ {
        self.kinds[..self.len]
            .iter()
            .copied()
            .zip(self.weights[..self.len].iter().copied())
    }
}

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
        let engines = TableKind::all()
            .into_iter()
            .map(|k| engine_for(rules, rules.table(k), config.defuzzifier))
            .collect();
        System { config, engines }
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
            Ok(System { config, engines })
        } else {
            Err(EngineMismatch(problems))
        }
    }

    pub fn config(&self) -> Config {
        self.config
    }

    /// The fuzzy engine of one rule collection.
    pub fn engine(&self, kind: TableKind) -> &Engine {
        let i = match kind {
            TableKind::Single(e) => e.index(),
            TableKind::Blend(a, b) => 6 + Emotion::pair_index(a, b),
        };
        &self.engines[i]
    }

    pub fn engines(&self) -> &[Engine] {
        &self.engines
    }

    /// Buffers for every collection's engine (one scratch serves all).
    pub fn scratch(&self) -> SystemScratch {
        let mut s = self.engines[0].scratch();
        for e in &self.engines[1..] {
            e.reserve(&mut s);
        }
        SystemScratch(s)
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
        self.mix(esv, &self.parts(esv), scratch)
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
                let mode = self.select_mode(esv);
                let mut parts = Parts::empty(mode);
                if let Some(kind) = mode.table() {
                    parts.push(kind, 1.0);
                }
                parts
            }
            Selection::Smooth { ramp, gap } => self.smooth_parts(esv, ramp, gap),
        }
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

    fn smooth_parts(&self, esv: &Esv, ramp: f64, gap: f64) -> Parts {
        let v = esv.values();
        let t = self.config.threshold;
        let mut sorted = *v;
        sorted.sort_unstable_by(|a, b| b.total_cmp(a));
        let own = |x: f64| unit((x - t) / ramp);
        let a1 = own(sorted[0]);
        let a2 = own(sorted[1]);
        let owns: [f64; 6] = std::array::from_fn(|i| own(v[i]));
        let mut parts = Parts::empty(Mode::Neutral);
        if a1 == 0.0 {
            return parts;
        }
        // The reported mode: the heaviest part other than neutral.
        let mut best = 0.0;
        let single_weight = a1 - a2;
        if single_weight > 0.0 {
            // Emotions at or below the threshold have own 0 and so rho 0:
            // only those above need the product (skipping exact zeros
            // changes no sum).
            let mut rho = [0.0f64; 6];
            for i in (0..6).filter(|&i| owns[i] > 0.0) {
                rho[i] = owns[i]
                    * (0..6)
                        .filter(|&k| k != i)
                        .map(|k| ahead(v[i], v[k], gap))
                        .product::<f64>();
            }
            let total: f64 = rho.iter().sum();
            for (i, &r) in rho.iter().enumerate() {
                if r <= 0.0 {
                    continue;
                }
                let w = single_weight * r / total;
                let e = Emotion::ALL[i];
                parts.push(TableKind::Single(e), w);
                if w > best {
                    (best, parts.mode) = (w, Mode::Single(e));
                }
            }
        }
        if a2 > 0.0 {
            let mut pi = [0.0f64; 15];
            for (p, (a, b)) in Emotion::pairs().enumerate() {
                let (i, j) = (a.index(), b.index());
                if owns[i] == 0.0 || owns[j] == 0.0 {
                    continue;
                }
                let low = v[i].min(v[j]);
                pi[p] = owns[i]
                    * owns[j]
                    * (0..6)
                        .filter(|&k| k != i && k != j)
                        .map(|k| ahead(low, v[k], gap))
                        .product::<f64>();
            }
            let total: f64 = pi.iter().sum();
            for (p, (a, b)) in Emotion::pairs().enumerate() {
                if pi[p] <= 0.0 {
                    continue;
                }
                let w = a2 * pi[p] / total;
                parts.push(TableKind::Blend(a, b), w);
                if w > best {
                    (best, parts.mode) = (w, Mode::Blend(a, b));
                }
            }
        }
        parts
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
    let sets = rules.sets();
    let inputs: Vec<InputVariable> = table
        .kind()
        .emotions()
        .iter()
        .map(|e| InputVariable::new(e.id(), 0.0, 1.0, sets.intensity().terms().to_vec()))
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
    let rules_: Vec<Rule> = table
        .rows()
        .iter()
        .map(|row| {
            let mut antecedent = Expr::is(0, row.intensity()[0]);
            for (i, &t) in row.intensity().iter().enumerate().skip(1) {
                antecedent = antecedent.and(Expr::is(i, t));
            }
            let consequents = table
                .columns()
                .iter()
                .zip(row.cells())
                .map(|(m, &t)| (m.index(), t))
                .collect();
            Rule::new(antecedent, consequents)
        })
        .collect();
    let description = format!(
        "fuzzyface rule table {}: {}",
        table.kind().stem(),
        match table.kind() {
            TableKind::Single(e) => format!("{e} alone"),
            TableKind::Blend(a, b) => format!("blend of {a} and {b}"),
        }
    );
    Engine::new(
        table.kind().stem().replace('-', "_"),
        inputs,
        outputs,
        Operators::default(),
        rules_,
    )
    .expect("tables were validated against the sets")
    .with_description(description)
}
