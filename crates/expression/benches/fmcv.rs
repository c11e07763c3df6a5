//! ESV -> FMCV throughput, exact centroid, one thread.
//!
//! `scripts/bench-fuzzy` runs this and prints evaluations per second.

use divan::{black_box, Bencher};
use expression::{Config, Emotion, Esv, RuleBase, System};

fn main() {
    divan::main();
}

/// 1024 ESVs that all select the given mode, spread over intensities.
fn inputs(blend: bool) -> Vec<Esv> {
    (0..1024)
        .map(|i| {
            let e = Emotion::ALL[i % 6];
            let x = 0.1 + 0.9 * ((i * 7919) % 1000) as f64 / 1000.0 + 1e-4;
            let x = x.min(1.0);
            let esv = Esv::single(e, x).unwrap();
            if blend {
                let f = Emotion::ALL[(i / 6 + 1 + i % 6) % 6];
                let f = if f == e {
                    Emotion::ALL[(e.index() + 1) % 6]
                } else {
                    f
                };
                esv.with(f, 0.15 + 0.8 * ((i * 104729) % 997) as f64 / 997.0)
                    .unwrap()
            } else {
                esv
            }
        })
        .collect()
}

fn setup(mode: &str) -> (System, Vec<Esv>) {
    let system = if mode.starts_with("strict") {
        System::new(&RuleBase::embedded(), Config::strict_paper())
    } else {
        System::default()
    };
    (system, inputs(mode.ends_with("blend")))
}

/// The same through the batch API, [`System::evaluate_many`].
#[divan::bench(args = ["single", "blend", "strict-single", "strict-blend"])]
fn esv_to_fmcv_many(bencher: Bencher, mode: &str) {
    let (system, esvs) = setup(mode);
    let mut scratch = system.scratch();
    let mut out = vec![system.evaluate(&esvs[0]); esvs.len()];
    bencher
        .counter(divan::counter::ItemsCount::new(esvs.len()))
        .bench_local(|| {
            system.evaluate_many(black_box(&esvs), &mut out, &mut scratch);
            black_box(&out);
        });
}

/// `single`/`blend`: the smooth selection (the default); `strict-*`: the
/// paper's hard switch (`--strict-paper`), one collection per ESV.
#[divan::bench(args = ["single", "blend", "strict-single", "strict-blend"])]
fn esv_to_fmcv(bencher: Bencher, mode: &str) {
    let (system, esvs) = setup(mode);
    let mut scratch = system.scratch();
    bencher
        .counter(divan::counter::ItemsCount::new(esvs.len()))
        .bench_local(|| {
            for esv in &esvs {
                black_box(system.evaluate_with(black_box(esv), &mut scratch));
            }
        });
}
