//! `fuzzyface style`: agent styles (see `expression::style`): list the
//! built-ins, print one as a file to start from, or learn one from
//! examples.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Subcommand;
use expression::style::fit::{calibrate, calibrated, changes, fit, Example, FitOptions};
use expression::{Style, BUILT_IN_STYLES};

use crate::params::flags::{system, SystemArgs};

/// Most examples one fit takes.
pub const MAX_EXAMPLES: usize = 20_000;

#[derive(Subcommand)]
pub enum StyleCommand {
    /// List the built-in styles.
    List,
    /// Print a style (a built-in name or a file) as a TOML file with every
    /// parameter, to start your own from.
    Show {
        #[arg(value_name = "NAME|FILE")]
        style: String,
    },
    /// Draw styles side by side: one row per style, one column per basic
    /// emotion at --intensity.
    Sheet {
        /// The PNG to write.
        #[arg(short = 'o', long = "out", value_name = "FILE.png")]
        out: PathBuf,
        /// The styles, names or files (default: the built-ins).
        #[arg(long, value_name = "NAME|FILE", value_delimiter = ',')]
        styles: Vec<String>,
        #[arg(long, default_value_t = 0.7, value_parser = intensity, allow_negative_numbers = true)]
        intensity: f64,
        /// Each face's size in pixels.
        #[arg(long, default_value_t = 224, value_parser = crate::params::size)]
        size: u32,
        #[command(flatten)]
        system: SystemArgs,
    },
    /// Learn a style from examples: JSON lines of an ESV with what was
    /// shown for it, as an FMCV ("fmcv"), action units ("au") or ARKit
    /// weights ("arkit"). Prints the errors before and after and the
    /// fitted parameters, and writes the style.
    Fit {
        #[arg(value_name = "EXAMPLES.jsonl")]
        examples: PathBuf,
        /// Where to write the fitted style (TOML).
        #[arg(short = 'o', long = "out", value_name = "FILE")]
        out: PathBuf,
        /// The style to start from (its mood, selection, timing and
        /// liveliness are kept).
        #[arg(long, value_name = "NAME|FILE", default_value = "paper")]
        from: String,
        /// ARKit examples of a face tracker reading fuzzyface's own faces
        /// (renders under no style, e.g. `render --happiness 0.7`): the
        /// tracker's scale per shape, learned from them, turns the
        /// examples' ARKit readings into fuzzyface's terms before the fit.
        #[arg(long, value_name = "READINGS.jsonl")]
        calibration: Option<PathBuf>,
        /// The share of examples held out of the fit to test it, 0 to 0.9
        /// (chosen by a shuffle seeded with --seed).
        #[arg(long, default_value_t = 0.2, value_parser = holdout)]
        holdout: f64,
        #[command(flatten)]
        system: SystemArgs,
    },
}

fn intensity(s: &str) -> Result<f64, String> {
    crate::params::unit_text(s, crate::params::Unit::Intensity).map_err(|e| e.to_string())
}

fn holdout(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if (0.0..=0.9).contains(&x) => Ok(x),
        _ => Err(format!(
            "expected a share from 0 to 0.9, found `{}`",
            crate::params::cut(s)
        )),
    }
}

