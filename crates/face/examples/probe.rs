//! Prints how far each muscle alone at 1.0 moves the face's landmarks
//! (centimetres; left side and the midline).
//!
//! `cargo run --release -p fuzzyface-face --example probe [MUSCLE_ID ...]`

use face::Muscle;
use face::{Face, Landmark, Pose, Side};

fn main() {
    let face = Face::new();
    let only: Vec<String> = std::env::args().skip(1).collect();
    let marks = [
        ("in_brow", Landmark::InnerBrow(Side::Left)),
        ("out_brow", Landmark::OuterBrow(Side::Left)),
        ("up_lid", Landmark::UpperLid(Side::Left)),
        ("low_lid", Landmark::LowerLid(Side::Left)),
        ("cheek", Landmark::Cheek(Side::Left)),
        ("corner", Landmark::LipCorner(Side::Left)),
        ("up_lip", Landmark::UpperLip),
        ("low_lip", Landmark::LowerLip),
    ];
    for m in Muscle::ALL {
        if !only.is_empty() && !only.iter().any(|o| o == m.id() || *o == m.column()) {
            continue;
        }
        let mut a = Pose::NEUTRAL;
        a.set(m, None, 1.0);
        let posed = face.deform(&a);
        let rest = &face.mesh().positions;
        let mut line = format!("{:<5}", m.column());
        for (name, l) in marks {
            let v = face.landmark(l) as usize;
            let d = posed[v] - rest[v];
            if d.length() > 0.02 {
                line += &format!(" {name} ({:+.2},{:+.2},{:+.2})", d.x, d.y, d.z);
            }
        }
        println!("{line}");
    }
}
