//! `fuzzyface demo`: the FMCVs of the paper's figures as a table.

use std::fmt::Write as _;
use std::process::ExitCode;

use anyhow::Result;
use expression::Muscle;

use crate::paper::paper_examples;
use crate::params::flags::{system, SystemArgs};

pub fn demo(args: &SystemArgs) -> Result<ExitCode> {
    let system = system(args)?;
    let muscles: Vec<Muscle> = Muscle::ALL.to_vec();
    let mut s = String::new();
    let _ = write!(s, "{:<24} {:<7}", "ESV (paper figure)", "mode");
    for m in &muscles {
        let _ = write!(s, " {:>4}", m.column());
    }
    s.push('\n');
    for example in paper_examples() {
        let x = system.evaluate(&example.esv);
        let _ = write!(s, "{:<24} {:<7}", example.label(), x.mode.name());
        for m in &muscles {
            let v = x.fmcv.get(*m);
            if v == 0.0 {
                let _ = write!(s, " {:>4}", ".");
            } else {
                let _ = write!(s, " {:>4.2}", v);
            }
        }
        s.push('\n');
    }
    crate::io::stdout::print(&s)?;
    crate::outln!("\nColumns are the paper's Table 1 muscles (m1 zygomatic major .. m17 orbicularis oculi orbitalis) and the jaw; `.` is 0.")?;
    crate::outln!(
        "Try: fuzzyface fmcv --sadness 0.7 --fear 0.3    (fuzzyface --help for all commands)"
    )?;
    Ok(ExitCode::SUCCESS)
}
