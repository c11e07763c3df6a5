//! `fuzzyface render`: one face to a PNG.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::params::flags::{system, DisplayArgs, EmotionFlags, SystemArgs};

#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub emotions: EmotionFlags,
    /// Set muscles directly instead: NAME[:left|:right]=VALUE,... with NAME
    /// an id (zygomatic_major), a table column (m1) or jaw.
    #[arg(long, value_name = "LIST", value_parser = crate::params::muscle_list, conflicts_with_all = ["sadness", "happiness", "anger", "fear", "disgust", "surprise"])]
    pub fmcv: Option<crate::params::MuscleSettings>,
    /// Image width and height in pixels.
    #[arg(long, default_value_t = 512, value_parser = crate::params::size, allow_negative_numbers = true)]
    pub size: u32,
    /// Camera: front or three-quarter.
    #[arg(long, default_value = "front", value_parser = crate::params::view)]
    pub view: crate::scene::draw::View,
    /// Anti-aliasing: samples per pixel along each axis (1-4).
    #[arg(long, default_value_t = crate::params::RENDER_SUPERSAMPLE, value_parser = crate::params::supersample, allow_negative_numbers = true)]
    pub supersample: u32,
    /// Transparent background instead of light grey.
    #[arg(long)]
    pub transparent: bool,
    #[command(flatten)]
    pub system: SystemArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
    #[command(flatten)]
    pub look: crate::params::live::LookArgs,
    /// Output PNG file.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: PathBuf,
}

pub fn render(args: &RenderArgs) -> Result<ExitCode> {
    crate::media::figures::ensure_png_path(&args.out)?;
    let pose = match &args.fmcv {
        Some(settings) => settings.pose(),
        None => {
            let system = system(&args.system)?;
            let display = args.display.load()?;
            if let Some((set, mut felt)) = args.emotions.declared_felt()? {
                if let Some(d) = &display {
                    felt.esv = d.apply(&felt.esv);
                }
                let pose = crate::scene::pose_of_shown(&set.show(&system, &felt));
                return draw(args, pose);
            }
            let felt = args.emotions.esv()?;
            let p = expression::Performer::new(&system)
                .with_display(display.as_ref())
                .show(&felt);
            crate::scene::pose_of(&p)
        }
    };
    draw(args, pose)
}

/// Renders `pose` (with the look flags) to the PNG `args.out`.
fn draw(args: &RenderArgs, pose: face::Pose) -> Result<ExitCode> {
    let pose = args.look.apply(pose);
    let mut r = crate::scene::draw::FaceRenderer::default();
    let opts = crate::scene::draw::options(args.size, args.supersample, args.transparent)
        .map_err(|e| anyhow::anyhow!("--size/--supersample: {e}"))?;
    let img = r.render(&pose, args.view, &opts);
    // The process ends here: freeing the rig's and the rasterizer's large
    // arrays one by one would cost a tenth of the command's time (each is
    // its own mapping), and the system frees them all at exit at once.
    std::mem::forget(r);
    crate::media::save_png(&img, &args.out)?;
    crate::outln!("{}", args.out.display())?;
    Ok(ExitCode::SUCCESS)
}
