//! Counts folded (inverted) skin triangles for each muscle alone at 1.0 and
//! for every muscle at once; `--where` prints the rest position of each.
//!
//! `cargo run --release -p fuzzyface-face --example folds [--where] [m12+m16 ...]`

use face::Muscle;
use face::{Face, Pose};

fn main() {
    let face = Face::new();
    let show = std::env::args().any(|a| a == "--where");
    let mut poses: Vec<(String, Pose)> = Muscle::ALL
        .iter()
        .map(|m| {
            let mut a = Pose::NEUTRAL;
            a.set(*m, None, 1.0);
            (m.column(), a)
        })
        .collect();
    // Each further argument is a pose: muscle columns joined by `+`, each
    // at 1.0 (e.g. `m12+m13+m16`).
    for arg in std::env::args().skip(1).filter(|a| !a.starts_with("--")) {
        let mut a = Pose::NEUTRAL;
        for m in arg.split('+') {
            match Muscle::parse(m) {
                Some(m) => a.set(m, None, 1.0),
                None => {
                    eprintln!("folds: unknown muscle {m} (expected m1..m17 or jaw)");
                    std::process::exit(2);
                }
            }
        }
        poses.push((arg, a));
    }
    poses.push((
        "all".into(),
        Pose {
            left: [1.0; 17],
            right: [1.0; 17],
            jaw: 1.0,
            ..Pose::NEUTRAL
        },
    ));
    for (name, a) in poses {
        let folded = face.folded_triangles(&face.deform(&a));
        println!("{name:<5} {}", folded.len());
        if folded.is_empty() {
            continue;
        }
        if show {
            for t in folded.iter().take(12) {
                let posed = face.deform(&a);
                let mut line = String::from("     ");
                for v in face.mesh().triangles[*t as usize] {
                    let (p, q) = (face.mesh().positions[v as usize], posed[v as usize]);
                    line += &format!(
                        " ({:.2}, {:.2}, {:.2})->({:.2}, {:.2}, {:.2}) {:?}",
                        p.x,
                        p.y,
                        p.z,
                        q.x,
                        q.y,
                        q.z,
                        face.mesh().tags[v as usize]
                    );
                }
                println!("{line}");
            }
        }
    }
}
