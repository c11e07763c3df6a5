//! Renders the tracker set of `scripts/face-report`: the neutral face, each
//! muscle alone at 1.0 (both sides), the six emotions at 0.3, 0.6 and 1.0 and
//! the 15 blends at 0.8/0.8 through the paper's strict mode selection
//! (`--strict-paper`), the same blends through the smooth default
//! (`smooth-*`), and seeded random FMCVs, as 512 x 512 front views
//! at the default quality, with `manifest.json` giving each image's FMCV
//! and the ARKit weights fuzzyface claims for it.
//!
//! `cargo run --release -p fuzzyface --example face_set -- OUT_DIR [--random N]`

use std::fmt::Write as _;
use std::path::PathBuf;

use expression::{arkit, Config, Emotion, Esv, Fmcv, Muscle, System};
use face::Pose;
use fuzzyface::scene::draw::{FaceRenderer, View};
use render::{Image, Options};

struct Item {
    name: String,
    kind: &'static str,
    fmcv: Fmcv,
}

/// SplitMix64: a small seeded generator, so the random set is the same on
/// every run.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// A random FMCV like a real expression: 2-5 muscles on, the rest off.
fn random_fmcv(state: &mut u64) -> Fmcv {
    let mut v = [0.0; 18];
    let n = 2 + (splitmix(state) * 4.0) as usize;
    for _ in 0..n {
        let m = ((splitmix(state) * 18.0) as usize).min(17);
        v[m] = 0.3 + 0.7 * splitmix(state);
    }
    Fmcv::new(v).expect("values in [0, 1]")
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut out: Option<PathBuf> = None;
    let mut random = 100usize;
    while let Some(a) = args.next() {
        if a == "--random" {
            random = args
                .next()
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| fail("--random takes a count, e.g. --random 100"));
        } else if out.is_none() {
            out = Some(PathBuf::from(a));
        } else {
            fail(&format!("unexpected argument `{a}`"));
        }
    }
    let out = out.unwrap_or_else(|| fail("usage: face_set OUT_DIR [--random N]"));
    std::fs::create_dir_all(&out)
        .unwrap_or_else(|e| fail(&format!("{}: cannot create: {e}", out.display())));

    let system = System::new(&expression::RuleBase::embedded(), Config::strict_paper());
    let mut items = vec![Item {
        name: "neutral".into(),
        kind: "neutral",
        fmcv: Fmcv::NEUTRAL,
    }];
    for m in Muscle::ALL {
        items.push(Item {
            name: m.column(),
            kind: "muscle",
            fmcv: Fmcv::NEUTRAL.with(m, 1.0).expect("1.0 is valid"),
        });
    }
    for e in Emotion::ALL {
        // 0.3 is the subtle set (kept out of say = show's overall figure).
        for (level, kind) in [(0.3, "subtle"), (0.6, "emotion"), (1.0, "emotion")] {
            let esv = Esv::single(e, level).expect("valid level");
            items.push(Item {
                name: format!("{}-{level:.1}", e.id()),
                kind,
                fmcv: system.evaluate(&esv).fmcv,
            });
        }
    }
    // The blends through the paper's strict selection, then through the
    // smooth default (the CLI's default), where ties share the face
    // instead of one emotion taking it.
    let smooth = System::default();
    for (prefix, system) in [("", &system), ("smooth-", &smooth)] {
        for (a, b) in Emotion::pairs() {
            let esv = Esv::single(a, 0.8)
                .and_then(|x| x.with(b, 0.8))
                .expect("valid levels");
            items.push(Item {
                name: format!("{prefix}{}+{}", a.id(), b.id()),
                kind: "blend",
                fmcv: system.evaluate(&esv).fmcv,
            });
        }
    }
    let mut state = 0x5EED_F00Du64;
    for k in 0..random {
        items.push(Item {
            name: format!("random-{k:03}"),
            kind: "random",
            fmcv: random_fmcv(&mut state),
        });
    }

    let camera = View::Front.camera();
    let options = {
        let mut o = Options::square(512);
        o.supersample = 3;
        o
    };
    let mut r = FaceRenderer::default();
    let mut image = Image::new(512, 512);
    let mut json = String::from("[\n");
    for (k, item) in items.iter().enumerate() {
        r.pose(&Pose::from_fmcv(&item.fmcv));
        r.draw_into(&camera, &options, &mut image);
        let file = format!("{}.png", item.name);
        image
            .save_png(&out.join(&file))
            .unwrap_or_else(|e| fail(&format!("{file}: {e}")));
        let fmcv: Vec<String> = item
            .fmcv
            .iter()
            .map(|(m, v)| format!("\"{}\": {v:.4}", m.column()))
            .collect();
        let claims: Vec<String> = arkit(&item.fmcv)
            .iter()
            .map(|(n, v)| format!("\"{n}\": {v:.4}"))
            .collect();
        let _ = writeln!(
            json,
            "  {{\"name\": \"{}\", \"kind\": \"{}\", \"file\": \"{file}\", \"fmcv\": {{{}}}, \"arkit\": {{{}}}}}{}",
            item.name,
            item.kind,
            fmcv.join(", "),
            claims.join(", "),
            if k + 1 < items.len() { "," } else { "" }
        );
    }
    json.push_str("]\n");
    let manifest = out.join("manifest.json");
    std::fs::write(&manifest, json)
        .unwrap_or_else(|e| fail(&format!("{}: {e}", manifest.display())));
    println!("{} images in {}", items.len(), out.display());
}

fn fail(msg: &str) -> ! {
    eprintln!("face_set: {msg}");
    std::process::exit(2)
}
