//! Integration tests of the fuzzy engine (one test binary for the crate).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fuzzy::{
    from_fll, to_fll, Defuzzifier, Engine, Expr, InputVariable, Integration, Operators,
    OutputVariable, Rule, SNorm, Shape, TNorm, Term,
};
use proptest::prelude::{
    any, prop_assert, prop_assert_eq, prop_assume, prop_oneof, proptest, Just, ProptestConfig,
    Strategy,
};

// ---- allocation counting -------------------------------------------------

struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

pub(crate) fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

// ---- helpers ---------------------------------------------------------------

/// An engine whose rule `k` fires output term `k` with activation `alphas[k]`
/// (a rule weight on an always-true antecedent), so the aggregated set is
/// `max_k imp(alpha_k, mu_k)`.
pub(crate) fn weighted_engine(
    terms: Vec<Term>,
    alphas: &[f64],
    imp: TNorm,
    d: Defuzzifier,
    lo: f64,
    hi: f64,
) -> Engine {
    let input = InputVariable::new("x", 0.0, 1.0, vec![Term::rectangle("all", -1.0, 2.0)]);
    let out = OutputVariable::new("y", lo, hi, terms)
        .with_defuzzifier(d)
        .with_default(f64::NAN);
    let rules = alphas
        .iter()
        .enumerate()
        .map(|(k, &a)| Rule::new(Expr::is(0, 0), vec![(0, k)]).with_weight(a))
        .collect();
    let ops = Operators {
        implication: imp,
        ..Operators::default()
    };
    Engine::new("t", vec![input], vec![out], ops, rules).unwrap()
}

/// Brute-force midpoint centroid with compensated summation.
pub(crate) fn brute_centroid(
    terms: &[Term],
    alphas: &[f64],
    imp: TNorm,
    lo: f64,
    hi: f64,
    n: usize,
) -> f64 {
    let dx = (hi - lo) / n as f64;
    let (mut a, mut ca, mut m, mut cm) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let add = |s: &mut f64, c: &mut f64, v: f64| {
        let t = *s + v;
        if s.abs() >= v.abs() {
            *c += (*s - t) + v;
        } else {
            *c += (v - t) + *s;
        }
        *s = t;
    };
    for i in 0..n {
        let x = lo + (i as f64 + 0.5) * dx;
        let mut y = 0.0f64;
        for (t, &al) in terms.iter().zip(alphas) {
            let mu = t.membership(x);
            y = y.max(match imp {
                TNorm::Minimum => mu.min(al),
                TNorm::AlgebraicProduct => mu * al,
                other => panic!("the brute force knows min and product, not {other:?}"),
            });
        }
        add(&mut a, &mut ca, y);
        add(&mut m, &mut cm, x * y);
    }
    (m + cm) / (a + ca)
}

/// A continuous piecewise-linear term inside [-0.5, 1.5] with slopes at
/// least 0.02 wide (no jumps, so the midpoint rule converges as dx^2).
pub(crate) fn pl_term() -> impl Strategy<Value = Term> {
    let sorted = |n: usize| {
        proptest::collection::vec(-0.5f64..1.5, n).prop_map(|mut v| {
            v.sort_by(f64::total_cmp);
            for i in 1..v.len() {
                if v[i] < v[i - 1] + 0.02 {
                    v[i] = v[i - 1] + 0.02;
                }
            }
            v
        })
    };
    prop_oneof![
        sorted(3).prop_map(|v| Term::triangle("t", v[0], v[1], v[2])),
        sorted(4).prop_map(|v| Term::trapezoid("t", v[0], v[1], v[2], v[3])),
        (sorted(2), any::<bool>()).prop_map(|(v, up)| if up {
            Term::ramp("t", v[0], v[1])
        } else {
            Term::ramp("t", v[1], v[0])
        }),
        (sorted(5), proptest::collection::vec(0.0f64..1.0, 5)).prop_map(|(x, y)| Term::new(
            "t",
            Shape::Discrete {
                points: x.into_iter().zip(y).collect()
            }
        )),
    ]
    .prop_flat_map(|t| (Just(t), 0.3f64..1.0))
    .prop_map(|(t, h)| t.with_height(h))
}

/// Named terms, an activation for each (in [0.05, 1)), an implication.
pub(crate) fn activated_terms() -> impl Strategy<Value = (Vec<Term>, Vec<f64>, TNorm)> {
    (
        proptest::collection::vec(pl_term(), 1..5),
        proptest::collection::vec(0.05f64..1.0, 5),
        any::<bool>(),
    )
        .prop_map(|(terms, alphas, product)| {
            let terms = named(terms);
            let alphas = alphas[..terms.len()].to_vec();
            let imp = if product {
                TNorm::AlgebraicProduct
            } else {
                TNorm::Minimum
            };
            (terms, alphas, imp)
        })
}

