//! The paper's emotions on the face: ESV -> rules -> FMCV -> pose. The face
//! crate tests each muscle alone; these test what the rules make of it.

use expression::{Config, Emotion, Esv, RuleBase, System};
use face::{Face, Landmark, Pose, Side, Tag};
use glam::Vec3;
use std::sync::OnceLock;

fn face() -> &'static Face {
    static FACE: OnceLock<Face> = OnceLock::new();
    FACE.get_or_init(Face::new)
}

const MM: f32 = 0.1;

/// The face at `e` = 0.9: how far each landmark moved from rest.
struct Shown(Vec<Vec3>);

impl Shown {
    fn of(e: Emotion) -> Shown {
        let x = System::default().evaluate(&Esv::single(e, 0.9).unwrap());
        Shown(face().pose(&x.fmcv))
    }
    fn d(&self, l: Landmark) -> Vec3 {
        let v = face().landmark(l) as usize;
        self.0[v] - face().mesh().positions[v]
    }
    /// Rest and posed vertical distance from `b` up to `a`.
    fn gap(&self, a: Landmark, b: Landmark) -> (f32, f32) {
        let (a, b) = (face().landmark(a) as usize, face().landmark(b) as usize);
        let rest = &face().mesh().positions;
        (rest[a].y - rest[b].y, self.0[a].y - self.0[b].y)
    }
}

/// `check(side, sign)` for the left (+1) and the right (-1) side.
fn each_side(check: impl Fn(Side, f32)) {
    for side in Side::BOTH {
        check(side, side.sign());
    }
}

#[test]
fn happiness_lifts_the_lip_corners_and_cheeks() {
    let m = Shown::of(Emotion::Happiness);
    each_side(|s, _| {
        assert!(m.d(Landmark::LipCorner(s)).y > 2.0 * MM);
        assert!(m.d(Landmark::Cheek(s)).y > 1.0 * MM);
    });
}

#[test]
fn sadness_lifts_the_inner_brows_and_lowers_the_lip_corners() {
    let m = Shown::of(Emotion::Sadness);
    each_side(|s, _| {
        let brow = m.d(Landmark::InnerBrow(s));
        assert!(brow.y > 1.0 * MM, "{brow}");
        assert!(m.d(Landmark::LipCorner(s)).y < -MM);
    });
}

#[test]
fn surprise_lifts_the_brows_opens_the_eyes_and_drops_the_jaw() {
    let m = Shown::of(Emotion::Surprise);
    each_side(|s, _| {
        assert!(m.d(Landmark::InnerBrow(s)).y > 3.0 * MM);
        assert!(m.d(Landmark::OuterBrow(s)).y > 3.0 * MM);
        assert!(m.d(Landmark::UpperLid(s)).y > 1.0 * MM);
    });
    assert!(m.d(Landmark::Chin).y < -1.0);
}

#[test]
fn fear_lifts_and_draws_the_brows_widens_the_eyes_and_stretches_the_lips() {
    let m = Shown::of(Emotion::Fear);
    each_side(|s, sign| {
        let d = m.d(Landmark::InnerBrow(s));
        assert!(d.y > 1.0 * MM, "{d}");
        assert!(d.x * sign < 0.0, "inner brows drawn together: {d}");
        let (rest, posed) = m.gap(Landmark::UpperLid(s), Landmark::LowerLid(s));
        assert!(posed > rest, "{rest} -> {posed}");
    });
    let corners = |p: &dyn Fn(usize) -> Vec3| {
        p(face().landmark(Landmark::LipCorner(Side::Left)) as usize).x
            - p(face().landmark(Landmark::LipCorner(Side::Right)) as usize).x
    };
    let rest = corners(&|v| face().mesh().positions[v]);
    let posed = corners(&|v| m.0[v]);
    assert!(posed > rest + 2.0 * MM, "{rest} -> {posed}");
}

#[test]
fn anger_lowers_and_draws_the_brows_and_narrows_the_eyes() {
    let m = Shown::of(Emotion::Anger);
    each_side(|s, sign| {
        let d = m.d(Landmark::InnerBrow(s));
        assert!(d.y < -MM && d.x * sign < -MM, "{d}");
        let (rest, posed) = m.gap(Landmark::UpperLid(s), Landmark::LowerLid(s));
        assert!(posed < rest, "{rest} -> {posed}");
    });
}

