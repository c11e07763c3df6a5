//! The face's own ARKit blendshapes, for `export --targets arkit`: each of
//! Apple's 52 shapes sculpted from the face's rig by a recipe that does what
//! Apple's description of the shape says, so that any ARKit source (a
//! phone's face capture, a tracker, fuzzyface's own `--output arkit`) can
//! drive it.
//!
//! A shape is the displacement from rest of one of three things (cm; `+x`
//! the subject's left, `+y` up, `+z` toward the viewer):
//! - **a pose of the rig**: muscles on one side for a `...Left`/`...Right`
//!   shape, on both for the others; the blink, the gaze and the jaw; a
//!   sided shape faded out across the midline ([`SIDE_BAND`]), so that a
//!   `Left` and its `Right` add up to the whole face's;
//! - **a move of the jaw's skin** (`jawForward`, `jawLeft`, `jawRight`):
//!   every vertex by its jaw weight times a shift;
//! - **a sculpted field** around the mouth, the cheeks or on the tongue,
//!   smooth (a smoothstep of the distance from the mouth or a cheek)
//!   and fading out before the lip corners where the lips must stay put.
//!
//! The recipe of every shape is the table [`RECIPES`] (docs/src/rigs.md
//! prints it). `Left` and `Right` are the subject's, as ARKit's are.

use face::shape::smoothstep;
use face::{vertex_normals, Face, Gaze, Landmark, Muscle, Pose, Side, Tag};
use glam::Vec3;

/// How each ARKit shape is made, in Apple's order of [`expression::ARKIT`]:
/// the name's stem (side dropped) and the recipe in words.
pub const RECIPES: &[(&str, &str)] = &[
    ("eyeBlink", "the rig's blink (AU45) of that eye"),
    (
        "eyeLookDown",
        "that eye turned 25 degrees down, both its lids 15 degrees down",
    ),
    (
        "eyeLookIn",
        "the rig's gaze 35 degrees toward the nose, that eye",
    ),
    (
        "eyeLookOut",
        "the rig's gaze 35 degrees toward the ear, that eye",
    ),
    (
        "eyeLookUp",
        "that eye turned 25 degrees up, its upper lid 15.5 degrees up, its lower 1",
    ),
    (
        "eyeSquint",
        "m16 orbicularis oculi palpebralis at 1, that side (AU7)",
    ),
    ("eyeWide", "m15 levator palpebrae at 1, that side (AU5)"),
    ("jawForward", "the jaw's skin and teeth 4 mm forward"),
    (
        "jawLeft",
        "the jaw's skin and teeth 4.5 mm to the subject's left",
    ),
    (
        "jawRight",
        "the jaw's skin and teeth 4.5 mm to the subject's right",
    ),
    ("jawOpen", "the rig's jaw fully open (AU26/27)"),
    (
        "mouthClose",
        "the lower lip lifted back by what jawOpen lowers it, the corners kept",
    ),
    (
        "mouthFunnel",
        "the lips forward 6 mm, drawn 30 % toward the midline and parted 2 mm each (AU22)",
    ),
    (
        "mouthPucker",
        "the lips forward 7 mm and drawn 45 % toward the midline, closed (AU18)",
    ),
    (
        "mouth",
        "the mouth and its surround 9 mm sideways, the lips nearly as one (mouthLeft, mouthRight)",
    ),
    ("mouthSmile", "m1 zygomatic major at 1, that side (AU12)"),
    ("mouthFrown", "m3 triangularis at 1, that side (AU15)"),
    (
        "mouthDimple",
        "that lip corner drawn 3.5 mm back and 3 mm out (AU14)",
    ),
    ("mouthStretch", "m4 risorius at 1, that side (AU20)"),
    (
        "mouthRollLower",
        "the lower lip's red rolled 5 mm in and 2.5 mm up (AU28)",
    ),
    (
        "mouthRollUpper",
        "the upper lip's red rolled 5 mm in and 2.5 mm down (AU28)",
    ),
    ("mouthShrugLower", "m6 mentalis at 1 (AU17)"),
    ("mouthShrugUpper", "the upper lip 3 mm out and 1.2 mm up"),
    (
        "mouthPress",
        "m7 orbicularis oris at 1, that side's half (AU24)",
    ),
    (
        "mouthLowerDown",
        "m5 depressor labii at 1, that side (AU16)",
    ),
    (
        "mouthUpperUp",
        "m11 levator labii superioris at 1, that side (AU10)",
    ),
    (
        "browDown",
        "m12 depressor supercilii and m13 corrugator at 1, m14 at 0.5, that side, the upper lid kept where it is (AU4)",
    ),
    ("browInnerUp", "m8 frontalis medialis at 1 (AU1)"),
    (
        "browOuterUp",
        "m9 frontalis lateralis at 1, that side (AU2)",
    ),
    (
        "cheekPuff",
        "both cheeks 6 mm out along the skin's normal (AU34)",
    ),
    (
        "cheekSquint",
        "m17 orbicularis oculi orbitalis at 1, that side (AU6)",
    ),
    (
        "noseSneer",
        "m10 levator labii alaeque nasi at 1, that side (AU9)",
    ),
    (
        "tongueOut",
        "the tongue's front 28 mm forward and up to the slit (AU19)",
    ),
];

