//! `fuzzyface animate`: a timeline (plus display rules and speech) to an
//! animated GIF, an APNG or a numbered PNG sequence.

use std::sync::Arc;

use anyhow::Result;
use expression::{DisplayRules, Liveliness, System, Timeline, VisemeTrack};

use face::Face;
use rayon::iter::{IntoParallelRefIterator, ParallelIterator};
use render::{Image, Options};

use crate::scene::draw::{FaceRenderer, View};

/// One frame's expression: the felt and displayed ESV, the emotion's
/// expression and the FMCV after speech.
pub type FrameState = expression::Performed;

/// Everything that turns a time into an FMCV.
pub struct Script<'a> {
    pub system: &'a System,
    pub timeline: &'a Timeline,
    pub display: Option<&'a DisplayRules>,
    pub visemes: Option<&'a VisemeTrack>,
    /// The living face's behaviour and its seed ([`Liveliness::STILL`]:
    /// only the timeline's scripted events move).
    pub live: Liveliness,
    pub seed: u64,
    /// The declared emotions beyond the six the timeline may name.
    pub emotions: Option<&'a expression::EmotionSet>,
}

/// Most frames one animation may have (an hour at 25 fps).
pub const MAX_FRAMES: usize = 90_000;

/// An error when the timeline at `fps` has more than [`MAX_FRAMES`] frames.
pub fn check_length(timeline: &Timeline, fps: u32) -> Result<(), String> {
    let n = timeline.frame_count(fps as f64);
    if n > MAX_FRAMES as f64 {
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
            .with_liveliness(self.live, self.seed)
            .with_emotions(self.emotions)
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
        motion: Some((&s.motion, s.state)),
        retargeted: crate::wire::Retargeted {
            fmcv: &s.fmcv,
            sel,
            arkit: Some(s.arkit()),
        },
        sides: None,
        vertices: None,
        declared: s.declared.as_ref(),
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
    pub(crate) options: Options,
    face: Arc<Face>,
    /// Rendered frames `first..first + batch.len()`, each handed out once.
    batch: Vec<Option<Image>>,
    first: usize,
}

impl<'a> Frames<'a> {
    pub fn new(states: &'a [FrameState], view: View, options: &Options) -> Frames<'a> {
        Frames::with_face(states, view, options, Arc::new(super::cache::face()))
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
                |r, &k| {
                    let s = &self.states[k];
                    r.render(&super::pose_of(s).with_motion(&s.motion), view, options)
                },
            )
            .collect()
    }
}
