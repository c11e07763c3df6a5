//! Rule bases as fuzzylite FLL files: the directory `rules export --format
//! fll` writes (one `single-<emotion>.fll` or `blend-<a>-<b>.fll` per rule
//! collection), possibly edited in fuzzylite's tools, read back as the
//! engines of a [`crate::System`].

use std::path::Path;

use fuzzy::Engine;

use crate::tables::{RuleError, RuleErrors, TableKind};
use model::Muscle;

/// Whether `dir` holds FLL files (and so is read by [`load_fll_dir`]).
pub fn is_fll_dir(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries
            .flatten()
            .any(|e| e.file_name().to_string_lossy().ends_with(".fll"))
    })
}

/// Reads the 21 FLL files of `dir`, in [`TableKind::all`] order, and checks
/// that each has the inputs and outputs the system feeds and reads: the
/// collection's emotions on [0, 1], then the 18 muscles in Table 1 order.
/// Every problem is reported with its file, line and column.
pub fn load_fll_dir(dir: &Path) -> Result<Vec<Engine>, RuleErrors> {
    let shown = dir.display().to_string();
    let mut engines = Vec::new();
    let mut errors = Vec::new();
    let err = |file: &str, line: usize, column: usize, message: String| {
        RuleError::new(file, line, column, message)
    };
    for kind in TableKind::all() {
        let name = format!("{}.fll", kind.stem());
        let file = format!("{shown}/{name}");
        let text = match crate::source::read_text(&dir.join(&name)) {
            Ok(t) => t,
            Err(e) => {
                errors.push(err(&file, 0, 0, format!("{e}; an FLL rule directory needs all 21 collections (`fuzzyface rules export --format fll` writes them)")));
                continue;
            }
        };
        let engine = match fuzzy::from_fll(&text) {
            Ok(e) => e,
            Err(e) => {
                errors.push(err(&file, e.line, e.column, e.message));
                continue;
            }
        };
        for message in engine_problems(kind, &engine) {
            errors.push(err(&file, 0, 0, message));
        }
        engines.push(engine);
    }
    if errors.is_empty() {
        Ok(engines)
    } else {
        Err(RuleErrors(errors))
    }
}

/// What keeps `engine` from serving as the collection `kind`: the system
/// feeds it the collection's emotions on [0, 1] and reads the 18 muscles in
/// Table 1 order. Empty when it fits.
pub(crate) fn engine_problems(kind: TableKind, engine: &Engine) -> Vec<String> {
    let mut problems = Vec::new();
    let want: Vec<&str> = kind.emotions().iter().map(|e| e.id()).collect();
    let got: Vec<&str> = engine.inputs().iter().map(|v| v.name.as_str()).collect();
    if got != want {
        problems.push(format!(
            "input variables are [{}]; expected [{}]",
            got.join(", "),
            want.join(", ")
        ));
    }
    for v in engine.inputs() {
        if v.min != 0.0 || v.max != 1.0 {
            problems.push(format!(
                "input `{}` has range {} {}; expected 0 1",
                v.name, v.min, v.max
            ));
        }
    }
    let want: Vec<&str> = Muscle::ALL.iter().map(|m| m.id()).collect();
    let got: Vec<&str> = engine.outputs().iter().map(|v| v.name.as_str()).collect();
    if got != want {
        problems.push(format!(
            "output variables are [{}]; expected the 18 muscles in order: [{}]",
            got.join(", "),
            want.join(", ")
        ));
    }
    if !engine.is_fast() {
        problems.push(
            "is not a classic Mamdani engine, which fuzzyface needs to explain each muscle rule by rule: \
             one enabled rule block with General activation and Minimum or AlgebraicProduct implication, \
             antecedents on the inputs with no hedge but `not`, every output enabled with Maximum aggregation, \
             an integral defuzzifier (Centroid, Bisector, ...OfMaximum) and no lock-previous; \
             `fuzzyface fll eval` evaluates any other engine"
                .into(),
        );
    }
    problems
}

/// One line per collection of an FLL directory whose outputs have the
/// default `nan` (fuzzylite's usual default): this system treats a muscle
/// no rule concludes as at rest, 0, so NaN never reaches an FMCV
/// ([`crate::Fmcv::clamped`]). Front ends show these as warnings.
pub fn nan_defaults(engines: &[Engine]) -> Vec<String> {
    TableKind::all()
        .into_iter()
        .zip(engines)
        .filter_map(|(kind, engine)| {
            let nan: Vec<&str> = engine
                .outputs()
                .iter()
                .filter(|v| v.default.is_nan())
                .map(|v| v.name.as_str())
                .collect();
            let which = if nan.len() == engine.outputs().len() {
                format!("all {} outputs have", nan.len())
            } else {
                format!("{} {}", nan.join(", "), if nan.len() == 1 { "has" } else { "have" })
            };
            (!nan.is_empty()).then(|| {
                format!(
                    "{}.fll: {which} `default: nan`; where no rule fires they are 0, the muscle at rest",
                    kind.stem(),
                )
            })
        })
        .collect()
}
