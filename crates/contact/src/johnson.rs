//! Vermeulen and Johnson's approximate theory of rolling with creep for an
//! *elliptical* contact (P. J. Vermeulen and K. L. Johnson, J. Appl. Mech. 31,
//! 338–340, 1964; the circle is Johnson's, J. Appl. Mech. 25, 1958), in its
//! linear (small-creepage) limit, derived here from its assumption. The paper
//! itself was not available; what follows is this crate's derivation, named as
//! such, checked against a numerical integral of Cerruti's solution (tests) and
//! against the circular displacement field Johnson publishes (*Contact
//! Mechanics*, 1985, eq. 3.92).
//!
//! # The assumption
//!
//! The adhesion region is an ellipse similar to the contact ellipse (semi-axes
//! `ka, kb`, `0 < k ≤ 1`) touching it at the leading edge, centred at
//! `x = d = (1 − k) a`, and the traction in the direction of the creepage is the
//! difference of two ellipsoidal (Hertz-shaped) distributions,
//!
//! ```text
//! q = μp₀ √(1 − x²/a² − y²/b²) − μp₀ k √(1 − (x − d)²/(ka)² − y²/(kb)²),
//! ```
//!
//! which equals μp (full slip) outside the adhesion ellipse.
//!
//! # The displacement of an ellipsoidal traction
//!
//! Cerruti's point force `Qₓ` displaces the surface by
//! `uₓ = Qₓ/(2πG) [(1 − ν)/ρ + ν (x − ξ)²/ρ³]`. For the traction
//! `q₀ √(1 − x²/a² − y²/b²)` in `x`, in polar coordinates `(ρ, θ)` about a field
//! point inside the ellipse, the radial integral over each full chord is
//! `(π/8)√Γ (ρ₊ − ρ₋)²` with `Γ = cos²θ/a² + sin²θ/b²`, so that
//!
//! ```text
//! uₓ = q₀/(4G) ∫₀^π w(θ) [Γ(1 − x²/a² − y²/b²) + (x cosθ/a² + y sinθ/b²)²] Γ^(−3/2) dθ,
//! w(θ) = (1 − ν) + ν cos²θ,
//! ```
//!
//! a quadratic: `uₓ = (q₀/G)(U₀ − Uₓₓ x² − U_yy y²)` (the `xy` term integrates to
//! zero), with
//!
//! ```text
//! U₀  = ½ ∫₀^{π/2} w Γ^(−1/2) dθ,
//! Uₓₓ = 1/(2a²b²) ∫₀^{π/2} w sin²θ Γ^(−3/2) dθ,
//! U_yy = 1/(2a²b²) ∫₀^{π/2} w cos²θ Γ^(−3/2) dθ.
//! ```
//!
//! With the major semi-axis along `y` (`a ≤ b`, `g = a/b`) Γ⁻¹ ∝ (1 − m sin²θ)
//! with `m = 1 − g²`; with it along `x` (`a ≥ b`, `g = b/a`) the same after
//! `θ → π/2 − θ`. All the integrals are then combinations of `K(m)`, `E(m)` and
//! the AGM tail `τ = T/m²` of [`crate::elliptic`] (`K − E = K(m/2 + τm²)`,
//! `E − g²K = K(m/2 − τm²)`):
//!
//! ```text
//! ∫ (1 − m s²)^(−1/2) = K,           ∫ s² (1 − m s²)^(−1/2) = K(½ + τm),
//! ∫ c² (1 − m s²)^(−1/2) = K(½ − τm),
//! ∫ s² (1 − m s²)^(−3/2) = K(½ − τm)/g²,   ∫ s⁴ (1 − m s²)^(−3/2) = K(½ − 2τ + τm)/g²,
//! ∫ c² (1 − m s²)^(−3/2) = K(½ + τm),      ∫ s²c² (1 − m s²)^(−3/2) = 2Kτ,
//! ∫ c⁴ (1 − m s²)^(−3/2) = K(½ + τm − 2τ)            (s = sin θ, c = cos θ, over 0 … π/2),
//! ```
//!
//! free of cancellation at the circle (`m → 0`, `τ → 1/16`). At `a = b` they
//! give `U₀ = π(2 − ν)a/8`, `Uₓₓ = π(4 − 3ν)/(32a)`, `U_yy = π(4 − ν)/(32a)`:
//! Johnson's eq. 3.92, which this module does not restate but reproduces.
//!
//! # The creep coefficients
//!
//! Both distributions have the same `Uₓₓ q₀/G` (the second is `k` times the first
//! on an ellipse `k` times smaller: `Uₓₓ ∝ 1/a`), so inside the adhesion ellipse
//! the strain `∂uₓ/∂x` of the difference is the constant `2 μp₀ Uₓₓ d/G`; for two
//! bodies of the same material the creepage is twice that. With
//! `Q = μN(1 − k³)` and `N = (2/3)πab p₀`, as `Q → 0` (`1 − k ≈ Q/(3μN)`)
//!
//! ```text
//! ξ = 4 μp₀ Uₓₓ a (1 − k)/G → 2 a Uₓₓ Q /(πab G),   i.e.   f = πabG/Φ,  Φ = 2a Uₓₓ(a, b, ν).
//! ```
//!
//! For a lateral traction the creepage is the cross-strain `∂u_y/∂x` of the same
//! construction; by symmetry `u_y(x, y; a, b)` of a traction in `y` is
//! `uₓ(y, x; b, a)`, so `ψ₁ = 2a U_yy(b, a, ν)` and `f′ = πabG/ψ₁`. In closed
//! form, with `K, m, τ` at the axis ratio `g`:
//!
//! ```text
//! a ≤ b:  Φ = K[(1 − ν)(½ − τm) + 2ντg²],         ψ₁ = K[(1 − ν)(½ − τm) + ν(½ − 2τ + τm)],
//! a ≥ b:  Φ = gK[(1 − ν)(½ + τm) + 2ντ],           ψ₁ = gK[(1 − ν)(½ + τm) + ν(½ + τm − 2τ)].
//! ```
//!
//! Limits (from these forms): at `a = b`, `Φ = π(4 − 3ν)/16`, `ψ₁ = π(4 − ν)/16`;
//! as `a/b → 0`, `Φ → 1 − ν`, `ψ₁ → 1` (so `f/f′ → 1/(1 − ν)`); as `a/b → ∞`,
//! `Φ ≈ (b/a) ln(4a/b)`, `ψ₁ ≈ (1 − ν)(b/a) ln(4a/b)` (so `f/f′ → 1 − ν`, as
//! slowly as `1/ln(a/b)`).
//!
//! # Not the Cattaneo–Mindlin compliance
//!
//! The traction `q₀(1 − x²/a² − y²/b²)^(−1/2)` of Cattaneo and Mindlin displaces
//! the contact *uniformly* (it is `d/dt` of `t` times the ellipsoidal traction on
//! the ellipse scaled by `t`, whose displacement inside is
//! `(q₀/G)(t²U₀ − Uₓₓx² − U_yy y²)`: uniform `2tU₀ q₀/G`). A uniform displacement
//! has no strain, so it carries no creepage: the compliance gives `U₀`
//! (∝ 2 − ν at the circle), the creep coefficient needs `Uₓₓ` (∝ 4 − 3ν).
//!
//! This is an approximation (the adhesion region is assumed, not solved for);
//! Kalker's exact linear theory ([`crate::kalker`]) is the reference. Same
//! material for both bodies.