pub(crate) fn named(terms: Vec<Term>) -> Vec<Term> {
    terms
        .into_iter()
        .enumerate()
        .map(|(i, mut t)| {
            t.name = format!("t{i}");
            t
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn exact_centroid_matches_brute_force_midpoint((terms, alphas, imp) in activated_terms()) {
        let alphas = &alphas[..];
        let (lo, hi) = (-0.5, 1.5);
        let brute = brute_centroid(&terms, alphas, imp, lo, hi, 1_000_000);
        prop_assume!(brute.is_finite());
        let e = weighted_engine(terms, alphas, imp, Defuzzifier::Centroid(Integration::Exact), lo, hi);
        let exact = e.evaluate_vec(&[0.5]).unwrap()[0];
        prop_assert!((exact - brute).abs() < 1e-9, "exact {exact} brute {brute}");
    }

    #[test]
    fn sampled_centroid_is_the_midpoint_rule(
        terms in proptest::collection::vec(pl_term(), 1..5),
        alphas in proptest::collection::vec(0.05f64..1.0, 5),
        n in 10u32..2000,
    ) {
        let terms = named(terms);
        let alphas = &alphas[..terms.len()];
        let brute = brute_centroid(&terms, alphas, TNorm::Minimum, -0.5, 1.5, n as usize);
        prop_assume!(brute.is_finite());
        let e = weighted_engine(terms, alphas, TNorm::Minimum, Defuzzifier::Centroid(Integration::Sampled(n)), -0.5, 1.5);
        let sampled = e.evaluate_vec(&[0.5]).unwrap()[0];
        prop_assert!((sampled - brute).abs() < 1e-12, "sampled {sampled} brute {brute}");
    }

    #[test]
    fn an_explanation_reproduces_the_evaluation((terms, alphas, imp) in activated_terms()) {
        let alphas = &alphas[..];
        let e = weighted_engine(terms, alphas, imp, Defuzzifier::Centroid(Integration::Exact), -0.5, 1.5);
        let x = e.explain(&[0.5]).unwrap();
        let value = e.evaluate_vec(&[0.5]).unwrap()[0];
        let out = &x.outputs[0];
        prop_assert_eq!(out.value.to_bits(), value.to_bits());
        // Each rule fires at its weight (its one proposition is fully true),
        // and each term's activation is its rule's.
        for (k, r) in x.rules.iter().enumerate() {
            prop_assert_eq!(r.activation, alphas[k]);
            prop_assert_eq!(r.propositions[0].degree, 1.0);
            prop_assert_eq!(out.term_activations[k], alphas[k]);
        }
        // The centroid of the aggregated set's breakpoints is the value.
        let poly = out.aggregated.as_ref().unwrap();
        let (mut area, mut moment) = (0.0, 0.0);
        for w in poly.windows(2) {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            prop_assert!(x1 >= x0 && y0 >= 0.0 && y1 >= 0.0, "{:?}", poly);
            area += (x1 - x0) * (y0 + y1) / 2.0;
            moment += (x1 - x0) / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
        }
        if value.is_finite() {
            prop_assert!((moment / area - value).abs() < 1e-12, "{} vs {value}", moment / area);
        }
    }

    #[test]
    fn fll_round_trip_is_stable(
        terms in proptest::collection::vec(pl_term(), 1..5),
        alphas in proptest::collection::vec(0.0f64..1.0, 5),
    ) {
        let terms = named(terms);
        let alphas = &alphas[..terms.len()];
        let e = weighted_engine(terms, alphas, TNorm::Minimum, Defuzzifier::Centroid(Integration::Sampled(500)), -0.5, 1.5);
        let text = to_fll(&e);
        let back = from_fll(&text).unwrap();
        prop_assert_eq!(to_fll(&back), text);
        prop_assert_eq!(back.evaluate_vec(&[0.5]).unwrap(), e.evaluate_vec(&[0.5]).unwrap());
    }
}

#[test]
pub(crate) fn exact_centroid_of_single_terms_is_known() {
    // A full triangle's centroid is (a + b + c) / 3.
    let e = weighted_engine(
        vec![Term::triangle("t0", 0.0, 0.2, 1.0)],
        &[1.0],
        TNorm::Minimum,
        Defuzzifier::default(),
        0.0,
        1.0,
    );
    assert!((e.evaluate_vec(&[0.5]).unwrap()[0] - 0.4).abs() < 1e-15);
    // A symmetric set clipped at any level keeps its centre.
    let e = weighted_engine(
        vec![Term::triangle("t0", -0.2, 0.0, 0.2)],
        &[0.37],
        TNorm::Minimum,
        Defuzzifier::default(),
        -0.2,
        1.2,
    );
    assert_eq!(e.evaluate_vec(&[0.5]).unwrap()[0], 0.0);
    // A rectangle (vertical edges) is exact too.
    let e = weighted_engine(
        vec![Term::rectangle("t0", 0.2, 0.6)],
        &[0.5],
        TNorm::Minimum,
        Defuzzifier::default(),
        0.0,
        1.0,
    );
    assert!((e.evaluate_vec(&[0.5]).unwrap()[0] - 0.4).abs() < 1e-15);
}

#[test]
pub(crate) fn two_overlapping_clipped_triangles_match_hand_computation() {
    // t0 = tri(0,0.25,0.5) clipped at 0.5 and t1 = tri(0.25,0.5,0.75) at 1.
    let terms = vec![
        Term::triangle("t0", 0.0, 0.25, 0.5),
        Term::triangle("t1", 0.25, 0.5, 0.75),
    ];
    let e = weighted_engine(
        terms.clone(),
        &[0.5, 1.0],
        TNorm::Minimum,
        Defuzzifier::default(),
        0.0,
        1.0,
    );
    let exact = e.evaluate_vec(&[0.5]).unwrap()[0];
    let brute = brute_centroid(&terms, &[0.5, 1.0], TNorm::Minimum, 0.0, 1.0, 2_000_000);
    assert!((exact - brute).abs() < 1e-10, "{exact} vs {brute}");
}

#[test]
pub(crate) fn no_rule_fired_gives_the_default() {
    let input = InputVariable::new("x", 0.0, 1.0, vec![Term::triangle("low", 0.0, 0.0, 0.5)]);
    let out = OutputVariable::new("y", 0.0, 1.0, vec![Term::triangle("a", 0.0, 0.5, 1.0)])
        .with_default(0.25);
    let e = Engine::new(
        "t",
        vec![input],
        vec![out],
        Operators::default(),
        vec![Rule::new(Expr::is(0, 0), vec![(0, 0)])],
    )
    .unwrap();
    assert_eq!(e.evaluate_vec(&[0.9]).unwrap(), vec![0.25]);
    assert!((e.evaluate_vec(&[0.1]).unwrap()[0] - 0.5).abs() < 1e-12);
}

#[test]
pub(crate) fn operators_and_not() {
    let terms = || vec![Term::ramp("lo", 1.0, 0.0), Term::ramp("hi", 0.0, 1.0)];
    // One rule concludes tri(0, 0.5, 1); clipped at the rule's degree h, its
    // flat top starts at h/2, which the smallest of maximum reads back.
    let out = OutputVariable::new("y", 0.0, 1.0, vec![Term::triangle("t", 0.0, 0.5, 1.0)])
        .with_defuzzifier(Defuzzifier::SmallestOfMaximum(100_000));
    let check = |ops: Operators, expr: Expr, a: f64, b: f64, want: f64| {
        let e = Engine::new(
            "t",
            vec![
                InputVariable::new("a", 0.0, 1.0, terms()),
                InputVariable::new("b", 0.0, 1.0, terms()),
            ],
            vec![out.clone()],
            ops,
            vec![Rule::new(expr, vec![(0, 0)])],
        )
        .unwrap();
        let degree = 2.0 * e.evaluate_vec(&[a, b]).unwrap()[0];
        assert!(
            (degree - want).abs() < 2e-4,
            "{ops:?}: degree {degree}, want {want}"
        );
    };
    let and = Expr::is(0, 1).and(Expr::is(1, 1));
    let or = Expr::is(0, 1).or(Expr::is(1, 1));
    check(Operators::default(), and.clone(), 0.6, 0.3, 0.3);
    check(
        Operators {
            conjunction: TNorm::AlgebraicProduct,
            ..Default::default()
        },
        and,
        0.6,
        0.5,
        0.3,
    );
    check(Operators::default(), or.clone(), 0.6, 0.3, 0.6);
    check(
        Operators {
            disjunction: SNorm::AlgebraicSum,
            ..Default::default()
        },
        or,
        0.5,
        0.5,
        0.75,
    );
    check(Operators::default(), Expr::is_not(0, 1), 0.2, 0.0, 0.8);
}

#[test]
pub(crate) fn evaluation_does_not_allocate() {
    let terms: Vec<Term> = (0..5)
        .map(|i| {
            Term::triangle(
                format!("t{i}"),
                i as f64 * 0.25 - 0.25,
                i as f64 * 0.25,
                i as f64 * 0.25 + 0.25,
            )
        })
        .collect();
    let a = InputVariable::new("a", 0.0, 1.0, terms.clone());
    let b = InputVariable::new("b", 0.0, 1.0, terms.clone());
    let outs: Vec<OutputVariable> = (0..6)
        .map(|o| OutputVariable::new(format!("o{o}"), -0.25, 1.25, terms.clone()))
        .collect();
    let mut rules = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            rules.push(Rule::new(
                Expr::is(0, i).and(Expr::is(1, j)),
                (0..6).map(|o| (o, (i + j + o) % 5)).collect(),
            ));
        }
    }
    for d in [
        Defuzzifier::Centroid(Integration::Exact),
        Defuzzifier::Centroid(Integration::Sampled(100)),
        Defuzzifier::Bisector(100),
        Defuzzifier::MeanOfMaximum(100),
    ] {
        let e = Engine::new(
            "t",
            vec![a.clone(), b.clone()],
            outs.clone(),
            Operators::default(),
            rules.clone(),
        )
        .unwrap()
        .with_defuzzifier(d)
        .unwrap();
        let mut scratch = e.scratch();
        let mut out = [0.0; 6];
        let before = allocations();
        for k in 0..200 {
            let x = k as f64 / 199.0;
            e.evaluate(&[x, 1.0 - x * 0.7], &mut out, &mut scratch)
                .unwrap();
        }
        assert_eq!(allocations(), before, "{d:?} allocated during evaluation");
    }
}

