//! Defuzzifier cost on a 2-input, 25-rule, 6-output engine.

use divan::{black_box, Bencher};
use fuzzy::{
    Defuzzifier, Engine, Expr, InputVariable, Integration, Operators, OutputVariable, Rule, Term,
};

fn main() {
    divan::main();
}

fn engine(d: Defuzzifier) -> Engine {
    let terms: Vec<Term> = (0..5)
        .map(|i| {
            let c = i as f64 * 0.25;
            Term::triangle(format!("t{i}"), c - 0.25, c, c + 0.25)
        })
        .collect();
    let input = |n: &str| InputVariable::new(n, 0.0, 1.0, terms.clone());
    let outs = (0..6)
        .map(|o| {
            OutputVariable::new(format!("o{o}"), -0.25, 1.25, terms.clone()).with_defuzzifier(d)
        })
        .collect();
    let mut rules = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            rules.push(Rule::new(
                Expr::is(0, i).and(Expr::is(1, j)),
                (0..6).map(|o| (o, (i * o + j) % 5)).collect(),
            ));
        }
    }
    Engine::new(
        "bench",
        vec![input("a"), input("b")],
        outs,
        Operators::default(),
        rules,
    )
    .unwrap()
}

#[divan::bench(args = ["exact", "sampled:100", "sampled:1000"])]
fn evaluate(bencher: Bencher, d: &str) {
    let d = match d {
        "exact" => Defuzzifier::Centroid(Integration::Exact),
        "sampled:100" => Defuzzifier::Centroid(Integration::Sampled(100)),
        _ => Defuzzifier::Centroid(Integration::Sampled(1000)),
    };
    let e = engine(d);
    let mut s = e.scratch();
    let mut out = [0.0; 6];
    let xs: Vec<[f64; 2]> = (0..256)
        .map(|k| [(k % 16) as f64 / 15.0, (k / 16) as f64 / 15.0])
        .collect();
    bencher
        .counter(divan::counter::ItemsCount::new(xs.len()))
        .bench_local(|| {
            for x in &xs {
                e.evaluate(black_box(x), &mut out, &mut s).unwrap();
                black_box(&out);
            }
        });
}