use crate::ContactError;
use crate::elliptic::complete_elliptic;

/// The displacement of the ellipsoidal traction `q₀ √(1 − x²/a² − y²/b²)` in
/// `x`: inside the ellipse `uₓ = (q₀/G)(U₀ − Uₓₓ x² − U_yy y²)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TractionDisplacement {
    /// `U₀` (length).
    pub constant: f64,
    /// `Uₓₓ` (1/length).
    pub xx: f64,
    /// `U_yy` (1/length).
    pub yy: f64,
}

impl TractionDisplacement {
    /// `uₓ` at `(x, y)` inside the ellipse for traction amplitude `q0` and
    /// shear modulus `shear_modulus`.
    pub fn at(&self, q0: f64, shear_modulus: f64, x: f64, y: f64) -> f64 {
        q0 / shear_modulus * (self.constant - self.xx * x * x - self.yy * y * y)
    }
}

/// The displacement field of an ellipsoidal traction in `x` on the ellipse
/// with semi-axes `a` (along `x`) and `b`, Poisson's ratio `nu` (module doc).
pub fn ellipsoidal_traction_displacement(a: f64, b: f64, nu: f64) -> Result<TractionDisplacement, ContactError> {
    for (name, value) in [("semi-axis a", a), ("semi-axis b", b)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ContactError::NonPositive { name, value });
        }
    }
    if !(nu.is_finite() && (0.0..=0.5).contains(&nu)) {
        return Err(ContactError::PoissonRatio { value: nu });
    }
    let (major, minor) = if a <= b { (b, a) } else { (a, b) };
    let r = complete_elliptic(minor / major).ok_or(ContactError::TooElongated { curvature_ratio: minor / major })?;
    let (k, m, tau) = (r.k, r.m, r.tail_over_m2);
    // The seven integrals of the module doc, all times 1/K (g² factors kept apart).
    let s2_half = 0.5 + tau * m; // ∫ s² (1 − m s²)^(−1/2) / K  and  ∫ c² (…)^(−3/2) / K
    let c2_half = 0.5 - tau * m; // ∫ c² (1 − m s²)^(−1/2) / K  and  g² ∫ s² (…)^(−3/2) / K
    let s4 = 0.5 - 2.0 * tau + tau * m; // g² ∫ s⁴ (1 − m s²)^(−3/2) / K
    let s2c2 = 2.0 * tau; // ∫ s²c² (1 − m s²)^(−3/2) / K
    let c4 = s2_half - 2.0 * tau; // ∫ c⁴ (1 − m s²)^(−3/2) / K
    let w = 1.0 - nu;
    Ok(if a <= b {
        // Γ^(−1/2) = a (1 − m s²)^(−1/2), Γ^(−3/2) = a³ (1 − m s²)^(−3/2); g = a/b.
        TractionDisplacement {
            constant: 0.5 * a * k * (w + nu * c2_half),
            xx: k / (2.0 * a) * (w * c2_half + nu * s2c2 * (a / b) * (a / b)),
            yy: a * k / (2.0 * b * b) * (w * s2_half + nu * c4),
        }
    } else {
        // θ → π/2 − θ: Γ^(−1/2) = b (1 − m s²)^(−1/2), Γ^(−3/2) = b³ (1 − m s²)^(−3/2),
        // w = (1 − ν) + ν s², and the factors s² ↔ c²; g = b/a.
        TractionDisplacement {
            constant: 0.5 * b * k * (w + nu * s2_half),
            xx: b * k / (2.0 * a * a) * (w * s2_half + nu * s2c2),
            yy: k / (2.0 * b) * (w * c2_half + nu * s4),
        }
    })
}

