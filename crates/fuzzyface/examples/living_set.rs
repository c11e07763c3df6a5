//! Renders the living face's tracker set (`scripts/living-report`):
//!
//! - posed stills: head yaws and pitches, gaze left, right, up and down,
//!   and a blink (`still-*.png`);
//! - 30 s of a neutral listener with scripted head gestures and postures,
//!   liveliness on, at 15 frames a second (`frame-NNNNN.png`);
//! - the six emotions at 0.8 with liveliness on, at a moment of the
//!   behaviour (`emotion-*.png`), with the ARKit weights fuzzyface claims;
//!
//! as 384 x 384 front views, with `manifest.json` giving each image's
//! gaze, blink and head angles (and, for the animation, which frames the
//! model's blinks cover).
//!
//! `cargo run --release -p fuzzyface --example living_set -- OUT_DIR`

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use expression::{Emotion, Esv, Liveliness, Motion, Performer, System, Timeline};
use face::Pose;
use fuzzyface::scene::draw::{FaceRenderer, View};
use render::{Image, Options};

const SIZE: u32 = 384;
const FPS: f64 = 15.0;

/// The 30-second listening timeline: a neutral face, liveliness on, and
/// head events big enough for the tracker to follow.
const LISTENING: &str = r#"
duration = 30.0
[[state]]
time = 0.0
state = "listening"
[[head]]
time = 3.0
gesture = "SHAKE"
amplitude = 15.0
repetitions = 2
period = 1.2
[[head]]
time = 8.0
gesture = "NOD"
amplitude = 12.0
repetitions = 2
period = 1.0
[[head]]
time = 12.0
yaw = 20.0
duration = 3.0
[[head]]
time = 17.0
pitch = 12.0
duration = 2.5
[[head]]
time = 21.0
yaw = -18.0
pitch = -8.0
duration = 3.0
[[head]]
time = 26.0
gesture = "TILT_LEFT"
amplitude = 12.0
repetitions = 1
period = 1.5
"#;

fn motion_json(m: &Motion) -> String {
    format!(
        "\"gaze\": [{:.3}, {:.3}], \"blink\": {:.4}, \"head\": [{:.3}, {:.3}, {:.3}]",
        m.gaze_yaw, m.gaze_pitch, m.blink, m.head_yaw, m.head_pitch, m.head_roll
    )
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| fail("usage: living_set OUT_DIR"));
    std::fs::create_dir_all(&out)
        .unwrap_or_else(|e| fail(&format!("{}: cannot create: {e}", out.display())));
    let camera = View::Front.camera();
    let mut options = Options::square(SIZE);
    options.supersample = 2;
    let mut r = FaceRenderer::default();
    let mut image = Image::new(SIZE, SIZE);
    let mut save = |pose: &Pose, file: &str| {
        r.pose(pose);
        r.draw_into(&camera, &options, &mut image);
        image
            .save_png(&out.join(file))
            .unwrap_or_else(|e| fail(&format!("{file}: {e}")));
    };
    let mut json = String::from("{\n\"stills\": [\n");
    let mut stills: Vec<(String, Motion)> = Vec::new();
    for yaw in [-30.0, -20.0, -10.0, 10.0, 20.0, 30.0] {
        stills.push((
            format!("head-yaw{yaw:+}"),
            Motion {
                head_yaw: yaw,
                ..Motion::REST
            },
        ));
    }
    for pitch in [-20.0, -10.0, 10.0, 20.0] {
        stills.push((
            format!("head-pitch{pitch:+}"),
            Motion {
                head_pitch: pitch,
                ..Motion::REST
            },
        ));
    }
    stills.push(("rest".into(), Motion::REST));
    for (name, yaw, pitch) in [
        ("left", 25.0, 0.0),
        ("right", -25.0, 0.0),
        ("up", 0.0, 20.0),
        ("down", 0.0, -20.0),
    ] {
        stills.push((
            format!("gaze-{name}"),
            Motion {
                gaze_yaw: yaw,
                gaze_pitch: pitch,
                ..Motion::REST
            },
        ));
    }
    stills.push((
        "blink".into(),
        Motion {
            blink: 1.0,
            ..Motion::REST
        },
    ));
    for (k, (name, m)) in stills.iter().enumerate() {
        let file = format!("still-{name}.png");
        save(&Pose::NEUTRAL.with_motion(m), &file);
        let _ = writeln!(
            json,
            "  {{\"name\": \"{name}\", \"file\": \"{file}\", {}}}{}",
            motion_json(m),
            if k + 1 < stills.len() { "," } else { "" }
        );
    }
    // The listening animation.
    let system = System::default();
    let timeline =
        Timeline::parse(LISTENING, "listening.toml").unwrap_or_else(|e| fail(&e.to_string()));
    let performer = Performer::new(&system).with_liveliness(Liveliness::default(), 2001);
    let states = performer.timeline(&timeline, FPS);
    json.push_str("],\n\"fps\": 15,\n\"frames\": [\n");
    for (k, s) in states.iter().enumerate() {
        let file = format!("frame-{k:05}.png");
        save(&Pose::from_fmcv(&s.fmcv).with_motion(&s.motion), &file);
        let _ = writeln!(
            json,
            "  {{\"file\": \"{file}\", \"time\": {:.4}, {}}}{}",
            s.time,
            motion_json(&s.motion),
            if k + 1 < states.len() { "," } else { "" }
        );
    }
    // The model's blinks over the whole animation (sampled finely, so a
    // blink between frames counts too), and the frames each one covers.
    let fine = performer.timeline(&timeline, 200.0);
    let mut blinks: Vec<f64> = Vec::new();
    for w in fine.windows(2) {
        if w[0].motion.blink < 0.5 && w[1].motion.blink >= 0.5 {
            blinks.push(w[1].time);
        }
    }
    let list: Vec<String> = blinks.iter().map(|t| format!("{t:.3}")).collect();
    let _ = writeln!(json, "],\n\"blinks\": [{}],", list.join(", "));
    // The emotions with liveliness on, 4.3 s into a listening behaviour.
    json.push_str("\"emotions\": [\n");
    for (k, e) in Emotion::ALL.into_iter().enumerate() {
        let esv = Esv::single(e, 0.8).expect("a valid level");
        let tl = Timeline::parse(&format!("duration = 4.4\n[[state]]\ntime = 0.0\nstate = \"listening\"\n[[key]]\ntime = 0.0\n{} = 0.8\n", e.id()), "e.toml")
            .unwrap_or_else(|err| fail(&err.to_string()));
        let s = performer.timeline(&tl, 10.0).pop().expect("frames");
        debug_assert_eq!(s.felt, esv);
        let file = format!("emotion-{}.png", e.id());
        save(&Pose::from_fmcv(&s.fmcv).with_motion(&s.motion), &file);
        let claims: Vec<String> = s
            .arkit()
            .iter()
            .map(|(n, v)| format!("\"{n}\": {v:.4}"))
            .collect();
        let _ = writeln!(
            json,
            "  {{\"name\": \"{}\", \"file\": \"{file}\", {}, \"arkit\": {{{}}}}}{}",
            e.id(),
            motion_json(&s.motion),
            claims.join(", "),
            if k + 1 < 6 { "," } else { "" }
        );
    }
    json.push_str("]\n}\n");
    write(&out.join("manifest.json"), &json);
    println!(
        "{} stills, {} frames, {} blinks in {}",
        stills.len(),
        states.len(),
        blinks.len(),
        out.display()
    );
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
}

fn fail(msg: &str) -> ! {
    eprintln!("living_set: {msg}");
    std::process::exit(2)
}
