//! `fuzzyface animate`: a timeline to an animated GIF, APNG or PNG frames.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use expression::{Timeline, VisemeTrack};

use crate::commands::*;

#[derive(Args)]
pub struct AnimateArgs {
    /// Timeline file (TOML); `fuzzyface examples` writes one.
    #[arg(value_name = "TIMELINE")]
    pub timeline: PathBuf,
    /// Frames per second.
    #[arg(long, default_value_t = 25, value_parser = crate::params::fps, allow_negative_numbers = true)]
    pub fps: u32,
    /// Frame width and height in pixels.
    #[arg(long, default_value_t = 256, value_parser = crate::params::size, allow_negative_numbers = true)]
    pub size: u32,
    /// Camera: front or three-quarter.
    #[arg(long, default_value = "front", value_parser = crate::params::view)]
    pub view: crate::draw::View,
    /// Anti-aliasing: samples per pixel along each axis (1-4).
    #[arg(long, default_value_t = 2, value_parser = crate::params::supersample, allow_negative_numbers = true)]
    pub supersample: u32,
    #[command(flatten)]
    pub display: DisplayArgs,
    /// Viseme track (`TIME VISEME` lines); `fuzzyface examples` writes one.
    #[arg(long, value_name = "TRACK", conflicts_with = "say")]
    pub visemes: Option<PathBuf>,
    /// Say this English text (read into visemes by spelling rules); a
    /// --visemes track from an aligner or TTS is more exact.
    #[arg(long, value_name = "TEXT")]
    pub say: Option<String>,
    /// When --say starts, in seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 0.0,
        requires = "say",
        allow_negative_numbers = true
    )]
    pub say_at: f64,
    /// Also write one JSON line per frame: time, felt and displayed ESV,
    /// mode, speech weight and FMCV.
    #[arg(long, value_name = "FILE")]
    pub fmcv_out: Option<PathBuf>,
    /// What --fmcv-out reports: the FMCV, FACS action units, ARKit
    /// blendshapes, or all.
    #[arg(long, value_enum, default_value = "fmcv")]
    pub output: Outputs,
    #[command(flatten)]
    pub system: SystemArgs,
    /// Output: out.gif, out.png (APNG), or DIR/ for frame-00000.png, ...
    #[arg(short = 'o', long = "out", value_name = "PATH")]
    pub out: PathBuf,
}

pub fn animate(args: &AnimateArgs) -> Result<ExitCode> {
    use crate::animate::*;
    use crate::output::{write, write_track, Output};
    let output = Output::from_path(&args.out)?;
    let timeline = Timeline::load(&args.timeline).map_err(|e| anyhow::anyhow!("{e}"))?;
    crate::animate::check_length(&timeline, args.fps)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.timeline.display()))?;
    let opts = crate::figures::options(args.size, args.supersample, false)
        .map_err(|e| anyhow::anyhow!("--size/--supersample: {e}"))?;
    let display = args.display.load()?;
    let visemes = match (&args.visemes, &args.say) {
        (Some(p), _) => Some(VisemeTrack::load(p).map_err(|e| anyhow::anyhow!("--visemes: {e}"))?),
        (None, Some(text)) => Some(
            VisemeTrack::from_text(text, args.say_at)
                .map_err(|e| anyhow::anyhow!("--say/--say-at: {e}"))?,
        ),
        (None, None) => None,
    };
    let system = system(&args.system)?;
    let script = Script {
        system: &system,
        timeline: &timeline,
        display: display.as_ref(),
        visemes: visemes.as_ref(),
    };
    let states = script.states(args.fps);
    if let Some(p) = &args.fmcv_out {
        write_track(p, &states, args.output)?;
    }
    let bar = progress(states.len(), "rendering");
    let mut frames = Frames::new(&states, args.view, &opts);
    let written = write(&output, &mut frames, args.fps, &bar)?;
    bar.finish_and_clear();
    crate::outln!("{written}")?;
    if let Some(p) = &args.fmcv_out {
        crate::outln!("{}", p.display())?;
    }
    Ok(ExitCode::SUCCESS)
}