/// Vermeulen and Johnson's creep functions `Φ` and `ψ₁` (module doc), so that
/// `f = πabG/Φ` and `f′ = πabG/ψ₁`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CreepFunctions {
    /// `Φ` (longitudinal).
    pub phi: f64,
    /// `ψ₁` (lateral).
    pub psi: f64,
}

impl CreepFunctions {
    /// `f/f′ = ψ₁/Φ`.
    pub fn ratio(&self) -> f64 {
        self.psi / self.phi
    }
}

/// `Φ` and `ψ₁` at the axis ratio `a/b = ratio` (any positive value down to an
/// ellipse of 1 : 10¹⁵) and Poisson's ratio `nu ∈ [0, 0.5]`.
pub fn creep_functions(ratio: f64, nu: f64) -> Result<CreepFunctions, ContactError> {
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(ContactError::NonPositive { name: "axis ratio a/b", value: ratio });
    }
    let longitudinal = ellipsoidal_traction_displacement(ratio, 1.0, nu)?;
    let lateral = ellipsoidal_traction_displacement(1.0, ratio, nu)?;
    Ok(CreepFunctions { phi: 2.0 * ratio * longitudinal.xx, psi: 2.0 * ratio * lateral.yy })
}

/// Vermeulen and Johnson's linear creep coefficients `(f, f′) = (πabG/Φ, πabG/ψ₁)`
/// for semi-axes `a` (rolling) and `b`, shear modulus `G` and Poisson's ratio `ν`.
pub fn creep_coefficients(a: f64, b: f64, shear_modulus: f64, nu: f64) -> Result<(f64, f64), ContactError> {
    for (name, value) in [("semi-axis a", a), ("semi-axis b", b), ("shear modulus", shear_modulus)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ContactError::NonPositive { name, value });
        }
    }
    let c = creep_functions(a / b, nu)?;
    let s = std::f64::consts::PI * a * b * shear_modulus;
    Ok((s / c.phi, s / c.psi))
}

/// The circle `a = b = radius` of [`creep_coefficients`] (Johnson 1958).
pub fn circular_creep_coefficients(radius: f64, shear_modulus: f64, nu: f64) -> Result<(f64, f64), ContactError> {
    creep_coefficients(radius, radius, shear_modulus, nu)
}
