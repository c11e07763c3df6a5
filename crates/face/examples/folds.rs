//! Counts folded (inverted) skin triangles for each muscle alone at 1.0 and
//! for every muscle at once; `--where` prints the rest position of each.
//!
//! `cargo run --release -p face --example folds`

use expression::Muscle;
use face::{Activation, Face};

fn main() {
    let face = Face::new();
    let show = std::env::args().any(|a| a == "--where");
    let mut poses: Vec<(String, Activation)> = Muscle::ALL
        .iter()
        .map(|m| {
            let mut a = Activation::NEUTRAL;
            a.set(*m, None, 1.0);
            (m.column(), a)
        })
        .collect();
    poses.push((
        "all".into(),
        Activation {
            left: [1.0; 17],
            right: [1.0; 17],
            jaw: 1.0,
        },
    ));
    for (name, a) in poses {
        let folded = face.folded_triangles(&face.deform(&a));
        println!("{name:<5} {}", folded.len());
        if show {
            for t in folded.iter().take(12) {
                let v = face.mesh().triangles[*t as usize][0] as usize;
                let p = face.mesh().positions[v];
                println!(
                    "      at ({:.2}, {:.2}, {:.2}) {:?}",
                    p.x,
                    p.y,
                    p.z,
                    face.mesh().tags[v]
                );
            }
        }
    }
}
