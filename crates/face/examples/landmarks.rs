//! Prints how far each muscle at full contraction moves each landmark.
//!
//! `cargo run --release -p fuzzyface-face --example landmarks`

use face::Muscle;
use face::{Face, Landmark, Pose};

fn main() {
    let face = Face::new();
    if std::env::args().any(|a| a == "--fields") {
        debug_fields(&face);
        println!("displacement bound {:.3} cm", face.displacement_bound());
        return;
    }
    let rest = &face.mesh().positions;
    println!(
        "{} vertices, {} triangles; displacements in mm (dx, dy)",
        rest.len(),
        face.mesh().triangles.len()
    );
    let marks: Vec<Landmark> = Landmark::all()
        .into_iter()
        .filter(|l| !l.id().ends_with("_right"))
        .collect();
    for m in Muscle::ALL {
        let mut a = Pose::NEUTRAL;
        a.set(m, None, 1.0);
        let posed = face.deform(&a);
        let mut line = format!("{:<30}", m.id());
        for l in &marks {
            let v = face.landmark(*l) as usize;
            let d = (posed[v] - rest[v]) * 10.0;
            if d.length() >= 0.5 {
                line += &format!(
                    " {}({:+.0},{:+.0})",
                    l.id().trim_end_matches("_left"),
                    d.x,
                    d.y
                );
            }
        }
        println!("{line}");
    }
}

#[allow(dead_code)]
fn debug_fields(face: &Face) {
    for m in Muscle::ALL {
        let f = face.field(m, face::Side::Left);
        let max = f
            .displacements
            .iter()
            .map(|d| d.length())
            .fold(0.0f32, f32::max);
        println!(
            "{:<30} {:>6} vertices, max {:.3} cm",
            m.id(),
            f.vertices.len(),
            max
        );
    }
}
