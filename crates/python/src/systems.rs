//! The rule systems the calls ask for (`strict_paper`, `rules`, `style`),
//! built as the CLI builds them (`fuzzyface::params::flags::system`) and
//! kept: a system over the same files, unchanged since (by size and
//! modification time), is built once per process.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::SystemTime;

use expression::{EmotionSet, System};
use fuzzyface::params::flags::SystemArgs;
use pyo3::PyResult;

use crate::error;

/// What a call asks for.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    strict_paper: bool,
    rules: Option<(PathBuf, Stamp)>,
    style: Option<(String, Stamp)>,
}

/// A file's or a directory's size and modification time (none for a name).
type Stamp = Option<(u64, SystemTime)>;

fn stamp(p: &Path) -> Stamp {
    let m = std::fs::metadata(p).ok()?;
    Some((m.len(), m.modified().ok()?))
}

/// The system for these arguments, from the cache or built.
pub(crate) fn system(
    strict_paper: bool,
    rules: Option<&Path>,
    style: Option<&str>,
) -> PyResult<Arc<System>> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<System>>>> = OnceLock::new();
    // The embedded rules, no style: kept apart, no file to look at.
    static PLAIN: [OnceLock<Arc<System>>; 2] = [OnceLock::new(), OnceLock::new()];
    if rules.is_none() && style.is_none() {
        if let Some(s) = PLAIN[usize::from(strict_paper)].get() {
            return Ok(s.clone());
        }
    }
    let key = Key {
        strict_paper,
        rules: rules.map(|r| (r.to_path_buf(), stamp(r))),
        style: style.map(|s| (s.to_string(), stamp(Path::new(s)))),
    };
    let cache = CACHE.get_or_init(Default::default);
    if let Some(s) = cache.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
        return Ok(s.clone());
    }
    let args = SystemArgs {
        rules: rules.map(Path::to_path_buf),
        defuzz: None,
        threshold: expression::DEFAULT_THRESHOLD,
        seed: expression::DEFAULT_SEED,
        strict_paper,
        style: style.map(str::to_string),
    };
    let built = fuzzyface::params::flags::system(&args).map_err(|e| {
        error(
            format!("{e:#}")
                .replace("--style", "style")
                .replace("--rules", "rules"),
        )
    })?;
    let built = Arc::new(built);
    let mut c = cache.lock().unwrap_or_else(|e| e.into_inner());
    // A notebook that edits its files should not grow the cache forever.
    if c.len() >= 64 {
        c.clear();
    }
    c.insert(key, built.clone());
    if rules.is_none() && style.is_none() {
        let _ = PLAIN[usize::from(strict_paper)].set(built.clone());
    }
    Ok(built)
}

/// The built-in emotion set: the six and pain, contempt, embarrassment,
/// pride and amusement.
pub(crate) fn emotions() -> &'static EmotionSet {
    static SET: OnceLock<EmotionSet> = OnceLock::new();
    SET.get_or_init(EmotionSet::built_in)
}