#[test]
fn disgust_lifts_the_upper_lip_and_wrinkles_the_nose() {
    let m = Shown::of(Emotion::Disgust);
    assert!(m.d(Landmark::UpperLip).y > 1.0 * MM);
    each_side(|s, _| assert!(m.d(Landmark::NostrilWing(s)).y > 1.0 * MM));
}

/// No emotion folds the skin: the six at 0.3, 0.6 and 1.0 and the 15
/// blends at 0.8/0.8, through the paper's rules. (Each muscle, every
/// muscle at once and random FMCVs and poses: the face crate's
/// `no_pose_folds_the_skin`.)
#[test]
fn no_emotion_or_blend_folds_the_skin() {
    let system = System::default();
    let mut esvs: Vec<(String, Esv)> = Vec::new();
    for e in Emotion::ALL {
        for level in [0.3, 0.6, 1.0] {
            esvs.push((format!("{e} {level}"), Esv::single(e, level).unwrap()));
        }
    }
    for (a, b) in Emotion::pairs() {
        let esv = Esv::single(a, 0.8).unwrap().with(b, 0.8).unwrap();
        esvs.push((format!("{a}+{b}"), esv));
    }
    let folding: Vec<String> = esvs
        .iter()
        .filter_map(|(name, esv)| {
            let a = Pose::from_fmcv(&system.evaluate(esv).fmcv);
            let n = face().folded_triangles(&face().deform(&a)).len();
            (n > 0).then(|| format!("{name}: {n} triangles"))
        })
        .collect();
    assert!(folding.is_empty(), "poses that fold the skin: {folding:#?}");
}

/// No vertex may move more than this fraction of the face width from one
/// frame to the next when every emotion changes by at most 0.01 per frame
/// (smooth mode selection).
const MAX_FRAME_MOVE: f32 = 0.005;

#[test]
fn slow_emotion_changes_move_the_face_a_little_per_frame() {
    let mesh = face().mesh();
    let width = mesh
        .positions
        .iter()
        .zip(&mesh.tags)
        .filter(|(_, t)| **t == Tag::Skin)
        .map(|(p, _)| p.x.abs())
        .fold(0.0f32, f32::max)
        * 2.0;
    let smooth = System::default();
    let strict = System::new(&RuleBase::embedded(), Config::strict_paper());
    let e = |pairs: &[(Emotion, f64)]| {
        pairs
            .iter()
            .fold(Esv::NEUTRAL, |v, &(k, x)| v.with(k, x).unwrap())
    };
    use Emotion::{Anger, Disgust, Fear, Happiness, Sadness, Surprise};
    let steps = |n: usize| (0..=n).map(move |k| k as f64 / n as f64);
    let tracks: Vec<Vec<Esv>> = vec![
        steps(100).map(|x| e(&[(Surprise, x)])).collect(),
        steps(100).map(|x| e(&[(Happiness, x)])).collect(),
        steps(100)
            .map(|x| e(&[(Anger, 0.8), (Disgust, x)]))
            .collect(),
        steps(50)
            .map(|x| e(&[(Sadness, 0.4 + 0.5 * x), (Fear, 0.9 - 0.5 * x)]))
            .collect(),
        steps(50)
            .map(|x| {
                e(&[
                    (Happiness, 0.9),
                    (Surprise, 0.6 - 0.25 * x),
                    (Fear, 0.35 + 0.5 * x),
                ])
            })
            .collect(),
    ];
    let worst = |s: &System| {
        let mut worst = 0.0f32;
        for t in &tracks {
            let mut prev = face().pose(&s.evaluate(&t[0]).fmcv);
            for esv in &t[1..] {
                let p = face().pose(&s.evaluate(esv).fmcv);
                for (a, b) in p.iter().zip(&prev) {
                    worst = worst.max((*a - *b).length());
                }
                prev = p;
            }
        }
        worst
    };
    let smooth_worst = worst(&smooth);
    assert!(
        smooth_worst <= MAX_FRAME_MOVE * width,
        "a vertex moved {smooth_worst} cm in one frame (face width {width} cm)"
    );
    // The paper's hard switch moves much more on the same tracks.
    let strict_worst = worst(&strict);
    assert!(
        strict_worst > 2.0 * smooth_worst,
        "{strict_worst} vs {smooth_worst}"
    );
}