/// The 52 ARKit shapes as sparse displacements in cm: `(name, vertices,
/// displacements)`, in Apple's order.
pub fn shapes(face: &Face) -> Vec<(&'static str, Vec<u32>, Vec<Vec3>)> {
    let sculptor = Sculptor::new(face);
    expression::ARKIT
        .iter()
        .map(|&name| {
            let dense = sculptor.shape(name);
            let (mut vs, mut ds) = (Vec::new(), Vec::new());
            for (v, d) in dense.into_iter().enumerate() {
                if d.length() > 1e-6 {
                    vs.push(v as u32);
                    ds.push(d);
                }
            }
            (name, vs, ds)
        })
        .collect()
}

/// A shape's side and stem: `mouthSmileLeft` is (`mouthSmile`, Left).
fn split(name: &str) -> (&str, Option<Side>) {
    if let Some(stem) = name.strip_suffix("Left") {
        (stem, Some(Side::Left))
    } else if let Some(stem) = name.strip_suffix("Right") {
        (stem, Some(Side::Right))
    } else {
        (name, None)
    }
}

/// How far both lids turn down with `eyeLookDown`, in degrees.
pub const LOOK_DOWN_LIDS: f32 = 15.0;

/// How far the upper and the lower lid turn up with `eyeLookUp`, in
/// degrees: the upper follows the eye, the lower hardly (raised, it would
/// read as a squint).
pub const LOOK_UP_LIDS: (f32, f32) = (15.5, 1.0);

/// Half the width of the band across the midline where a sided shape
/// fades from its own side to nothing, in cm.
pub const SIDE_BAND: f32 = 0.6;

struct Sculptor<'a> {
    face: &'a Face,
    rest: &'a [Vec3],
    normals: Vec<Vec3>,
    /// The mouth's centre (between the corners, between the lip margins).
    centre: Vec3,
    /// Half the mouth's width, corner to corner.
    half: f32,
}

