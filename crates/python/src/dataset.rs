//! `dataset`: a shard of `fuzzyface dataset`'s labelled faces, the same
//! bytes the CLI writes.

use std::path::PathBuf;

use pyo3::{pyfunction, PyResult, Python};

use crate::error;

/// Writes shard `shard` of the data set of `count` samples of `seed` into
/// `out`, as `fuzzyface dataset` does; returns the tar's path.
#[pyfunction]
#[pyo3(signature = (count, seed, out, shard = (0, 1), size = 256))]
pub(crate) fn dataset(
    py: Python<'_>,
    count: u64,
    seed: u64,
    out: PathBuf,
    shard: (u64, u64),
    size: u32,
) -> PyResult<PathBuf> {
    if !(1..=fuzzyface::dataset::MAX_COUNT).contains(&count) {
        return Err(error(format!(
            "count: expected a sample count from 1 to {}, found {count}",
            fuzzyface::dataset::MAX_COUNT
        )));
    }
    fuzzyface::commands::dataset::shard(&format!("{}/{}", shard.0, shard.1))
        .map_err(|e| error(format!("shard: {e}")))?;
    fuzzyface::params::size(&size.to_string()).map_err(|e| error(format!("size: {e}")))?;
    let spec = fuzzyface::dataset::Spec {
        count,
        seed,
        shard,
        size,
    };
    py.detach(|| fuzzyface::dataset::write(&spec, expression::System::default(), &out))
        .map_err(|e| error(format!("{e:#}")))
}
