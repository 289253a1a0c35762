//! Creep laws: how the linear creep force of one wheel, `F_lin = (−f γ, −f′ γ′)`, is reduced
//! when it approaches the friction limit `μN`.
//!
//! Every law scales the linear force by `g(u)`, `u = |F_lin|/(μN)`, keeping its direction:
//!
//! * [`CreepLaw::Linear`]: `g = 1` (the paper's linear creep);
//! * [`CreepLaw::ShenHedrickElkins`]: the magnitude is `μN(u − u²/3 + u³/27)` for `u < 3` and
//!   `μN` beyond (Shen, Hedrick & Elkins 1983), so `g = 1 − u/3 + u²/27`, then `1/u`. Its leading
//!   correction `−F|F|/(3μN)` is homogeneous of degree 2 and has no second derivative at `F = 0`;
//! * [`CreepLaw::Cubic`]: a smooth law of this crate, magnitude `μN(u − 4u³/27)` for `u < 3/2`
//!   and `μN` beyond, so `g = 1 − 4u²/27`, then `1/u`. It is analytic at `F = 0` with leading
//!   correction `−4F|F|²/(27(μN)²)`, of degree 3, so the first Lyapunov coefficient exists.
//!
//! Both saturating laws reach `μN` with zero slope (at `u = 3`, resp. `3/2`), so the force is
//! C¹ in `F_lin` everywhere and needs no switching surface.

/// A creep law, by its name in a vehicle file's `[nonlinear]` table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CreepLaw {
    /// Linear creep, no saturation.
    Linear,
    /// Shen, Hedrick and Elkins' cubic-in-`u` saturation.
    ShenHedrickElkins,
    /// A smooth law with a cubic leading correction (this crate's).
    Cubic,
}

impl CreepLaw {
    /// Every law, in the order listed in messages.
    pub const ALL: [CreepLaw; 3] = [CreepLaw::Linear, CreepLaw::ShenHedrickElkins, CreepLaw::Cubic];

    /// The name used in a file.
    pub fn name(self) -> &'static str {
        match self {
            CreepLaw::Linear => "linear",
            CreepLaw::ShenHedrickElkins => "shen_hedrick_elkins",
            CreepLaw::Cubic => "cubic",
        }
    }

    /// The law called `name`.
    pub fn from_name(name: &str) -> Option<CreepLaw> {
        CreepLaw::ALL.into_iter().find(|l| l.name() == name)
    }

    /// `u` beyond which the force is saturated at `μN` (infinite for the linear law).
    pub fn saturation(self) -> f64 {
        match self {
            CreepLaw::Linear => f64::INFINITY,
            CreepLaw::ShenHedrickElkins => 3.0,
            CreepLaw::Cubic => 1.5,
        }
    }

    /// `(g(u), g′(u))` for `u = |F_lin|/(μN) ≥ 0`.
    pub fn scale(self, u: f64) -> (f64, f64) {
        if u >= self.saturation() {
            return (1.0 / u, -1.0 / (u * u));
        }
        match self {
            CreepLaw::Linear => (1.0, 0.0),
            CreepLaw::ShenHedrickElkins => (1.0 - u / 3.0 + u * u / 27.0, -1.0 / 3.0 + 2.0 * u / 27.0),
            CreepLaw::Cubic => (1.0 - 4.0 * u * u / 27.0, -8.0 * u / 27.0),
        }
    }

    /// The degree `k` of the leading nonlinear term (2 or 3); `None` for the linear law.
    pub fn leading_degree(self) -> Option<u32> {
        match self {
            CreepLaw::Linear => None,
            CreepLaw::ShenHedrickElkins => Some(2),
            CreepLaw::Cubic => Some(3),
        }
    }

    /// The leading nonlinear correction of the force, `F_lin·(g(u) − 1)` to its lowest order in
    /// `F_lin`, for the friction limit `limit = μN`.
    pub fn leading_correction(self, force: [f64; 2], limit: f64) -> [f64; 2] {
        let magnitude = force[0].hypot(force[1]);
        let factor = match self {
            CreepLaw::Linear => 0.0,
            CreepLaw::ShenHedrickElkins => -magnitude / (3.0 * limit),
            CreepLaw::Cubic => -4.0 * magnitude * magnitude / (27.0 * limit * limit),
        };
        [force[0] * factor, force[1] * factor]
    }

    /// The saturated force `g(u)·F_lin` and its Jacobian `∂F/∂F_lin` (row-major 2×2).
    pub fn force(self, linear: [f64; 2], limit: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        if self == CreepLaw::Linear {
            return (linear, [[1.0, 0.0], [0.0, 1.0]]);
        }
        let magnitude = linear[0].hypot(linear[1]);
        let u = magnitude / limit;
        let (g, dg) = self.scale(u);
        let force = [g * linear[0], g * linear[1]];
        // ∂(g F)/∂F = g I + g′(u) F Fᵀ/(μN |F|); the second term vanishes with |F| (it is O(|F|)).
        let c = if magnitude > 0.0 { dg / (limit * magnitude) } else { 0.0 };
        let jacobian = [
            [g + c * linear[0] * linear[0], c * linear[0] * linear[1]],
            [c * linear[1] * linear[0], g + c * linear[1] * linear[1]],
        ];
        (force, jacobian)
    }
}

