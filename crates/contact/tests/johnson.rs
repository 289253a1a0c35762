//! Vermeulen and Johnson's theory: the displacement field of an ellipsoidal
//! traction it rests on, checked by integrating Cerruti's point-force solution
//! numerically and against Johnson's published circular field; the creep
//! functions Φ, ψ₁ against a direct quadrature of their defining integrals, their
//! limits, and Kalker's exact linear theory.

use contact::ContactError;
use contact::johnson::{
    TractionDisplacement, circular_creep_coefficients, creep_coefficients, creep_functions,
    ellipsoidal_traction_displacement,
};
use contact::kalker::TABLE_AXIS_RATIOS;
use contact::kalker_coefficients;
use std::f64::consts::PI;

/// ∫∫ q(ξ, η) w(θ)/ρ dξ dη over the ellipse (semi-axes a along x, b along y) for
/// q = √(1 − ξ²/a² − η²/b²), in polar coordinates about the field point (x, y)
/// inside (ρ dρ cancels 1/ρ): along each ray 1 − s = γ(ρ₊ − ρ)(ρ − ρ₋), the radial
/// integral by Gauss–Legendre after ρ = ρ₋ + h(1 − cos φ), which smooths the
/// square root at both roots, the angular one by the trapezoid rule (periodic).
fn weighted_potential(
    (a, b): (f64, f64),
    (x, y): (f64, f64),
    weight: impl Fn(f64) -> f64,
    n_theta: usize,
    n_radial: usize,
) -> f64 {
    let (nodes, weights) = gauss_legendre(n_radial);
    let mut total = 0.0;
    for k in 0..n_theta {
        let th = 2.0 * PI * (k as f64 + 0.5) / n_theta as f64;
        let (c, s) = (th.cos(), th.sin());
        let gamma = c * c / (a * a) + s * s / (b * b);
        let beta = -2.0 * (x * c / (a * a) + y * s / (b * b));
        let alpha = 1.0 - x * x / (a * a) - y * y / (b * b);
        let disc = (beta * beta + 4.0 * alpha * gamma).sqrt();
        let (hi, lo) = ((beta + disc) / (2.0 * gamma), (beta - disc) / (2.0 * gamma));
        let half = 0.5 * (hi - lo);
        let phi0 = (1.0 + lo / half).clamp(-1.0, 1.0).acos();
        let mut radial = 0.0;
        for (t, w) in nodes.iter().zip(&weights) {
            let phi = phi0 + (PI - phi0) * 0.5 * (t + 1.0);
            radial += w * 0.5 * (PI - phi0) * gamma.sqrt() * half * half * phi.sin().powi(2);
        }
        total += weight(th) * radial;
    }
    total * 2.0 * PI / n_theta as f64
}

fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let legendre = |z: f64| {
        let (mut p0, mut p1) = (1.0, z);
        for k in 2..=n {
            let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
            p0 = p1;
            p1 = p2;
        }
        (p1, n as f64 * (z * p1 - p0) / (z * z - 1.0))
    };
    let mut x = Vec::with_capacity(n);
    let mut w = Vec::with_capacity(n);
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(z);
            let dz = p / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(z);
        x.push(z);
        w.push(2.0 / ((1.0 - z * z) * dp * dp));
    }
    (x, w)
}

/// ∫₀^{π/2} f(θ) dθ by 20-point Gauss–Legendre on panels graded geometrically
/// towards both ends (where a long or a thin ellipse concentrates the integrand).
fn graded_quadrature(f: impl Fn(f64) -> f64) -> f64 {
    let (nodes, weights) = gauss_legendre(20);
    let mut breaks = vec![0.0];
    breaks.extend((1..=60).rev().map(|k| PI / 4.0 * 0.5f64.powi(k)));
    breaks.extend((0..=60).map(|k| PI / 2.0 - PI / 4.0 * 0.5f64.powi(k)));
    breaks.push(PI / 2.0);
    let mut total = 0.0;
    for w in breaks.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        for (t, wt) in nodes.iter().zip(&weights) {
            total += wt * 0.5 * (hi - lo) * f(lo + 0.5 * (hi - lo) * (t + 1.0));
        }
    }
    total
}

