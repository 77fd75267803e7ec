//! Real roots in [0, 1] of a polynomial of degree ≤ 3 given by its Bernstein coefficients:
//! the crossings of a curve with a line (3.3).
//!
//! Isolate, then polish: the roots of the derivative split [0, 1] into intervals on which
//! the polynomial is monotone; an interval whose ends have strictly opposite signs holds
//! exactly one root, found by a safeguarded Illinois iteration to full precision. A
//! critical point whose value is within rounding of zero is a double root — a tangency —
//! reported once, as a touch. Bernstein form has no leading coefficient to vanish, so a
//! cubic that is really a quadratic or a line needs no special case.

/// A quadratic whose leading coefficient, scaled by the largest, is under this is linear
/// (a few ulps).
const QUADRATIC_VANISHES: f64 = 1e-15;

/// A scaled discriminant this little below zero is a double root in rounding.
const DOUBLE_ROOT_DISCRIMINANT: f64 = 1e-14;

/// How the curve meets the line at a root.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum RootKind {
    /// The curve passes from one side to the other.
    Crossing,
    /// The curve touches the line and stays on its side (a double root).
    Touch,
}

/// Value of the Bernstein polynomial `c` at `t` (de Casteljau: stable on [0, 1]).
pub(crate) fn bernstein_eval(c: &[f64], t: f64) -> f64 {
    // Unrolled per degree (the same operations in the same order as the loop over a
    // scratch array, so the same bits): the root polishing evaluates this a dozen times
    // per crossing test, and the array's stores and reloads made it three times slower.
    let s = 1.0 - t;
    let lerp = |x: f64, y: f64| x * s + y * t;
    match *c {
        [c0] => c0,
        [c0, c1] => lerp(c0, c1),
        [c0, c1, c2] => lerp(lerp(c0, c1), lerp(c1, c2)),
        [c0, c1, c2, c3] => {
            let (a, b, d) = (lerp(c0, c1), lerp(c1, c2), lerp(c2, c3));
            lerp(lerp(a, b), lerp(b, d))
        }
        _ => {
            let n = c.len() - 1;
            let mut b = c.to_vec();
            for r in 1..=n {
                for i in 0..=n - r {
                    b[i] = b[i] * s + b[i + 1] * t;
                }
            }
            b[0]
        }
    }
}

/// The roots of a polynomial of degree ≤ 3 on [0, 1], in a fixed array: at most one
/// crossing between and one zero at each of at most four breaks. No allocation, because
/// this runs for every candidate edge of a cut.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Roots {
    items: [(f64, RootKind); 7],
    len: usize,
}

impl Roots {
    fn new() -> Roots {
        Roots {
            items: [(0.0, RootKind::Crossing); 7],
            len: 0,
        }
    }

    fn push(&mut self, root: (f64, RootKind)) {
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = root;
            self.len += 1;
        }
    }
}

impl std::ops::Deref for Roots {
    type Target = [(f64, RootKind)];

    fn deref(&self) -> &[(f64, RootKind)] {
        &self.items[..self.len]
    }
}