impl std::fmt::Display for CreepLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magnitudes_are_the_stated_polynomials_and_reach_the_limit_with_zero_slope() {
        for u in [0.1, 0.7, 1.2, 2.5, 2.999] {
            let (g, _) = CreepLaw::ShenHedrickElkins.scale(u);
            assert!((g * u - (u - u * u / 3.0 + u * u * u / 27.0)).abs() < 1e-15);
        }
        for law in [CreepLaw::ShenHedrickElkins, CreepLaw::Cubic] {
            let s = law.saturation();
            let below = law.scale(s * (1.0 - 1e-9));
            let above = law.scale(s * (1.0 + 1e-9));
            // Magnitude u·g continuous and equal to 1 (μN); its slope g + u g′ zero on both sides.
            assert!((below.0 * s - 1.0).abs() < 1e-8 && (above.0 * s - 1.0).abs() < 1e-8, "{law}");
            assert!((below.0 + s * below.1).abs() < 1e-8 && (above.0 + s * above.1).abs() < 1e-8, "{law}");
        }
    }

    #[test]
    fn force_jacobian_matches_finite_differences() {
        for law in CreepLaw::ALL {
            for linear in [[0.3, -0.4], [2.0, 1.5], [-0.01, 0.002], [4.0, -3.0]] {
                let (_, j) = law.force(linear, 1.0);
                for k in 0..2 {
                    let h = 1e-6;
                    let mut plus = linear;
                    let mut minus = linear;
                    plus[k] += h;
                    minus[k] -= h;
                    let (fp, _) = law.force(plus, 1.0);
                    let (fm, _) = law.force(minus, 1.0);
                    for i in 0..2 {
                        let fd = (fp[i] - fm[i]) / (2.0 * h);
                        assert!((fd - j[i][k]).abs() < 1e-7, "{law} {linear:?} ∂F{i}/∂F{k}: {fd} vs {}", j[i][k]);
                    }
                }
            }
        }
    }

    #[test]
    fn leading_correction_is_the_lowest_order_of_the_law() {
        for law in [CreepLaw::ShenHedrickElkins, CreepLaw::Cubic] {
            let k = law.leading_degree().unwrap() as i32;
            for eps in [1e-2, 1e-3] {
                let linear = [0.6 * eps, -0.8 * eps];
                let (force, _) = law.force(linear, 1.0);
                let correction = law.leading_correction(linear, 1.0);
                let remainder = (force[0] - linear[0] - correction[0]).hypot(force[1] - linear[1] - correction[1]);
                // The next term is one order higher.
                assert!(remainder < 1.0 * eps.powi(k + 1), "{law}: {remainder}");
                assert!(correction[0].hypot(correction[1]) > 0.01 * eps.powi(k), "{law}");
            }
        }
    }
}