#[test]
pub(crate) fn evaluate_rejects_bad_calls() {
    let e = weighted_engine(
        vec![Term::triangle("t0", 0.0, 0.5, 1.0)],
        &[1.0],
        TNorm::Minimum,
        Defuzzifier::default(),
        0.0,
        1.0,
    );
    assert!(e
        .evaluate_vec(&[f64::NAN])
        .unwrap_err()
        .to_string()
        .contains("`x` is NaN"));
    assert!(e.evaluate_vec(&[0.1, 0.2]).is_err());
}

#[test]
pub(crate) fn engine_validation_names_the_problem() {
    let bad = Engine::new(
        "t",
        vec![InputVariable::new("x", 1.0, 0.0, vec![])],
        vec![],
        Operators::default(),
        vec![],
    )
    .unwrap_err();
    assert!(bad.to_string().contains("input `x`: range"), "{bad}");
    let bad = Engine::new(
        "t",
        vec![InputVariable::new(
            "x",
            0.0,
            1.0,
            vec![Term::triangle("a", 0.5, 0.2, 1.0)],
        )],
        vec![],
        Operators::default(),
        vec![],
    )
    .unwrap_err();
    assert!(bad.to_string().contains("a <= b <= c"), "{bad}");
}

const SAMPLE_FLL: &str = "\
Engine: sample
InputVariable: a
  enabled: true
  range: 0 1
  lock-range: false
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: y
  enabled: true
  range: 0 1
  lock-range: true
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  lock-previous: false
  term: small Triangle 0 0.25 0.5
  term: big Trapezoid 0.4 0.6 0.8 1.0 0.9
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is lo then y is small
  rule: if a is not lo then y is big with 0.5
