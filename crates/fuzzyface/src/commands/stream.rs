//! `fuzzyface stream`: ARKit blendshape weights over OSC (UDP) at a fixed
//! rate, for avatar apps: the VMC protocol (VSeeFace, Warudo, VNyan and
//! other VMC receivers) or plain per-shape OSC addresses. The source is a
//! timeline played in real time, or ESV JSON lines from stdin (the newest
//! line is sent at each tick), so an agent can pipe its emotions live.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::Args;

use crate::params::flags::{system, timeline_performance, DisplayArgs, SpeechArgs, SystemArgs};
use crate::stream::osc::{Protocol, Source, Stream};

#[derive(Args)]
pub struct StreamArgs {
    /// Where to send: HOST:PORT (VMC receivers listen on 39539 by default).
    #[arg(long, value_name = "HOST:PORT")]
    pub osc: String,
    #[arg(long, value_enum, default_value = "vmc")]
    pub protocol: Protocol,
    /// Play this timeline (TOML, or a BML block: `.xml`, also as --bml)
    /// in real time, then stop. `--bml -` plays BML blocks from stdin as
    /// they come, each ended by its closing `</bml>`, and prints their
    /// BML feedback on stdout.
    #[arg(
        long,
        visible_alias = "bml",
        value_name = "TIMELINE",
        conflicts_with = "jsonl"
    )]
    pub timeline: Option<PathBuf>,
    /// Read ESV JSON lines from stdin; each tick sends the newest. Stops at
    /// the end of the input.
    #[arg(long)]
    pub jsonl: bool,
    /// Frames per second sent.
    #[arg(long, default_value_t = 30, value_parser = crate::params::fps, allow_negative_numbers = true)]
    pub rate: u32,
    /// Speech over the --timeline.
    #[command(flatten)]
    pub speech: SpeechArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
    #[command(flatten)]
    pub still: crate::params::live::StillArg,
    #[command(flatten)]
    pub system: SystemArgs,
    /// An emotion set file (TOML) declaring the emotions beyond the six
    /// that --jsonl lines may name; default: the built-in one.
    #[arg(long = "emotions", value_name = "FILE")]
    pub emotion_set: Option<PathBuf>,
}

pub fn run(args: &StreamArgs) -> Result<ExitCode> {
    if args.timeline.is_none() && !args.jsonl {
        bail!("give --timeline FILE or --jsonl (ESV lines on stdin) as the source");
    }
    let blocks = args.timeline.as_deref() == Some(std::path::Path::new("-"));
    if blocks && args.speech.is_set() {
        bail!("--say and --visemes speak over a --timeline file; BML blocks from stdin carry their own <speech>");
    }
    if args.timeline.is_none() && args.speech.is_set() {
        bail!("--say and --visemes speak over a --timeline; ESV lines carry no speech");
    }
    let to = crate::params::osc_target(&args.osc)?;
    let system = system(&args.system)?;
    let display = args.display.load()?;
    // The set's emotions may be named by lines, timelines and blocks.
    let emotions = crate::params::flags::emotion_set(args.emotion_set.as_deref())?;
    let source = match &args.timeline {
        Some(_) if blocks => Source::Blocks,
        Some(path) => Source::Frames(
            timeline_performance(
                path,
                args.rate,
                &system,
                display.as_ref(),
                &args.speech,
                args.still.liveliness(),
                &emotions,
            )?
            .0,
        ),
        None => Source::Lines,
    };
    let stream = Stream {
        emotions,
        to,
        protocol: args.protocol,
        rate: args.rate,
        system: &system,
        display: display.as_ref(),
        live: args.still.liveliness(),
    };
    crate::stream::osc::run(&stream, source)
}
