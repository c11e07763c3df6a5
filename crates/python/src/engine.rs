//! `fuzzyface.fll.Engine`: any fuzzylite engine (FLL), evaluated row by
//! row as `fuzzyface fll eval` evaluates it.

use std::path::PathBuf;

use numpy::{PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::{pyclass, pymethods, Bound, PyErr, PyResult, Python};

use crate::error;

/// A fuzzylite engine read from FLL.
#[pyclass(module = "fuzzyface.fll", frozen)]
pub(crate) struct Engine {
    engine: fuzzy::Engine,
}

/// `defuzzifier=` and `tolerance=`, as `fll eval --defuzz --tolerance`.
fn configured(
    mut engine: fuzzy::Engine,
    defuzzifier: Option<&str>,
    tolerance: f64,
) -> PyResult<fuzzy::Engine> {
    if let Some(d) = defuzzifier {
        let d = fuzzyface::params::fll_defuzz(d).map_err(|e| error(format!("defuzzifier: {e}")))?;
        engine = engine
            .with_defuzzifier(d)
            .map_err(|e| error(format!("defuzzifier: {e}")))?;
    }
    let t = fuzzyface::params::tolerance(&tolerance.to_string())
        .map_err(|e| error(format!("tolerance: {e}")))?;
    engine
        .with_activation_tolerance(t)
        .map_err(|e| error(format!("tolerance: {e}")))
}

#[pymethods]
impl Engine {
    /// Reads an FLL file; an error names its line and column.
    #[staticmethod]
    #[pyo3(signature = (path, *, defuzzifier = None, tolerance = 0.0))]
    fn from_file(path: PathBuf, defuzzifier: Option<&str>, tolerance: f64) -> PyResult<Engine> {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| error(format!("{}: cannot read: {e}", path.display())))?;
        let engine =
            fuzzy::from_fll(&text).map_err(|e| located(&path.display().to_string(), &e))?;
        Ok(Engine {
            engine: configured(engine, defuzzifier, tolerance)?,
        })
    }

    /// Reads FLL text; an error names `<string>` and its line and column.
    #[staticmethod]
    #[pyo3(signature = (text, *, defuzzifier = None, tolerance = 0.0))]
    fn from_string(text: &str, defuzzifier: Option<&str>, tolerance: f64) -> PyResult<Engine> {
        let engine = fuzzy::from_fll(text).map_err(|e| located("<string>", &e))?;
        Ok(Engine {
            engine: configured(engine, defuzzifier, tolerance)?,
        })
    }

    /// The engine's name.
    #[getter]
    fn name(&self) -> String {
        self.engine.name().to_string()
    }

    /// The input variables' names, in the columns' order.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.engine
            .inputs()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// The output variables' names, in the answer's columns' order.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.engine
            .outputs()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// Evaluates an `(N, inputs)` array of `float64` rows, in order (an
    /// output that locks its previous value sees the row before), to an
    /// `(N, outputs)` array; NaN where no rule fires and the output's
    /// default is NaN, as fuzzylite gives. The GIL is released, and the
    /// rows of an engine where no row depends on the one before are split
    /// across threads (the same values).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        inputs: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let shape = inputs.as_array().shape().to_vec();
        let (n, k) = (shape[0], shape[1]);
        let (ni, no) = (self.engine.inputs().len(), self.engine.outputs().len());
        if k != ni {
            return Err(error(format!(
                "inputs: expected an array of shape (N, {ni}), columns {}; found (N, {k})",
                self.input_names().join(", ")
            )));
        }
        let rows: Vec<f64> = inputs.as_array().iter().copied().collect();
        let mut out = vec![0.0f64; n * no];
        if n > 0 {
            let engine = &self.engine;
            py.detach(|| evaluate_rows(engine, &rows, &mut out))
                .map_err(|(r, e)| error(format!("inputs[{r}]: {e}")))?;
        }
        numpy::PyArray1::from_vec(py, out).reshape([n, no])
    }

    fn __repr__(&self) -> String {
        format!(
            "Engine(name={:?}, inputs={:?}, outputs={:?})",
            self.engine.name(),
            self.input_names(),
            self.output_names()
        )
    }
}

fn located(file: &str, e: &fuzzy::ParseError) -> PyErr {
    if e.line == 0 {
        error(format!("{file}: {}", e.message))
    } else {
        error(format!("{file}:{}:{}: {}", e.line, e.column, e.message))
    }
}

/// Rows per part when an engine's rows are split across threads.
const PART: usize = 512;

/// `engine` on every row of `rows` into `out`: in order through one
/// scratch when a row may depend on the row before (a `lock-previous`
/// output, or a `Function` term reading an output), else in parts of [`PART`] rows across
/// rayon's threads, each through its own scratch (the same values). The
/// first bad row in row order is the error either way.
fn evaluate_rows(
    engine: &fuzzy::Engine,
    rows: &[f64],
    out: &mut [f64],
) -> Result<(), (usize, fuzzy::EvalError)> {
    use rayon::iter::{IndexedParallelIterator, ParallelIterator};
    use rayon::slice::{ParallelSlice, ParallelSliceMut};
    let (ni, no) = (engine.inputs().len(), engine.outputs().len());
    if !engine.rows_are_independent() || rows.len() <= PART * ni {
        return engine.evaluate_many(rows, out, &mut engine.scratch());
    }
    let results: Vec<Result<(), (usize, fuzzy::EvalError)>> = out
        .par_chunks_mut(PART * no)
        .zip(rows.par_chunks(PART * ni))
        .enumerate()
        .map(|(part, (out, rows))| {
            engine
                .evaluate_many(rows, out, &mut engine.scratch())
                .map_err(|(r, e)| (part * PART + r, e))
        })
        .collect();
    results.into_iter().collect()
}
