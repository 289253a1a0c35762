//! Complete elliptic integrals of the first and second kind by the
//! arithmetic–geometric mean (AGM).
//!
//! For the parameter `m = k²` and complementary modulus `g = √(1 − m)`
//! (the axis ratio of a contact ellipse), start from `a₀ = 1`, `b₀ = g`,
//! `c₀² = m` and iterate `aₙ₊₁ = (aₙ + bₙ)/2`, `bₙ₊₁ = √(aₙbₙ)`,
//! `cₙ₊₁ = cₙ²/(4aₙ₊₁)`. Then (Abramowitz & Stegun 17.6.3–17.6.4)
//!
//! ```text
//! K(m) = π / (2 a∞),    E(m) = K(m) (1 − Σₙ≥₀ 2ⁿ⁻¹ cₙ²).
//! ```
//!
//! The iteration converges quadratically; it stops when `cₙ` has fallen
//! below `2⁻⁵³ aₙ`, i.e. to full double precision (far inside the 1e-12
//! relative accuracy the Hertz solution needs).
//!
//! Hertz's equations need the differences `K − E` and `E − g²K`, which
//! cancel catastrophically for a nearly circular ellipse when `K` and `E` are
//! subtracted. They are therefore returned in the cancellation-free forms
//! `K − E = K (m/2 + T)` and `E − g²K = K (m/2 − T)` with the tail
//! `T = Σₙ≥₁ 2ⁿ⁻¹ cₙ²`, where `c₁ = m / (2(1 + g))` is computed without
//! forming `1 − g`.
//!
//! The tail itself, scaled as `τ = T/m²` (finite at the circle, `τ → 1/16`), is
//! returned too: Vermeulen and Johnson's creep functions ([`crate::johnson`])
//! need the second differences `(K − E − (E − g²K))/m² = 2Kτ`, which vanish like
//! `m²` and would lose all their digits if formed from `K − E` and `E − g²K`.
//! It is summed from `ĉₙ = cₙ/m` (`ĉ₁ = 1/(2(1 + g))`, `ĉₙ₊₁ = ĉₙ cₙ/(4aₙ₊₁)`).

/// The complete elliptic integrals for one complementary modulus `g`, and the
/// two differences Hertz's equations need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipticIntegrals {
    /// K(m), the complete integral of the first kind.
    pub k: f64,
    /// E(m), the complete integral of the second kind.
    pub e: f64,
    /// K − E, computed without cancellation.
    pub k_minus_e: f64,
    /// E − g²K = E − (1 − m)K, computed without cancellation.
    pub e_minus_g2k: f64,
    /// The parameter m = 1 − g².
    pub m: f64,
    /// τ = T/m² with the AGM tail T = Σₙ≥₁ 2ⁿ⁻¹ cₙ², so that
    /// `K − E = K (m/2 + τm²)` and `E − g²K = K (m/2 − τm²)`; 1/16 at the circle.
    pub tail_over_m2: f64,
}

