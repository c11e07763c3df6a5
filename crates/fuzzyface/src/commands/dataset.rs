//! `fuzzyface dataset`: labelled synthetic faces as WebDataset shards (see
//! [`crate::dataset`]).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

#[derive(Args)]
pub struct DatasetArgs {
    /// How many samples the whole data set has (1 to 100,000,000).
    #[arg(long, value_name = "N", value_parser = count)]
    pub count: u64,
    /// The data set's seed: sample i depends on the seed and i alone.
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = crate::params::seed)]
    pub seed: u64,
    /// Write only shard I of K (0-based): the samples I*N/K to (I+1)*N/K-1.
    #[arg(long, value_name = "I/K", default_value = "0/1", value_parser = shard)]
    pub shard: (u64, u64),
    /// Image width and height in pixels.
    #[arg(long, default_value_t = 256, value_parser = crate::params::size, allow_negative_numbers = true)]
    pub size: u32,
    /// The directory the shard's tar and manifest go into (made if missing).
    #[arg(long = "out", short = 'o', value_name = "DIR")]
    pub out: PathBuf,
}

fn count(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(n) if (1..=crate::dataset::MAX_COUNT).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a sample count from 1 to {}, found `{}`",
            crate::dataset::MAX_COUNT,
            crate::params::cut(s)
        )),
    }
}

/// `I/K` with `I < K`.
pub fn shard(s: &str) -> Result<(u64, u64), String> {
    let bad = || {
        format!(
            "expected I/K, shard I of K counted from 0 (such as 0/4 to 3/4), found `{}`",
            crate::params::cut(s)
        )
    };
    let (i, k) = s.split_once('/').ok_or_else(bad)?;
    let (i, k) = (
        i.trim().parse::<u64>().map_err(|_| bad())?,
        k.trim().parse::<u64>().map_err(|_| bad())?,
    );
    if k == 0 || i >= k || k > crate::dataset::MAX_COUNT {
        return Err(bad());
    }
    Ok((i, k))
}

pub fn dataset(args: &DatasetArgs) -> Result<ExitCode> {
    let spec = crate::dataset::Spec {
        count: args.count,
        seed: args.seed,
        shard: args.shard,
        size: args.size,
    };
    let r = spec.range();
    let tar = crate::dataset::write(&spec, expression::System::default(), &args.out)?;
    crate::outln!(
        "{} ({} samples, {} to {}, of {} with seed {})",
        tar.display(),
        r.end - r.start,
        r.start,
        r.end.saturating_sub(1),
        spec.count,
        spec.seed
    )?;
    Ok(ExitCode::SUCCESS)
}
