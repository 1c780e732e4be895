//! Where the `no_std` build's maths can differ from the host's: the core takes `exp`, `sin`,
//! `cos`, `sqrt`, `hypot` and `ceil` from the `libm` crate there (src/math.rs), from std on the
//! host. On the controllers' sample path only `exp` (the funnel's decay, the fuzzy rule
//! strengths) and `sqrt` run; the plant adds `sin`/`cos` beyond |x| = 10⁶ (src/trig.rs) and
//! `hypot` in validation. Each of these is within an ulp of the exact result in both libraries,
//! so they may differ by at most one ulp; this measures how often they do, over the arguments
//! the core passes (docs/embedded.md §2).

fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64).abs_diff(b.to_bits() as i64)
}

/// (arguments that differ, largest difference in ulp) over `xs`.
fn compare(
    xs: impl Iterator<Item = f64>,
    std_f: fn(f64) -> f64,
    libm_f: fn(f64) -> f64,
) -> (usize, usize, u64) {
    let (mut n, mut differ, mut worst) = (0, 0, 0);
    for x in xs {
        let d = ulps(std_f(x), libm_f(x));
        n += 1;
        differ += usize::from(d != 0);
        worst = worst.max(d);
    }
    (n, differ, worst)
}

#[test]
fn libm_and_std_agree_to_one_ulp_where_the_core_calls_them() {
    // exp(−rate·t): the paper's funnel rates are 0.5 to 2 /s over a 60 s run at 1 ms; the fuzzy
    // strengths take exp of −z² − max ≤ 0 with |z| a few units. [−150, 0] covers both.
    let exp_args = (0..1_500_000).map(|i| -(i as f64) * 1e-4);
    let exp = compare(exp_args, f64::exp, libm::exp);
    let sqrt_args = (1..1_000_000).map(|i| i as f64 * 1.37e-3);
    let sqrt = compare(sqrt_args, f64::sqrt, libm::sqrt);
    let trig_args = (0..200_000).map(|i| 1e6 + i as f64 * 0.7137);
    let sin = compare(trig_args.clone(), f64::sin, libm::sin);
    let cos = compare(trig_args, f64::cos, libm::cos);
    for (name, (n, differ, worst)) in [("exp", exp), ("sqrt", sqrt), ("sin", sin), ("cos", cos)] {
        println!("{name}: {differ} of {n} arguments differ, by at most {worst} ulp");
        assert!(worst <= 1, "{name}: {worst} ulp apart");
    }
    // IEEE 754 requires sqrt to be correctly rounded: the two must be identical.
    assert_eq!(sqrt.1, 0);
}
