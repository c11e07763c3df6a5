//! `fuzzyface animate`: a timeline (plus display rules and speech) to an
//! animated GIF, an APNG or a numbered PNG sequence.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use expression::{DisplayRules, System, Timeline, VisemeTrack};
use std::sync::Arc;

use face::{Activation, Face};
use rayon::prelude::*;
use render::{Image, Options};

use crate::draw::{FaceRenderer, View};

/// Where the frames go, chosen by the `-o` path.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    Gif(PathBuf),
    Apng(PathBuf),
    /// A directory of `frame-00000.png`, ...
    Frames(PathBuf),
}

impl Output {
    pub fn from_path(path: &Path) -> Result<Output> {
        let text = path.to_string_lossy();
        if text.ends_with('/') || path.is_dir() {
            return Ok(Output::Frames(path.to_path_buf()));
        }
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase) {
            Some(e) if e == "gif" => Ok(Output::Gif(path.to_path_buf())),
            Some(e) if e == "png" => Ok(Output::Apng(path.to_path_buf())),
            _ => bail!(
                "-o {}: expected an animated .gif, an animated .png (APNG), or a directory ending in / for a PNG sequence",
                path.display()
            ),
        }
    }
}

/// One frame's expression: the felt and displayed ESV, the emotion's
/// expression and the FMCV after speech.
pub type FrameState = expression::Performed;

/// Everything that turns a time into an FMCV.
pub struct Script<'a> {
    pub system: &'a System,
    pub timeline: &'a Timeline,
    pub display: Option<&'a DisplayRules>,
    pub visemes: Option<&'a VisemeTrack>,
}

/// Most frames one animation may have (an hour at 25 fps).
pub const MAX_FRAMES: usize = 90_000;

/// An error when the timeline at `fps` has more than [`MAX_FRAMES`] frames.
pub fn check_length(timeline: &Timeline, fps: u32) -> Result<(), String> {
    let n = timeline.frame_count(fps as f64);
    if n > MAX_FRAMES {
        Err(format!(
            "{} s at {fps} fps is {n} frames, more than {MAX_FRAMES}; shorten the timeline or lower --fps",
            timeline.duration
        ))
    } else {
        Ok(())
    }
}

impl Script<'_> {
    /// Every frame at `fps` (see [`expression::Performer`]).
    pub fn states(&self, fps: u32) -> Vec<FrameState> {
        expression::Performer::new(self.system)
            .with_display(self.display)
            .with_visemes(self.visemes)
            .timeline(self.timeline, fps as f64)
    }
}

/// One JSON line of `--fmcv-out`.
pub fn state_line(k: usize, s: &FrameState, sel: crate::wire::Outputs) -> String {
    crate::wire::Line {
        frame: Some((k, s.time)),
        expression: Some(&s.expression),
        shown: Some((&s.felt, &s.displayed)),
        speech: Some(s.speech),
        rigs: crate::wire::Rigs { fmcv: &s.fmcv, sel },
        vertices: None,
    }
    .text()
}

/// A progress bar on stderr that stays hidden when stderr is not a
/// terminal.
pub fn progress(len: usize, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frames, {eta} left")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}

/// Renders the frames of `states` in batches of a few per core, in
/// parallel, so an animation of any length needs memory for a few frames
/// only and both cores are busy. Frames come out in order.
pub struct Frames<'a> {
    states: &'a [FrameState],
    view: View,
    options: Options,
    face: Arc<Face>,
    /// Rendered frames `first..first + batch.len()`, each handed out once.
    batch: Vec<Option<Image>>,
    first: usize,
}

