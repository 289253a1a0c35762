//! Shared builders for the integration tests.

use algebra::{Poly, PolyMatrix};

/// The `2N × 2N` matrix of a chain of `n` Wickens wheelsets.
///
/// Block `i` (rows and columns `2i, 2i + 1`) is the single-wheelset matrix of
/// eq. (11) of Wickens (1965),
///
/// ```text
/// [ s^2 + mup_i*w*s + e2_i      -mup_i                    ]
/// [ mu_i*alpha_i                j_i*s^2 + mu_i*w*s + e1_i ]
/// ```
///
/// with every symbol distinct per wheelset except `s` and `w = 1/v`.
/// Neighbouring wheelsets `i` and `i + 1` are coupled laterally by a spring
/// `kc_i`: `+kc_i` at `(2i, 2i)` and `(2i + 2, 2i + 2)`, `−kc_i` at
/// `(2i, 2i + 2)` and `(2i + 2, 2i)`.
///
/// The benchmark `benches/determinant.rs` includes this file by path.
pub fn chain_matrix(n: usize) -> PolyMatrix {
    let s = Poly::symbol("s");
    let w = Poly::symbol("w");
    let s2 = s.pow(2);
    let mut m = PolyMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        let sym = |base: &str| Poly::symbol(&format!("{base}_{i}"));
        let (mup, e2, mu, alpha, j, e1) = (sym("mup"), sym("e2"), sym("mu"), sym("alpha"), sym("j"), sym("e1"));
        let (r, c) = (2 * i, 2 * i + 1);
        m.set(r, r, &(&s2 + &(&(&mup * &w) * &s)) + &e2);
        m.set(r, c, -&mup);
        m.set(c, r, &mu * &alpha);
        m.set(c, c, &(&(&j * &s2) + &(&(&mu * &w) * &s)) + &e1);
    }
    for i in 0..n.saturating_sub(1) {
        let kc = Poly::symbol(&format!("kc_{i}"));
        let (a, b) = (2 * i, 2 * i + 2);
        for (r, c, sign) in [(a, a, 1), (b, b, 1), (a, b, -1), (b, a, -1)] {
            let entry = m.get(r, c) + &kc.scale(&algebra::Rational::integer(sign));
            m.set(r, c, entry);
        }
    }
    m
}