pub fn style(cmd: StyleCommand) -> Result<ExitCode> {
    match cmd {
        StyleCommand::List => {
            for name in BUILT_IN_STYLES {
                crate::outln!("{name}")?;
            }
        }
        StyleCommand::Show { style } => {
            let s = Style::load(&style).map_err(|e| anyhow::anyhow!("{e}"))?;
            crate::io::stdout::print(&s.to_toml())?;
        }
        StyleCommand::Sheet {
            out,
            styles,
            intensity,
            size,
            system: sys,
        } => {
            crate::media::figures::ensure_png_path(&out)?;
            if sys.style.is_some() {
                bail!("--style does not apply to `style sheet`: list the styles with --styles");
            }
            let names: Vec<String> = if styles.is_empty() {
                BUILT_IN_STYLES.iter().map(|s| s.to_string()).collect()
            } else {
                styles
            };
            let styles = names
                .iter()
                .map(|n| Style::load(n).map_err(|e| anyhow::anyhow!("--styles: {e}")))
                .collect::<Result<Vec<_>>>()?;
            crate::media::styles::styles_sheet(&system(&sys)?, &styles, intensity, size, &out)?;
            crate::outln!("{}", out.display())?;
        }
        StyleCommand::Fit {
            examples,
            out,
            from,
            holdout,
            calibration,
            system: sys,
        } => {
            return fit_command(
                &examples,
                &out,
                &from,
                holdout,
                calibration.as_deref(),
                &sys,
            )
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Reads the examples; every bad line is reported with its number.
fn read_examples(path: &Path) -> Result<Vec<Example>> {
    let (file, text) = expression::FileError::read(path).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut out = Vec::new();
    let mut bad = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match crate::params::examples::example(line.as_bytes()) {
            Ok(e) => out.push(e),
            Err(e) => bad.push(format!("{file}:{}: {e}", n + 1)),
        }
        if out.len() > MAX_EXAMPLES {
            bail!("{file}: more than {MAX_EXAMPLES} examples, the most one fit takes");
        }
    }
    if !bad.is_empty() {
        let more = bad.len().saturating_sub(20);
        let mut msg = bad.into_iter().take(20).collect::<Vec<_>>().join("\n");
        if more > 0 {
            msg += &format!("\n... and {more} more bad line(s)");
        }
        bail!("{msg}");
    }
    if out.is_empty() {
        bail!("{file}: no examples; each line is a JSON object with `esv` and one of `fmcv`, `au`, `arkit`");
    }
    Ok(out)
}

fn fit_command(
    examples: &Path,
    out: &Path,
    from: &str,
    holdout: f64,
    calibration: Option<&Path>,
    sys: &SystemArgs,
) -> Result<ExitCode> {
    // --seed seeds the hold-out split (and, as everywhere, tie-breaking).
    let seed = sys.seed;
    if sys.style.is_some() {
        bail!("--style does not apply to `style fit`: give the starting style as --from");
    }
    let from = Style::load(from).map_err(|e| anyhow::anyhow!("--from: {e}"))?;
    let mut ex = read_examples(examples)?;
    let system = system(sys)?;
    if let Some(cal) = calibration {
        let readings = read_examples(cal)?;
        let scale = calibrate(&system, &readings);
        let n = scale.iter().filter(|s| s.is_some()).count();
        if n == 0 {
            bail!("{}: no ARKit shape of fuzzyface's face is read there; give a tracker's ARKit readings of fuzzyface's renders", cal.display());
        }
        crate::outln!("calibration from {}: {n} ARKit shapes, the tracker's scale per shape on fuzzyface's face", cal.display())?;
        ex = calibrated(&ex, &scale);
    }
    let options = FitOptions {
        holdout,
        seed,
        ..FitOptions::default()
    };
    let mut f = fit(&system, &from, &ex, options);
    f.style.name = out
        .file_stem()
        .map_or("fitted".into(), |s| s.to_string_lossy().to_string());
    crate::outln!(
        "{} examples from {}: {} fitted, {} held out (seed {seed})",
        ex.len(),
        examples.display(),
        f.train_count,
        f.holdout_count
    )?;
    crate::outln!(
        "mean absolute error per value shown, from `{}` to the fit:",
        from.name
    )?;
    crate::outln!("  fitted    {:.4} -> {:.4}", f.train_before, f.train)?;
    if let (Some(a), Some(b)) = (f.holdout_before, f.holdout) {
        crate::outln!("  held out  {a:.4} -> {b:.4}")?;
    }
    crate::outln!("{} round(s) of coordinate descent", f.rounds)?;
    let changed = changes(&from, &f.style);
    // What each was: the same names from the fitted style's side.
    let was = changes(&f.style, &from);
    if changed.is_empty() {
        crate::outln!(
            "no parameter changed: the examples fit `{}` as it is",
            from.name
        )?;
    } else {
        crate::outln!("fitted parameters (from -> to):")?;
        let mut small = 0;
        for ((name, v), (_, before)) in changed.iter().zip(&was) {
            // Moves too small to show at 4 decimals are counted.
            if (v - before).abs() < 5e-4 {
                small += 1;
            } else {
                crate::outln!("  {name} {before:.4} -> {v:.4}")?;
            }
        }
        if small > 0 {
            crate::outln!("  and {small} more moved by less than 0.0005")?;
        }
    }
    let text = f.style.to_toml();
    crate::io::write_atomic(out, |w| {
        w.write_all(text.as_bytes())
            .with_context(|| format!("cannot write {}", out.display()))
    })?;
    crate::outln!("wrote {}", out.display())?;
    Ok(ExitCode::SUCCESS)
}