impl<'a> Frames<'a> {
    pub fn new(states: &'a [FrameState], view: View, options: &Options) -> Frames<'a> {
        Frames::with_face(states, view, options, Arc::new(Face::new()))
    }

    /// As [`Frames::new`], on a face already built.
    pub fn with_face(
        states: &'a [FrameState],
        view: View,
        options: &Options,
        face: Arc<Face>,
    ) -> Frames<'a> {
        Frames {
            states,
            view,
            options: *options,
            face,
            batch: Vec::new(),
            first: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.states.len()
    }

    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Frame `k`. Sequential calls render ahead in parallel batches; a
    /// call out of order, or for a frame already handed out, renders a new
    /// batch from `k`.
    pub fn render(&mut self, k: usize) -> Image {
        let ready = k >= self.first
            && k < self.first + self.batch.len()
            && self.batch[k - self.first].is_some();
        if !ready {
            let n = (2 * rayon::current_num_threads()).max(1);
            let end = (k + n).min(self.states.len());
            self.batch = self
                .render_set(&(k..end).collect::<Vec<_>>())
                .into_iter()
                .map(Some)
                .collect();
            self.first = k;
        }
        self.batch[k - self.first]
            .take()
            .expect("the batch holds frame k")
    }

    /// Frames `ks`, rendered in parallel, in that order.
    pub fn render_set(&self, ks: &[usize]) -> Vec<Image> {
        let (face, view, options) = (&self.face, self.view, &self.options);
        ks.par_iter()
            .map_init(
                || FaceRenderer::new(face.clone()),
                |r, &k| r.render(&Activation::from_fmcv(&self.states[k].fmcv), view, options),
            )
            .collect()
    }
}

/// One palette for the whole animation, from pixels of frames spread over
/// it, so colours do not flicker between frames; a 32 x 32 x 32 lookup
/// table maps pixels to it.
struct Palette {
    rgb: Vec<u8>,
    lut: Vec<u8>,
}

impl Palette {
    /// From up to 9 frames spread evenly over the animation.
    fn new(frames: &Frames) -> Palette {
        let n = frames.len();
        let picks: Vec<usize> = if n <= 9 {
            (0..n).collect()
        } else {
            (0..9).map(|i| i * (n - 1) / 8).collect()
        };
        let mut sample = Vec::new();
        for img in frames.render_set(&picks) {
            for px in img.rgba.chunks_exact(4).step_by(3) {
                sample.extend_from_slice(&[px[0], px[1], px[2], 255]);
            }
        }
        let nq = color_quant::NeuQuant::new(10, 256, &sample);
        let rgb = nq.color_map_rgb();
        let mut lut = vec![0u8; 32 * 32 * 32];
        for (i, slot) in lut.iter_mut().enumerate() {
            let (r, g, b) = ((i >> 10) & 31, (i >> 5) & 31, i & 31);
            let c = |x: usize| (x * 8 + 4) as u8;
            *slot = nq.index_of(&[c(r), c(g), c(b), 255]) as u8;
        }
        Palette { rgb, lut }
    }

    fn index(&self, px: &[u8]) -> u8 {
        let i =
            ((px[0] as usize >> 3) << 10) | ((px[1] as usize >> 3) << 5) | (px[2] as usize >> 3);
        self.lut[i]
    }
}

/// GIF delays are in hundredths of a second.
pub fn gif_delay(fps: u32) -> u16 {
    ((100.0 / fps as f64).round() as u16).max(1)
}

fn cannot_write(path: &Path) -> impl Fn() -> String + '_ {
    move || format!("cannot write {}", path.display())
}

pub fn write_gif(
    path: &Path,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<()> {
    if frames.is_empty() {
        bail!("no frames to write");
    }
    let size = frames.options.width;
    let palette = Palette::new(frames);
    let file = File::create(path).with_context(cannot_write(path))?;
    let mut enc = gif::Encoder::new(BufWriter::new(file), size as u16, size as u16, &palette.rgb)
        .with_context(cannot_write(path))?;
    enc.set_repeat(gif::Repeat::Infinite)?;
    let delay = gif_delay(fps);
    let mut indices = vec![0u8; size as usize * size as usize];
    for k in 0..frames.len() {
        let img = frames.render(k);
        for (d, px) in indices.iter_mut().zip(img.rgba.chunks_exact(4)) {
            *d = palette.index(px);
        }
        let frame = gif::Frame {
            width: size as u16,
            height: size as u16,
            delay,
            buffer: std::borrow::Cow::Borrowed(&indices),
            ..gif::Frame::default()
        };
        enc.write_frame(&frame).with_context(cannot_write(path))?;
        bar.inc(1);
    }
    Ok(())
}

pub fn write_apng(
    path: &Path,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<()> {
    let size = frames.options.width;
    let file = File::create(path).with_context(cannot_write(path))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), size, size);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_animated(frames.len() as u32, 0)?;
    enc.set_frame_delay(1, fps as u16)?;
    let mut w = enc.write_header().with_context(cannot_write(path))?;
    for k in 0..frames.len() {
        w.write_image_data(&frames.render(k).rgba)
            .with_context(cannot_write(path))?;
        bar.inc(1);
    }
    w.finish().with_context(cannot_write(path))?;
    Ok(())
}

pub fn write_sequence(
    dir: &Path,
    frames: &mut Frames,
    bar: &indicatif::ProgressBar,
) -> Result<usize> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
    for k in 0..frames.len() {
        frames
            .render(k)
            .save_png(&dir.join(format!("frame-{k:05}.png")))?;
        bar.inc(1);
    }
    Ok(frames.len())
}

/// Renders and writes the frames where `output` says; returns what to
/// print.
pub fn write(
    output: &Output,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<String> {
    match output {
        Output::Gif(p) => {
            write_gif(p, frames, fps, bar)?;
            Ok(p.display().to_string())
        }
        Output::Apng(p) => {
            write_apng(p, frames, fps, bar)?;
            Ok(p.display().to_string())
        }
        Output::Frames(d) => {
            let n = write_sequence(d, frames, bar)?;
            Ok(format!(
                "{} ({n} frames, frame-00000.png .. frame-{:05}.png)",
                d.display(),
                n.saturating_sub(1)
            ))
        }
    }
}

/// Writes `--fmcv-out`.
pub fn write_track(path: &Path, states: &[FrameState], sel: crate::wire::Outputs) -> Result<()> {
    let file = File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = BufWriter::new(file);
    for (k, s) in states.iter().enumerate() {
        writeln!(w, "{}", state_line(k, s, sel))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))
}