/// Roots in [0, 1] of the Bernstein polynomial `c` (1 to 4 coefficients, not all zero),
/// in increasing order.
pub(crate) fn bernstein_roots(c: &[f64]) -> Roots {
    let n = c.len().saturating_sub(1);
    let mut out = Roots::new();
    if n == 0 {
        return out;
    }
    // Rounding bound of a de Casteljau evaluation, relative to the coefficients' size.
    let scale: f64 = c.iter().map(|x| x.abs()).sum();
    let zero_tol = 32.0 * f64::EPSILON * scale;

    // At most two critical points inside: breaks, flags and values fit in fixed arrays
    // (this runs for every candidate edge of a cut; no allocation).
    let mut breaks = [0.0f64; 4];
    let mut critical = [false; 4];
    let mut count = 1;
    let (derivative, n_derivative) = derivative_roots(c);
    for &t in &derivative[..n_derivative] {
        if t > 0.0 && t < 1.0 && t > breaks[count - 1] {
            breaks[count] = t;
            critical[count] = true;
            count += 1;
        }
    }
    breaks[count] = 1.0;
    critical[count] = false;
    count += 1;
    let (breaks, critical) = (&breaks[..count], &critical[..count]);
    let mut values = [0.0f64; 4];
    for ((v, &t), &crit) in values.iter_mut().zip(breaks).zip(critical) {
        let x = bernstein_eval(c, t);
        // A critical value within rounding of zero is a (numerically) double root.
        *v = if crit && x.abs() <= zero_tol { 0.0 } else { x };
    }
    let values = &values[..count];

    let sign = |v: f64| {
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    // A quadratic's roots in closed form, as first guesses for the polish: most meet
    // its tolerance at once, where the iteration took about eight evaluations (the
    // crossing tests of a disc's quarter arcs were a fifth of its cut).
    let guesses = if n == 2 {
        let (a, b, k) = (c[0] - 2.0 * c[1] + c[2], 2.0 * (c[1] - c[0]), c[0]);
        solve_quadratic(a, b, k)
    } else {
        ([0.0; 2], 0)
    };
    for i in 0..breaks.len() {
        if i > 0 && values[i - 1] * values[i] < 0.0 {
            let (a, b) = (breaks[i - 1], breaks[i]);
            let guess = guesses.0[..guesses.1]
                .iter()
                .copied()
                .find(|&t| t > a && t < b);
            let root = polish(c, a, b, values[i - 1], values[i], zero_tol, guess);
            out.push((root, RootKind::Crossing));
        }
        if values[i] == 0.0 {
            // The sign just before and just after, from the neighbouring break values
            // (the polynomial is monotone in between).
            let before = if i > 0 { sign(values[i - 1]) } else { 0 };
            let after = if i + 1 < values.len() {
                sign(values[i + 1])
            } else {
                0
            };
            let kind = if critical[i] && before == after && before != 0 {
                RootKind::Touch
            } else {
                RootKind::Crossing
            };
            out.push((breaks[i], kind));
        }
    }
    out
}

/// Roots of the derivative, sorted, possibly outside (0, 1) (the caller filters): up to
/// two, and how many.
fn derivative_roots(c: &[f64]) -> ([f64; 2], usize) {
    let mut d = [0.0f64; 3];
    for (k, w) in c.windows(2).enumerate() {
        d[k] = w[1] - w[0];
    }
    match c.len() - 1 {
        1 => ([0.0; 2], 0),
        2 => {
            if (d[0] > 0.0) != (d[1] > 0.0) && d[0] != d[1] {
                ([d[0] / (d[0] - d[1]), 0.0], 1)
            } else {
                ([0.0; 2], 0)
            }
        }
        _ => {
            // d0 (1-t)^2 + 2 d1 t (1-t) + d2 t^2 = a t^2 + b t + k.
            let (a, b, k) = (d[0] - 2.0 * d[1] + d[2], 2.0 * (d[1] - d[0]), d[0]);
            let (mut r, n) = solve_quadratic(a, b, k);
            r[..n].sort_by(f64::total_cmp);
            (r, n)
        }
    }
}

/// Real roots of a t² + b t + k, without cancellation (up to two, and how many); a
/// vanishing a degrades to linear.
fn solve_quadratic(a: f64, b: f64, k: f64) -> ([f64; 2], usize) {
    let scale = a.abs().max(b.abs()).max(k.abs());
    if scale == 0.0 {
        return ([0.0; 2], 0);
    }
    let (a, b, k) = (a / scale, b / scale, k / scale);
    if a.abs() <= QUADRATIC_VANISHES {
        return if b != 0.0 {
            ([-k / b, 0.0], 1)
        } else {
            ([0.0; 2], 0)
        };
    }
    let disc = b * b - 4.0 * a * k;
    if disc < 0.0 {
        // A tiny negative discriminant is a double root in rounding: keep the vertex.
        return if disc > -DOUBLE_ROOT_DISCRIMINANT {
            ([-b / (2.0 * a), 0.0], 1)
        } else {
            ([0.0; 2], 0)
        };
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return ([0.0; 2], 1);
    }
    ([q / a, k / q], 2)
}

/// Value and derivative of the Bernstein polynomial `c` (degree at most 3) at `t`, by de
/// Casteljau: the derivative is the degree times the difference of the last level's two
/// points, at no extra cost.
fn bernstein_eval_with_slope(c: &[f64], t: f64) -> (f64, f64) {
    let s = 1.0 - t;
    let lerp = |x: f64, y: f64| x * s + y * t;
    match *c {
        [c0, c1] => (lerp(c0, c1), c1 - c0),
        [c0, c1, c2] => {
            let (a, b) = (lerp(c0, c1), lerp(c1, c2));
            (lerp(a, b), 2.0 * (b - a))
        }
        [c0, c1, c2, c3] => {
            let (a, b, d) = (lerp(c0, c1), lerp(c1, c2), lerp(c2, c3));
            let (e, g) = (lerp(a, b), lerp(b, d));
            (lerp(e, g), 3.0 * (g - e))
        }
        _ => (bernstein_eval(c, t), f64::NAN),
    }
}

/// The one root in [a, b] of a polynomial monotone there with strictly opposite signs at
/// the ends: Newton's method kept inside the bracket (each evaluation's sign closes the
/// bracket on the root; a step that leaves it, or does not halve the step before, is a
/// bisection instead), from the secant point of the bracket. It stops at a point whose
/// value is within a sixteenth of `zero_tol` (the evaluation's rounding bound) of zero,
/// two units in the last place of the coefficients: closing the bracket further only
/// chases rounding noise. A `guess` inside the bracket is tried first. (An Illinois
/// iteration took about sixteen evaluations a root on a cubic, most of the root
/// finder's 29% of a curvy cut's instructions; Newton converges quadratically, the
/// slope coming free with the value.)
fn polish(
    c: &[f64],
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    zero_tol: f64,
    guess: Option<f64>,
) -> f64 {
    let done = zero_tol / 16.0;
    let mut t = match guess {
        Some(m) => m,
        None => {
            let m = (a * fb - b * fa) / (fb - fa);
            if m > a && m < b { m } else { 0.5 * (a + b) }
        }
    };
    let mut last_step = b - a;
    for _ in 0..200 {
        let (f, slope) = bernstein_eval_with_slope(c, t);
        if f.abs() <= done {
            return t;
        }
        if (f > 0.0) == (fa > 0.0) {
            (a, fa) = (t, f);
        } else {
            (b, fb) = (t, f);
        }
        let width = b - a;
        if width <= 2.0 * f64::EPSILON * a.abs().max(b.abs()) || width <= f64::MIN_POSITIVE {
            break;
        }
        let newton = t - f / slope;
        let step = (newton - t).abs();
        t = if newton > a && newton < b && step <= 0.5 * last_step {
            last_step = step;
            newton
        } else {
            last_step = 0.5 * width;
            0.5 * (a + b)
        };
    }
    if fa.abs() <= fb.abs() { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bernstein coefficients of (t - r1)(t - r2)(t - r3).
    fn cubic_with_roots(r: [f64; 3]) -> [f64; 4] {
        // Power form: t^3 - s1 t^2 + s2 t - s3.
        let s1 = r[0] + r[1] + r[2];
        let s2 = r[0] * r[1] + r[1] * r[2] + r[0] * r[2];
        let s3 = r[0] * r[1] * r[2];
        let p = [-s3, s2, -s1, 1.0];
        // Power to Bernstein (degree 3): b_i = sum_{k<=i} C(i,k)/C(3,k) p_k.
        let c3 = [1.0, 3.0, 3.0, 1.0];
        let binom = |n: usize, k: usize| {
            [
                [1.0, 0.0, 0.0, 0.0],
                [1.0, 1.0, 0.0, 0.0],
                [1.0, 2.0, 1.0, 0.0],
                [1.0, 3.0, 3.0, 1.0],
            ][n][k]
        };
        let mut b = [0.0; 4];
        for (i, bi) in b.iter_mut().enumerate() {
            for (k, pk) in p.iter().enumerate().take(i + 1) {
                *bi += binom(i, k) / c3[k] * pk;
            }
        }
        b
    }

    /// Bernstein coefficients of k (t - r1)(t - r2).
    fn quadratic_with_roots(k: f64, r1: f64, r2: f64) -> [f64; 3] {
        let (p0, p1, p2) = (k * r1 * r2, -k * (r1 + r2), k);
        [p0, p0 + 0.5 * p1, p0 + p1 + p2]
    }

    proptest::proptest! {
        /// A quadratic's two roots, polished from their closed form, are as exact as the
        /// iteration alone makes them: within 1e-12 of the true roots, whatever the
        /// scale and sign, and in order.
        #[test]
        fn a_quadratics_roots_from_their_closed_form_are_exact(
            r1 in 0.001f64..0.999,
            gap in 0.001f64..0.998,
            k in proptest::prop_oneof![-1e6f64..-1e-6, 1e-6f64..1e6],
        ) {
            let r2 = (r1 + gap).min(0.9999);
            proptest::prop_assume!(r2 - r1 > 1e-3);
            let c = quadratic_with_roots(k, r1, r2);
            let roots = bernstein_roots(&c);
            proptest::prop_assert_eq!(roots.len(), 2, "{:?}", &*roots);
            for ((t, kind), want) in roots.iter().zip([r1, r2]) {
                proptest::prop_assert!((t - want).abs() <= 1e-12, "{} vs {}", t, want);
                proptest::prop_assert_eq!(*kind, RootKind::Crossing);
            }
        }
    }

    proptest::proptest! {
        /// A cubic's roots in [0, 1], polished by the safeguarded Newton iteration: each
        /// within its conditioning of the true root (the stopping value over the slope
        /// there, plus rounding), whatever the scale and sign, in order, each once.
        #[test]
        fn a_cubics_roots_are_found_to_their_conditioning(
            r1 in 0.001f64..0.999,
            gap1 in 0.002f64..0.9,
            gap2 in 0.002f64..0.9,
            k in proptest::prop_oneof![-1e6f64..-1e-6, 1e-6f64..1e6],
        ) {
            let (r2, r3) = (r1 + gap1, r1 + gap1 + gap2);
            let c = cubic_with_roots([r1, r2, r3]).map(|x| x * k);
            proptest::prop_assume!([r2, r3].iter().all(|r| (r - 1.0).abs() > 1e-6));
            let want: Vec<f64> = [r1, r2, r3].into_iter().filter(|&r| r < 1.0).collect();
            let roots = bernstein_roots(&c);
            proptest::prop_assert_eq!(roots.len(), want.len(), "{:?} vs {:?}", &*roots, want);
            let scale: f64 = c.iter().map(|x| x.abs()).sum();
            for ((t, kind), r) in roots.iter().zip(&want) {
                // |p'(r)| = |k| times the product of the distances to the other roots.
                let slope = k.abs() * [r1, r2, r3].iter().filter(|&&o| o != *r)
                    .map(|o| (r - o).abs()).product::<f64>();
                let bound = 64.0 * f64::EPSILON * scale / slope + 1e-15;
                proptest::prop_assert!((t - r).abs() <= bound, "{} vs {} (bound {:e})", t, r, bound);
                proptest::prop_assert_eq!(*kind, RootKind::Crossing);
            }
        }
    }

    #[test]
    fn a_cubic_with_three_known_roots() {
        let roots = bernstein_roots(&cubic_with_roots([0.1, 0.45, 0.8]));
        assert_eq!(roots.len(), 3);
        for ((t, kind), want) in roots.iter().zip([0.1, 0.45, 0.8]) {
            assert!((t - want).abs() < 1e-14, "{t} vs {want}");
            assert_eq!(*kind, RootKind::Crossing);
        }
    }

    #[test]
    fn a_double_root_is_one_touch() {
        let roots = bernstein_roots(&cubic_with_roots([0.3, 0.3, 2.0]));
        assert_eq!(roots.len(), 1, "{roots:?}");
        assert!((roots[0].0 - 0.3).abs() < 1e-7);
        assert_eq!(roots[0].1, RootKind::Touch);
    }

    #[test]
    fn degenerate_leading_coefficients() {
        // A "cubic" that is a line 1 - 2t: one root at 1/2.
        let line = [1.0, 1.0 / 3.0, -1.0 / 3.0, -1.0];
        let roots = bernstein_roots(&line);
        assert_eq!(roots.len(), 1);
        assert!((roots[0].0 - 0.5).abs() < 1e-15);
        // Roots at both ends.
        let ends = bernstein_roots(&[0.0, 1.0, 1.0, 0.0]);
        assert_eq!(ends.iter().map(|r| r.0).collect::<Vec<_>>(), vec![0.0, 1.0]);
        // No root.
        assert!(bernstein_roots(&[1.0, 2.0, 0.5, 3.0]).is_empty());
    }
}