impl<'a> Sculptor<'a> {
    fn new(face: &'a Face) -> Sculptor<'a> {
        let rest = &face.mesh().positions[..];
        let mut normals = Vec::new();
        vertex_normals(rest, &face.mesh().triangles, &mut normals);
        let at = |l| rest[face.landmark(l) as usize];
        let (left, right) = (
            at(Landmark::LipCorner(Side::Left)),
            at(Landmark::LipCorner(Side::Right)),
        );
        let (upper, lower) = (at(Landmark::UpperLip), at(Landmark::LowerLip));
        let centre = Vec3::new(
            (left.x + right.x) / 2.0,
            (upper.y + lower.y) / 2.0,
            (upper.z + lower.z) / 2.0,
        );
        Sculptor {
            face,
            rest,
            normals,
            centre,
            half: (left.x - right.x) / 2.0,
        }
    }

    fn zero(&self) -> Vec<Vec3> {
        vec![Vec3::ZERO; self.rest.len()]
    }

    /// The rig's displacement for `pose`, kept to `side`'s half (all of it
    /// for `None`): weighted by [`SIDE_BAND`]'s smoothstep across the
    /// midline, so a `Left` and a `Right` shape add up to the whole.
    fn posed(&self, pose: &Pose, side: Option<Side>) -> Vec<Vec3> {
        let mut d: Vec<Vec3> = self
            .face
            .deform(pose)
            .iter()
            .zip(self.rest)
            .map(|(p, r)| *p - *r)
            .collect();
        if let Some(side) = side {
            for (d, r) in d.iter_mut().zip(self.rest) {
                *d *= smoothstep(-SIDE_BAND, SIDE_BAND, r.x * side.sign());
            }
        }
        d
    }

    /// Muscles at the given contractions, on `side` (both for `None`).
    fn muscles(&self, side: Option<Side>, list: &[(Muscle, f32)]) -> Vec<Vec3> {
        let mut a = Pose::NEUTRAL;
        for &(m, c) in list {
            a.set(m, side, c);
        }
        self.posed(&a, side)
    }

    /// A look down: that eye turned down, and both its lids by the same
    /// [`LOOK_DOWN_LIDS`] degrees (the rig's own upper lid follows more
    /// than the lower; turned alike, a blink on top still closes the eye
    /// without the lids crossing).
    fn look_down(&self, side: Side) -> Vec<Vec3> {
        self.look_vertically(
            side,
            -face::MAX_GAZE_PITCH,
            -LOOK_DOWN_LIDS,
            -LOOK_DOWN_LIDS,
        )
    }

    /// That eye turned `pitch` degrees, its upper lid `upper` and its
    /// lower lid `lower` degrees.
    fn look_vertically(&self, side: Side, pitch: f32, upper: f32, lower: f32) -> Vec<Vec3> {
        let turned = self.gaze(Some(side), 0.0, pitch);
        let mut d = self.zero();
        for &v in self.face.eye(side).0 {
            d[v as usize] = turned[v as usize];
        }
        let lids = self.face.lids_turned(side, upper, lower);
        for (&v, x) in lids.vertices.iter().zip(&lids.displacements) {
            d[v as usize] += *x;
        }
        d
    }

    fn gaze(&self, side: Option<Side>, yaw: f32, pitch: f32) -> Vec<Vec3> {
        let a = Pose {
            gaze: Gaze { yaw, pitch },
            ..Pose::NEUTRAL
        };
        self.posed(&a, side)
    }

    /// The jaw's skin and teeth shifted by `by`: fully from jaw weight 0.6
    /// up (the lower lip moves as one piece), fading to nothing at 0.
    fn jaw_shift(&self, by: Vec3) -> Vec<Vec3> {
        let mut d = self.zero();
        let (vs, ws) = self.face.jaw_weights();
        for (&v, &w) in vs.iter().zip(ws) {
            d[v as usize] = by * smoothstep(0.0, 0.6, w);
        }
        d
    }

    /// Whether a vertex is the skin of the lower face (skin, lips, chin;
    /// not the teeth, cavity, lids or eyes).
    fn outer_skin(&self, v: usize) -> bool {
        let tag = self.face.mesh().tags[v];
        matches!(tag, Tag::Skin | Tag::UpperLip | Tag::LowerLip | Tag::Chin)
    }

    /// Whether a vertex is the face's outer surface around the mouth
    /// ([`Sculptor::outer_skin`] facing forward).
    fn front_skin(&self, v: usize) -> bool {
        self.outer_skin(v) && self.normals[v].z > 0.1 && self.rest[v].z > self.centre.z - 3.0
    }

    /// 1 over the lips and around them, fading out by 1.5 mouth widths
    /// sideways and 1.2 up and down.
    fn around_mouth(&self, v: usize) -> f32 {
        self.mouth_falloff(v, 0.35)
    }

    /// The forward-facing skin round the mouth: 1 inside the ellipse of
    /// relative size `inner`, fading out to 0 at 1.5 mouth widths sideways
    /// and 1.2 up and down (the corners are at relative size 2/3).
    fn mouth_falloff(&self, v: usize, inner: f32) -> f32 {
        if !self.front_skin(v) {
            return 0.0;
        }
        let p = self.rest[v] - self.centre;
        let e = ((p.x / (1.5 * self.half)).powi(2) + (p.y / (1.2 * self.half)).powi(2)).sqrt();
        smoothstep(1.0, inner, e)
    }

    /// 1 on the lips near the slit, fading out toward the corners (kept
    /// still) and `reach` cm up or down.
    fn near_slit(&self, v: usize, reach: f32) -> f32 {
        if !self.front_skin(v) {
            return 0.0;
        }
        let p = self.rest[v] - self.centre;
        smoothstep(reach, 0.0, p.y.abs()) * smoothstep(1.0, 0.55, p.x.abs() / self.half)
    }

    /// The lips forward by `forward`, drawn toward the midline by `squeeze`
    /// of their distance from it, and parted by `part` each.
    fn lips_forward(&self, forward: f32, squeeze: f32, part: f32) -> Vec<Vec3> {
        let mut d = self.zero();
        let tags = &self.face.mesh().tags;
        for (v, out) in d.iter_mut().enumerate() {
            let f = self.around_mouth(v);
            if f == 0.0 {
                continue;
            }
            let p = self.rest[v] - self.centre;
            *out = Vec3::new(-squeeze * p.x * f, 0.0, forward * f * f);
            let slit = self.near_slit(v, 1.0);
            match tags[v] {
                Tag::UpperLip => out.y += part * slit,
                Tag::LowerLip => out.y -= part * slit,
                _ => {}
            }
        }
        d
    }

    /// The mouth and its surround `dx` cm sideways: all of it at the
    /// middle, 0.83 at the corners, fading out by 1.5 mouth widths
    /// sideways and 1.2 up and down. (With [`Sculptor::around_mouth`]'s
    /// steeper falloff, half at the corners, the leading half of the lip
    /// bunched and folded in a mix at 9 mm.)
    fn mouth_shift(&self, dx: f32) -> Vec<Vec3> {
        let mut d = self.zero();
        for (v, out) in d.iter_mut().enumerate() {
            *out = Vec3::new(dx * self.mouth_falloff(v, 0.55), 0.0, 0.0);
        }
        d
    }

    /// That lip corner and the skin round it moved by `by` (its `x` toward
    /// that side's ear), fading out by 2 cm.
    fn corner_shift(&self, side: Side, by: Vec3) -> Vec<Vec3> {
        let corner = self.rest[self.face.landmark(Landmark::LipCorner(side)) as usize];
        let by = Vec3::new(by.x * side.sign(), by.y, by.z);
        let mut d = self.zero();
        for (v, out) in d.iter_mut().enumerate() {
            if !self.front_skin(v) {
                continue;
            }
            *out = by * smoothstep(2.0, 0.0, (self.rest[v] - corner).length());
        }
        d
    }

    /// One lip's red rolled in: back, and toward the slit.
    fn roll(&self, upper: bool) -> Vec<Vec3> {
        let want = if upper { Tag::UpperLip } else { Tag::LowerLip };
        let toward = if upper { -0.25 } else { 0.25 };
        let mut d = self.zero();
        for (v, out) in d.iter_mut().enumerate() {
            if self.face.mesh().tags[v] == want {
                *out = Vec3::new(0.0, toward, -0.5) * self.near_slit(v, 1.0);
            }
        }
        d
    }

    fn shrug_upper(&self) -> Vec<Vec3> {
        let mut d = self.zero();
        for (v, out) in d.iter_mut().enumerate() {
            if self.face.mesh().tags[v] == Tag::UpperLip {
                *out = Vec3::new(0.0, 0.12, 0.3) * self.near_slit(v, 1.6);
            }
        }
        d
    }

    /// The lower lip lifted by what the open jaw lowers it, the corners
    /// and the chin kept: with `jawOpen` the lips close.
    fn mouth_close(&self) -> Vec<Vec3> {
        let open = self.posed(
            &Pose {
                jaw: 1.0,
                ..Pose::NEUTRAL
            },
            None,
        );
        let mut d = self.zero();
        for (v, out) in d.iter_mut().enumerate() {
            if self.face.mesh().tags[v] == Tag::LowerLip && self.front_skin(v) {
                // Out to the corners, which the jaw opens too.
                let p = self.rest[v] - self.centre;
                let reach =
                    smoothstep(1.6, 0.0, p.y.abs()) * smoothstep(1.05, 0.7, p.x.abs() / self.half);
                *out = -open[v] * reach;
            }
        }
        d
    }

    fn cheek_puff(&self) -> Vec<Vec3> {
        let mut d = self.zero();
        for side in Side::BOTH {
            let at = |l| self.rest[self.face.landmark(l) as usize];
            let centre = at(Landmark::Cheek(side)).lerp(at(Landmark::LipCorner(side)), 0.55);
            for (v, out) in d.iter_mut().enumerate() {
                if !self.outer_skin(v) || self.rest[v].x * side.sign() <= 0.0 {
                    continue;
                }
                // Less on and around the lips, smoothly (no step at a tag).
                let p = self.rest[v] - self.centre;
                let e = ((p.x / (1.2 * self.half)).powi(2) + (p.y / self.half).powi(2)).sqrt();
                let lips = smoothstep(0.4, 1.1, e);
                let h = smoothstep(3.0, 0.0, (self.rest[v] - centre).length());
                *out += self.normals[v] * 0.6 * h * lips;
            }
        }
        d
    }

    /// The tongue's front out between the lips: forward, and up to just
    /// below the slit.
    fn tongue_out(&self) -> Vec<Vec3> {
        let tongue = self.face.tongue();
        let (lo, hi) = tongue
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), (v, _)| {
                let z = self.rest[*v as usize].z;
                (a.min(z), b.max(z))
            });
        let mut d = self.zero();
        for (v, t) in tongue {
            let p = self.rest[v as usize];
            let front = smoothstep(lo, hi, p.z);
            let lift = (self.centre.y - 0.15 - p.y).max(0.0);
            d[v as usize] = Vec3::new(0.0, lift, 2.8) * t * front;
        }
        d
    }

    fn shape(&self, name: &str) -> Vec<Vec3> {
        use Muscle::{
            CorrugatorSupercilii, DepressorGlabellae, DepressorLabii, DepressorSupercilii,
            FrontalisLateralis, FrontalisMedialis, LevatorLabiiNasi, LevatorLabiiSuperioris,
            LevatorPalpebraeSuperioris, Mentalis, OrbicularisOculiOrbitalis,
            OrbicularisOculiPalpebralis, OrbicularisOris, Risorius, Triangularis, ZygomaticMajor,
        };
        let (stem, side) = split(name);
        let sign = side.map_or(0.0, |s| s.sign());
        match stem {
            "eyeBlink" => self.posed(
                &Pose {
                    blink: 1.0,
                    ..Pose::NEUTRAL
                },
                side,
            ),
            "eyeLookDown" => self.look_down(side.expect("eyeLookDown is sided")),
            "eyeLookUp" => self.look_vertically(
                side.expect("eyeLookUp is sided"),
                face::MAX_GAZE_PITCH,
                LOOK_UP_LIDS.0,
                LOOK_UP_LIDS.1,
            ),
            // Out: toward the ear of that eye's side (+x for the left eye).
            "eyeLookOut" => self.gaze(side, face::MAX_GAZE_YAW * sign, 0.0),
            "eyeLookIn" => self.gaze(side, -face::MAX_GAZE_YAW * sign, 0.0),
            "eyeSquint" => self.muscles(side, &[(OrbicularisOculiPalpebralis, 1.0)]),
            "eyeWide" => self.muscles(side, &[(LevatorPalpebraeSuperioris, 1.0)]),
            "jawForward" => self.jaw_shift(Vec3::new(0.0, 0.0, 0.4)),
            "jaw" => self.jaw_shift(Vec3::new(0.45 * sign, 0.0, 0.0)),
            "jawOpen" => self.posed(
                &Pose {
                    jaw: 1.0,
                    ..Pose::NEUTRAL
                },
                None,
            ),
            "mouthClose" => self.mouth_close(),
            "mouthFunnel" => self.lips_forward(0.6, 0.3, 0.2),
            "mouthPucker" => self.lips_forward(0.7, 0.45, 0.0),
            "mouth" => self.mouth_shift(0.9 * sign),
            "mouthSmile" => self.muscles(side, &[(ZygomaticMajor, 1.0)]),
            "mouthFrown" => self.muscles(side, &[(Triangularis, 1.0)]),
            "mouthDimple" => self.corner_shift(
                side.expect("mouthDimple is sided"),
                Vec3::new(0.3, 0.05, -0.35),
            ),
            "mouthStretch" => self.muscles(side, &[(Risorius, 1.0)]),
            "mouthRollLower" => self.roll(false),
            "mouthRollUpper" => self.roll(true),
            "mouthShrugLower" => self.muscles(None, &[(Mentalis, 1.0)]),
            "mouthShrugUpper" => self.shrug_upper(),
            "mouthPress" => self.muscles(side, &[(OrbicularisOris, 1.0)]),
            "mouthLowerDown" => self.muscles(side, &[(DepressorLabii, 1.0)]),
            "mouthUpperUp" => self.muscles(side, &[(LevatorLabiiSuperioris, 1.0)]),
            "browDown" => {
                let mut d = self.muscles(
                    side,
                    &[
                        (DepressorSupercilii, 1.0),
                        (CorrugatorSupercilii, 1.0),
                        (DepressorGlabellae, 0.5),
                    ],
                );
                // The brow only: the upper lid keeps its margin.
                for (d, r) in d.iter_mut().zip(self.rest) {
                    let rho = face::shape::eye_rho(1.0, r.x, r.y)
                        .min(face::shape::eye_rho(-1.0, r.x, r.y));
                    *d *= smoothstep(0.75, 1.3, rho);
                }
                d
            }
            "browInnerUp" => self.muscles(None, &[(FrontalisMedialis, 1.0)]),
            "browOuterUp" => self.muscles(side, &[(FrontalisLateralis, 1.0)]),
            "cheekPuff" => self.cheek_puff(),
            "cheekSquint" => self.muscles(side, &[(OrbicularisOculiOrbitalis, 1.0)]),
            "noseSneer" => self.muscles(side, &[(LevatorLabiiNasi, 1.0)]),
            "tongueOut" => self.tongue_out(),
            _ => unreachable!("{name} is one of ARKit's 52 names"),
        }
    }
}

/// The FMCV a pose shows (both sides' mean), for its ARKit weights.
pub fn fmcv_of(a: &Pose) -> face::Fmcv {
    let mut v = [0.0f64; 18];
    for m in Muscle::ALL {
        v[m.index()] = if m.is_jaw() {
            a.jaw as f64
        } else {
            (a.get(m, Side::Left) as f64 + a.get(m, Side::Right) as f64) / 2.0
        };
    }
    face::Fmcv::new(v.map(|x| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) }))
        .expect("clamped values are contractions")
}