/// Cerruti: a tangential point force Qₓ at the origin displaces the surface by
/// uₓ = Qₓ/(2πG) [(1 − ν)/ρ + ν x²/ρ³] (and a force in y likewise with y). Integrated
/// numerically over the ellipsoidal traction on circles and on ellipses of either
/// orientation, uₓ must equal the closed form, and u_y of a traction in y must equal
/// the closed form with the axes exchanged (the symmetry ψ₁ rests on).
#[test]
fn displacement_field_of_an_ellipsoidal_traction_by_cerruti() {
    let (g, q0) = (8.0e10, 1.0e8);
    for &(a, b) in &[(0.007, 0.007), (0.004, 0.009), (0.009, 0.003), (0.002, 0.010), (0.010, 0.0025)] {
        let longitudinal = ellipsoidal_traction_displacement(a, b, 0.0).unwrap();
        assert!(longitudinal.constant > 0.0);
        for &nu in &[0.0, 0.25, 0.3, 0.5] {
            let u = ellipsoidal_traction_displacement(a, b, nu).unwrap();
            let lateral = ellipsoidal_traction_displacement(b, a, nu).unwrap();
            for &(fx, fy) in &[(0.0, 0.0), (0.4, 0.0), (0.0, 0.6), (-0.5, 0.3), (0.2, -0.8)] {
                let (x, y) = (fx * a, fy * b);
                // (x − ξ)/ρ = −cos θ along the ray from the field point.
                let ux = q0 / (2.0 * PI * g)
                    * weighted_potential((a, b), (x, y), |t| (1.0 - nu) + nu * t.cos().powi(2), 2048, 24);
                let uy = q0 / (2.0 * PI * g)
                    * weighted_potential((a, b), (x, y), |t| (1.0 - nu) + nu * t.sin().powi(2), 2048, 24);
                let closed = u.at(q0, g, x, y);
                let closed_lateral = lateral.at(q0, g, y, x);
                assert!(((ux - closed) / closed).abs() < 1e-10, "a={a} b={b} ν={nu} ({fx},{fy}): {ux} vs {closed}");
                assert!(((uy - closed_lateral) / closed_lateral).abs() < 1e-10, "lateral a={a} b={b} ν={nu}");
            }
        }
    }
}

/// At a = b the elliptical forms give Johnson's published circular field (Contact
/// Mechanics, 1985, eq. 3.92): uₓ = π q₀/(32 G a) [4(2 − ν)a² − (4 − 3ν)x² − (4 − ν)y²].
#[test]
fn circle_is_johnsons_published_field() {
    for &a in &[1.0, 0.007] {
        for &nu in &[0.0, 0.25, 0.3, 0.5] {
            let TractionDisplacement { constant, xx, yy } = ellipsoidal_traction_displacement(a, a, nu).unwrap();
            let s = PI / (32.0 * a);
            assert!((constant - s * 4.0 * (2.0 - nu) * a * a).abs() < 1e-15 * constant.abs().max(1.0));
            assert!((xx - s * (4.0 - 3.0 * nu)).abs() < 1e-14 * xx);
            assert!((yy - s * (4.0 - nu)).abs() < 1e-14 * yy);
        }
    }
}

/// The closed forms of Φ and ψ₁ against a direct quadrature of their defining
/// integrals Φ = a²b ∫₀^{π/2} w_x s² (b²c² + a²s²)^(−3/2) dθ (w_x = 1 − ν + νc²) and
/// ψ₁ likewise with w_y = 1 − ν + νs², from a/b = 10⁻⁴ to 10⁴.
#[test]
fn creep_functions_against_direct_quadrature() {
    for k in -16..=16 {
        let r = 10f64.powf(k as f64 / 4.0);
        for &nu in &[0.0, 0.25, 0.3, 0.5] {
            let f = creep_functions(r, nu).unwrap();
            let kernel = |t: f64, w: f64| {
                let (c, s) = (t.cos(), t.sin());
                r * r * w * s * s / (c * c + r * r * s * s).powf(1.5)
            };
            let phi = graded_quadrature(|t| kernel(t, 1.0 - nu + nu * t.cos().powi(2)));
            let psi = graded_quadrature(|t| kernel(t, 1.0 - nu + nu * t.sin().powi(2)));
            assert!(((f.phi - phi) / phi).abs() < 1e-12, "a/b={r} ν={nu}: Φ {} vs {phi}", f.phi);
            assert!(((f.psi - psi) / psi).abs() < 1e-12, "a/b={r} ν={nu}: ψ₁ {} vs {psi}", f.psi);
        }
    }
}

/// The limits of the module doc: at the circle Φ = π(4 − 3ν)/16, ψ₁ = π(4 − ν)/16
/// (they come out of the elliptical forms); as a/b → 0, Φ → 1 − ν and ψ₁ → 1; as
/// a/b → ∞, with g = b/a and K = K(1 − g²) ≈ ln(4/g): Φ/(gK) → 1 − (1 + ν)/K and
/// ψ₁/(gK) → (1 − ν) + (2ν − 1)/K, so that f/f′ → 1 − ν, logarithmically.
#[test]
fn limits() {
    for &nu in &[0.0, 0.25, 0.3, 0.5] {
        let circle = creep_functions(1.0, nu).unwrap();
        assert!((circle.phi - PI * (4.0 - 3.0 * nu) / 16.0).abs() < 1e-15);
        assert!((circle.psi - PI * (4.0 - nu) / 16.0).abs() < 1e-15);
        let thin = creep_functions(1e-6, nu).unwrap();
        assert!((thin.phi - (1.0 - nu)).abs() < 1e-9 && (thin.psi - 1.0).abs() < 1e-9, "ν={nu}: {thin:?}");
        let g: f64 = 1e-9;
        let long = creep_functions(1.0 / g, nu).unwrap();
        let k = (4.0 / g).ln();
        assert!((long.phi / (g * k) - (1.0 - (1.0 + nu) / k)).abs() < 1e-12, "ν={nu}");
        assert!((long.psi / (g * k) - ((1.0 - nu) + (2.0 * nu - 1.0) / k)).abs() < 1e-12, "ν={nu}");
        assert!((long.ratio() - (1.0 - nu)).abs() < 2.0 / k, "ν={nu}: {}", long.ratio());
    }
}