/// K, E and the Hertz differences for the complementary modulus `g ∈ (0, 1]`
/// (the ratio of the minor to the major semi-axis).
///
/// Returns `None` for `g` outside `(0, 1]` or not finite.
pub fn complete_elliptic(g: f64) -> Option<EllipticIntegrals> {
    if !(g > 0.0 && g <= 1.0) {
        return None;
    }
    let m = (1.0 - g) * (1.0 + g);
    let (mut a, mut b) = (1.0_f64, g);
    // c₁ = (a₀ − b₀)/2 = (1 − g)/2 = m / (2(1 + g)).
    let mut c = m / (2.0 * (1.0 + g));
    let mut tail = 0.0; // Σ_{n≥1} 2^{n−1} c_n²
    let mut c_over_m = 1.0 / (2.0 * (1.0 + g)); // ĉ_n = c_n / m
    let mut tail_over_m2 = 0.0; // Σ_{n≥1} 2^{n−1} ĉ_n²
    let mut weight = 1.0; // 2^{n−1}
    for _ in 0..64 {
        let a_next = 0.5 * (a + b);
        let b_next = (a * b).sqrt();
        // c currently holds c_{n+1} = (a_n − b_n)/2 for the step just taken.
        tail += weight * c * c;
        tail_over_m2 += weight * c_over_m * c_over_m;
        weight *= 2.0;
        a = a_next;
        b = b_next;
        if c <= f64::EPSILON * a {
            break;
        }
        let four_a_next = 4.0 * (0.5 * (a + b));
        c_over_m *= c / four_a_next;
        c = c * c / four_a_next;
    }
    let k = std::f64::consts::PI / (2.0 * a);
    let k_minus_e = k * (0.5 * m + tail);
    let e_minus_g2k = k * (0.5 * m - tail);
    Some(EllipticIntegrals { k, e: k - k_minus_e, k_minus_e, e_minus_g2k, m, tail_over_m2 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// K and E by a slowly converging but independent method: Gauss–Legendre-free
    /// composite Simpson on the integrands, fine enough for 1e-13.
    fn by_quadrature(m: f64) -> (f64, f64) {
        let n = 20_000;
        let h = (PI / 2.0) / n as f64;
        let (mut k, mut e) = (0.0, 0.0);
        for i in 0..=n {
            let t = i as f64 * h;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let s = (1.0 - m * t.sin().powi(2)).sqrt();
            k += w / s;
            e += w * s;
        }
        (k * h / 3.0, e * h / 3.0)
    }

    #[test]
    fn agrees_with_direct_quadrature() {
        for &g in &[1.0, 0.9, 0.5, 0.3, 0.1, 0.05] {
            let r = complete_elliptic(g).unwrap();
            let (k, e) = by_quadrature(r.m);
            assert!((r.k - k).abs() < 1e-12 * k, "K at g={g}: {} vs {k}", r.k);
            assert!((r.e - e).abs() < 1e-12 * e, "E at g={g}: {} vs {e}", r.e);
        }
    }

    #[test]
    fn circle_and_known_values() {
        let r = complete_elliptic(1.0).unwrap();
        assert_eq!(r.m, 0.0);
        assert!((r.k - PI / 2.0).abs() < 1e-15 && (r.e - PI / 2.0).abs() < 1e-15);
        // Legendre's relation E K' + E' K − K K' = π/2 (m and 1 − m swap with g and √m).
        for &g in &[0.2_f64, 0.6, 0.95] {
            let a = complete_elliptic(g).unwrap();
            let b = complete_elliptic(a.m.sqrt()).unwrap();
            let lhs = a.e * b.k + b.e * a.k - a.k * b.k;
            assert!((lhs - PI / 2.0).abs() < 1e-14, "Legendre at g={g}: {lhs}");
        }
    }

    #[test]
    fn differences_have_no_cancellation_near_the_circle() {
        // Series: K − E = (π/4) m (1 + 3m/8 + …), E − (1−m)K = (π/4) m (1 + m/8 + …).
        let g: f64 = 1.0 - 1e-9;
        let r = complete_elliptic(g).unwrap();
        let m = r.m;
        let series1 = PI / 4.0 * m * (1.0 + 3.0 * m / 8.0);
        let series2 = PI / 4.0 * m * (1.0 + m / 8.0);
        assert!((r.k_minus_e - series1).abs() < 1e-14 * series1);
        assert!((r.e_minus_g2k - series2).abs() < 1e-14 * series2);
    }

    #[test]
    fn scaled_tail_matches_the_differences_and_its_circle_limit() {
        // Where m is not small, τ = (K − E − (E − g²K)) / (2K m²) from the differences.
        for &g in &[0.9_f64, 0.5, 0.2, 0.01] {
            let r = complete_elliptic(g).unwrap();
            let from_differences = (r.k_minus_e - r.e_minus_g2k) / (2.0 * r.k * r.m * r.m);
            assert!((r.tail_over_m2 - from_differences).abs() < 1e-13, "g={g}");
        }
        // Series: τ = 1/16 + m/32 + O(m²) (from T = Σ 2ⁿ⁻¹ cₙ², c₁ = m/(2(1 + g))).
        assert_eq!(complete_elliptic(1.0).unwrap().tail_over_m2, 1.0 / 16.0);
        let r = complete_elliptic(1.0 - 1e-6).unwrap();
        assert!((r.tail_over_m2 - (1.0 / 16.0 + r.m / 32.0)).abs() < 1e-11);
    }

    #[test]
    fn rejects_out_of_range() {
        for g in [0.0, -0.1, 1.0 + 1e-15, f64::NAN, f64::INFINITY] {
            assert!(complete_elliptic(g).is_none());
        }
    }
}
