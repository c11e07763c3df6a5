//! Times the visibility pass and the shading pass of a 512 x 512 face frame
//! (fastest and median of 60 runs).
//!
//! `cargo run --release -p fuzzyface --example phases`

use expression::{Emotion, Esv, System};
use face::Pose;
use fuzzyface::scene::draw::{FaceRenderer, View};
use render::{Image, Options};
use std::time::Instant;

fn main() {
    let fmcv = System::default()
        .evaluate(&Esv::single(Emotion::Happiness, 0.8).unwrap())
        .fmcv;
    let mut r = FaceRenderer::default();
    r.pose(&Pose::from_fmcv(&fmcv));
    let camera = View::Front.camera();
    let mut image = Image::new(512, 512);
    let only: Option<u32> = std::env::var("SS").ok().and_then(|v| v.parse().ok());
    for ss in [1, 2, 3]
        .into_iter()
        .filter(|s| only.is_none_or(|o| o == *s))
    {
        let mut o = Options::square(512);
        o.supersample = ss;
        let n = 60;
        let mut vis = Vec::with_capacity(n);
        let mut shade = Vec::with_capacity(n);
        for _ in 0..n {
            let (a, b) = r.draw_timed(&camera, &o, &mut image, Instant::now);
            vis.push(a * 1e3);
            shade.push(b * 1e3);
        }
        // The fastest run is the least disturbed by the machine.
        let best = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            (v[0], v[v.len() / 2])
        };
        let ((vb, vm), (sb, sm)) = (best(&mut vis), best(&mut shade));
        println!(
            "supersample {ss}: visibility {vb:.2} ms (median {vm:.2}), shading {sb:.2} ms (median {sm:.2})"
        );
    }
}