/// Structure shared with Kalker's table: at ν = 0 the longitudinal and lateral
/// coefficients coincide for every a/b (C₁₁ = C₂₂ in the table), and for ν > 0
/// f/f′ falls monotonically with a/b, through 1 at an a/b between 3 and 4.
#[test]
fn structure_shared_with_kalker() {
    let ratios: Vec<f64> = (0..=240).map(|k| 10f64.powf(-3.0 + k as f64 / 40.0)).collect();
    for &r in &ratios {
        let f = creep_functions(r, 0.0).unwrap();
        assert!((f.phi - f.psi).abs() <= 1e-15 * f.phi, "a/b={r}");
    }
    for &nu in &[0.25, 0.3, 0.5] {
        let curve: Vec<f64> = ratios.iter().map(|&r| creep_functions(r, nu).unwrap().ratio()).collect();
        assert!(curve.windows(2).all(|w| w[1] < w[0]), "ν={nu}");
        let through_one = ratios.iter().zip(&curve).find(|(_, q)| **q < 1.0).map(|(r, _)| *r).unwrap();
        assert!((3.0..4.0).contains(&through_one), "ν={nu}: {through_one}");
    }
}

/// Against Kalker's exact linear theory over his whole table: the approximate
/// theory is too stiff everywhere, C₁₁ᵛʲ = π/Φ and C₂₂ᵛʲ = π/ψ₁ lying 5–30 % above
/// Kalker's (15–23 % at the circle; 4/π − 1 = 27 % in the thin limit, where both
/// theories' asymptotes are known in closed form).
#[test]
fn against_kalker_over_the_table() {
    let mut ratios: Vec<f64> = TABLE_AXIS_RATIOS.to_vec();
    ratios.extend(TABLE_AXIS_RATIOS.iter().rev().skip(1).map(|g| 1.0 / g));
    for &nu in &[0.0, 0.25, 0.5] {
        for &r in &ratios {
            let f = creep_functions(r, nu).unwrap();
            let k = kalker_coefficients(r, nu).unwrap();
            let (q11, q22) = (PI / f.phi / k.c11, PI / f.psi / k.c22);
            assert!((1.05..1.30).contains(&q11) && (1.05..1.30).contains(&q22), "a/b={r} ν={nu}: {q11} {q22}");
            if r == 1.0 {
                assert!((1.14..1.24).contains(&q11) && (1.14..1.24).contains(&q22), "circle ν={nu}");
            }
        }
        // Thin limit: π/(1 − ν) against Kalker's π²/(4(1 − ν)).
        let thin = creep_functions(1e-9, nu).unwrap();
        assert!((PI / thin.phi / (PI * PI / (4.0 * (1.0 - nu))) - 4.0 / PI).abs() < 1e-7);
    }
}

/// Dimensional coefficients: f = πabG/Φ, f′ = πabG/ψ₁; the circle helper is the
/// elliptical formula at a = b.
#[test]
fn dimensional_coefficients() {
    let (a, b, g, nu) = (0.004, 0.009, 8.0e10, 0.3);
    let (f, fp) = creep_coefficients(a, b, g, nu).unwrap();
    let c = creep_functions(a / b, nu).unwrap();
    assert!((f - PI * a * b * g / c.phi).abs() < 1e-9 * f && (fp - PI * a * b * g / c.psi).abs() < 1e-9 * fp);
    let (fc, fpc) = circular_creep_coefficients(0.006, g, nu).unwrap();
    assert_eq!((fc, fpc), creep_coefficients(0.006, 0.006, g, nu).unwrap());
    assert!((fc - 16.0 * g * 0.006 * 0.006 / (4.0 - 3.0 * nu)).abs() < 1e-9 * fc);
}

#[test]
fn refusals_name_the_value() {
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        match creep_functions(bad, 0.3) {
            Err(ContactError::NonPositive { value, .. }) => assert!(value == bad || value.is_nan()),
            other => panic!("{bad}: {other:?}"),
        }
    }
    assert!(matches!(creep_functions(1.0, 0.6), Err(ContactError::PoissonRatio { value }) if value == 0.6));
    assert!(matches!(creep_coefficients(0.01, 0.01, -1.0, 0.3), Err(ContactError::NonPositive { .. })));
    let message = creep_functions(-2.0, 0.3).unwrap_err().to_string();
    assert!(message.contains("-2"), "{message}");
}