";

/// A scratch made for one general-path engine, handed to another, is
/// replaced, not indexed out of bounds: the results are a fresh scratch's.
#[test]
pub(crate) fn a_scratch_from_another_engine_is_replaced() {
    let small = |inputs: usize, terms: usize| {
        let mut text = String::from("Engine: e\n");
        for i in 0..inputs {
            text.push_str(&format!(
                "InputVariable: x{i}\n  range: 0 1\n  term: lo Ramp 1 0\n  term: hi Ramp 0 1\n"
            ));
        }
        text.push_str("OutputVariable: y\n  range: 0 1\n  aggregation: none\n  defuzzifier: WeightedAverage TakagiSugeno\n");
        for t in 0..terms {
            text.push_str(&format!("  term: t{t} Constant 0.{t}\n"));
        }
        text.push_str(
            "RuleBlock: b\n  conjunction: Minimum\n  implication: none\n  activation: General\n",
        );
        for t in 0..terms {
            text.push_str(&format!(
                "  rule: if x0 is {} then y is t{t}\n",
                if t % 2 == 0 { "lo" } else { "hi" }
            ));
        }
        from_fll(&text).unwrap()
    };
    let (a, b) = (small(1, 2), small(3, 7));
    assert!(!a.is_fast() && !b.is_fast());
    let mut scratch = a.scratch();
    let mut out = [0.0];
    a.evaluate(&[0.3], &mut out, &mut scratch).unwrap();
    b.evaluate(&[0.3, 0.5, 0.9], &mut out, &mut scratch)
        .unwrap();
    let mut fresh = [0.0];
    b.evaluate(&[0.3, 0.5, 0.9], &mut fresh, &mut b.scratch())
        .unwrap();
    assert_eq!(out, fresh);
    a.evaluate(&[0.3], &mut out, &mut scratch).unwrap();
}

#[path = "engine/paths.rs"]
mod paths;

#[path = "engine/suite.rs"]
mod suite;

#[path = "engine/variants.rs"]
mod variants;

#[path = "engine/formats.rs"]
mod formats;
