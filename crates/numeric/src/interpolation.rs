//! Local polynomial models used by the stability scan.
//!
//! On a scan interval `[left, right]` a branch's real part is modelled by
//! the cubic `P₃` through the four nearest samples and, as an error
//! estimate, by the quadratic `Q` through three of them. Everything is
//! expressed in the local coordinate `u = (p − left) / (right − left)`, so
//! the interval is `u ∈ [0, 1]` and the coefficients stay well scaled.
//!
//! The widened model `P₃ ± |P₃ − Q|` has a neat closed form:
//! `P₃ + |P₃ − Q| = max(2P₃ − Q, Q)` and `P₃ − |P₃ − Q| = min(2P₃ − Q, Q)`,
//! so its extreme values on `[0, 1]` are those of one cubic and one
//! quadratic, found exactly from their stationary points.

/// A polynomial of degree ≤ 3 in `u`, `c₀ + c₁u + c₂u² + c₃u³`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cubic(pub(crate) [f64; 4]);

impl Cubic {
    pub(crate) fn eval(&self, u: f64) -> f64 {
        let [c0, c1, c2, c3] = self.0;
        ((c3 * u + c2) * u + c1) * u + c0
    }

    fn combine(a: Self, wa: f64, b: Self, wb: f64) -> Self {
        Self(std::array::from_fn(|k| wa * a.0[k] + wb * b.0[k]))
    }

    /// Stationary points strictly inside `(0, 1)`.
    pub(crate) fn stationary_points(&self) -> impl Iterator<Item = f64> {
        let [_, c1, c2, c3] = self.0;
        // c₁ + 2c₂u + 3c₃u² = 0, solved without cancellation.
        let (a, b, c) = (3.0 * c3, 2.0 * c2, c1);
        let mut roots = [f64::NAN; 2];
        if a == 0.0 {
            if b != 0.0 {
                roots[0] = -c / b;
            }
        } else {
            let discriminant = b * b - 4.0 * a * c;
            if discriminant >= 0.0 {
                let q = -0.5 * (b + discriminant.sqrt().copysign(b));
                roots[0] = q / a;
                if q != 0.0 {
                    roots[1] = c / q;
                }
            }
        }
        roots.into_iter().filter(|u| *u > 0.0 && *u < 1.0)
    }

    /// Real roots in `(0, 1)`, increasing: every sign change, plus any
    /// stationary point where the value is exactly zero (a touch). The
    /// stationary points split the interval into monotone pieces; each piece
    /// with a sign change holds exactly one root, found by bisection to
    /// `10⁻¹⁵`.
    pub(crate) fn roots_in_unit(&self) -> Vec<f64> {
        let mut breaks: Vec<f64> = self.stationary_points().collect();
        breaks.sort_unstable_by(f64::total_cmp);
        breaks.insert(0, 0.0);
        breaks.push(1.0);
        let mut roots = Vec::new();
        for piece in breaks.windows(2) {
            let (mut a, mut b) = (piece[0], piece[1]);
            let (fa, fb) = (self.eval(a), self.eval(b));
            if fb == 0.0 && b < 1.0 {
                roots.push(b);
            }
            if fa == 0.0 || fb == 0.0 || (fa < 0.0) == (fb < 0.0) {
                continue;
            }
            // 50 halvings locate the root to 1e-15 of the scan interval.
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                if (self.eval(m) < 0.0) == (fa < 0.0) {
                    a = m;
                } else {
                    b = m;
                }
            }
            roots.push(0.5 * (a + b));
        }
        roots
    }

    /// `(min, max)` over `u ∈ [0, 1]`.
    pub(crate) fn range_on_unit(&self) -> (f64, f64) {
        let ends = (self.eval(0.0), self.eval(1.0));
        self.stationary_points()
            .map(|u| self.eval(u))
            .fold((ends.0.min(ends.1), ends.0.max(ends.1)), |(lo, hi), v| (lo.min(v), hi.max(v)))
    }
}

/// The widened model of one branch on one interval.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BranchModel {
    /// The interpolating cubic `P₃`.
    pub(crate) cubic: Cubic,
    /// `2P₃ − Q`.
    pub(crate) reflected: Cubic,
    /// The error-estimate quadratic `Q`.
    pub(crate) quadratic: Cubic,
}

impl BranchModel {
    /// Upper model `P₃ + |P₃ − Q|` at `u`.
    #[cfg(test)]
    pub(crate) fn upper(&self, u: f64) -> f64 {
        self.reflected.eval(u).max(self.quadratic.eval(u))
    }

    /// Lower model `P₃ − |P₃ − Q|` at `u`.
    pub(crate) fn lower(&self, u: f64) -> f64 {
        self.reflected.eval(u).min(self.quadratic.eval(u))
    }

    /// Maximum of the upper model over `[0, 1]`.
    pub(crate) fn upper_max(&self) -> f64 {
        self.reflected.range_on_unit().1.max(self.quadratic.range_on_unit().1)
    }

    /// Minimum of the lower model over `[0, 1]`.
    pub(crate) fn lower_min(&self) -> f64 {
        self.reflected.range_on_unit().0.min(self.quadratic.range_on_unit().0)
    }
}

/// Four interpolation nodes around one interval, preprocessed so that
/// building a branch's model costs a few dozen flops.
pub(crate) struct LocalStencil {
    /// Newton basis `1, (u−u₀), (u−u₀)(u−u₁), (u−u₀)(u−u₁)(u−u₂)` in monomial form.
    cubic_basis: [Cubic; 4],
    /// Reciprocal node differences for the cubic's divided differences:
    /// `1/(u₁−u₀), 1/(u₂−u₁), 1/(u₃−u₂), 1/(u₂−u₀), 1/(u₃−u₁), 1/(u₃−u₀)`.
    cubic_reciprocals: [f64; 6],
    /// Which three of the four nodes the quadratic uses (increasing).
    quadratic_nodes: [usize; 3],
    quadratic_basis: [Cubic; 3],
    /// `1/(v₁−v₀), 1/(v₂−v₁), 1/(v₂−v₀)` for the quadratic's nodes `v`.
    quadratic_reciprocals: [f64; 3],
}

impl LocalStencil {
    /// `nodes` are four increasing parameter values containing the
    /// interval `[left, right]` between two of them. The quadratic drops the
    /// node farthest from the interval's centre.
    pub(crate) fn new(nodes: [f64; 4], left: f64, right: f64) -> Self {
        let width = right - left;
        let u: [f64; 4] = std::array::from_fn(|k| (nodes[k] - left) / width);
        let centre = 0.5;
        let quadratic_nodes = if (u[0] - centre).abs() >= (u[3] - centre).abs() { [1, 2, 3] } else { [0, 1, 2] };
        let v = quadratic_nodes.map(|k| u[k]);
        Self {
            cubic_basis: newton_basis(&u),
            cubic_reciprocals: [
                1.0 / (u[1] - u[0]),
                1.0 / (u[2] - u[1]),
                1.0 / (u[3] - u[2]),
                1.0 / (u[2] - u[0]),
                1.0 / (u[3] - u[1]),
                1.0 / (u[3] - u[0]),
            ],
            quadratic_nodes,
            quadratic_basis: {
                let basis = newton_basis(&[v[0], v[1], v[2], 0.0]);
                [basis[0], basis[1], basis[2]]
            },
            quadratic_reciprocals: [1.0 / (v[1] - v[0]), 1.0 / (v[2] - v[1]), 1.0 / (v[2] - v[0])],
        }
    }

    /// The cubic through `(u_k, y_k)`.
    pub(crate) fn cubic(&self, y: &[f64; 4]) -> Cubic {
        let r = &self.cubic_reciprocals;
        let d01 = (y[1] - y[0]) * r[0];
        let d12 = (y[2] - y[1]) * r[1];
        let d23 = (y[3] - y[2]) * r[2];
        let d012 = (d12 - d01) * r[3];
        let d123 = (d23 - d12) * r[4];
        let d0123 = (d123 - d012) * r[5];
        let b = &self.cubic_basis;
        Cubic(std::array::from_fn(|k| y[0] * b[0].0[k] + d01 * b[1].0[k] + d012 * b[2].0[k] + d0123 * b[3].0[k]))
    }

    /// The quadratic through three of the nodes.
    pub(crate) fn quadratic(&self, y: &[f64; 4]) -> Cubic {
        let w = self.quadratic_nodes.map(|k| y[k]);
        let r = &self.quadratic_reciprocals;
        let d01 = (w[1] - w[0]) * r[0];
        let d12 = (w[2] - w[1]) * r[1];
        let d012 = (d12 - d01) * r[2];
        let b = &self.quadratic_basis;
        Cubic(std::array::from_fn(|k| w[0] * b[0].0[k] + d01 * b[1].0[k] + d012 * b[2].0[k]))
    }

    /// Cubic, quadratic and reflected models of one branch.
    pub(crate) fn model(&self, y: &[f64; 4]) -> BranchModel {
        let cubic = self.cubic(y);
        let quadratic = self.quadratic(y);
        BranchModel { cubic, reflected: Cubic::combine(cubic, 2.0, quadratic, -1.0), quadratic }
    }
}

/// Monomial coefficients of the Newton basis on nodes `u₀, u₁, u₂`.
fn newton_basis(u: &[f64; 4]) -> [Cubic; 4] {
    let (u0, u1, u2) = (u[0], u[1], u[2]);
    [
        Cubic([1.0, 0.0, 0.0, 0.0]),
        Cubic([-u0, 1.0, 0.0, 0.0]),
        Cubic([u0 * u1, -(u0 + u1), 1.0, 0.0]),
        Cubic([-u0 * u1 * u2, u0 * u1 + u0 * u2 + u1 * u2, -(u0 + u1 + u2), 1.0]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stencil_reproduces_cubics_and_quadratics() {
        let nodes = [0.0, 0.3, 1.0, 1.7];
        let (left, right) = (0.3, 1.0);
        let stencil = LocalStencil::new(nodes, left, right);
        let cubic = |x: f64| 2.0 - x + 0.5 * x * x - 0.25 * x * x * x;
        let quadratic = |x: f64| 1.0 + x - 3.0 * x * x;
        let model_c = stencil.cubic(&nodes.map(cubic));
        let model_q = stencil.quadratic(&nodes.map(quadratic));
        for x in [0.3, 0.45, 0.8, 1.0, 1.3] {
            let u = (x - left) / (right - left);
            assert!((model_c.eval(u) - cubic(x)).abs() < 1e-13, "cubic at {x}");
            assert!((model_q.eval(u) - quadratic(x)).abs() < 1e-13, "quadratic at {x}");
        }
        // For a cubic the error estimate P₃ − Q is the cubic's deviation from
        // the quadratic through three nodes, which vanishes at those nodes.
        let model = stencil.model(&nodes.map(cubic));
        let at_node = (0.3 - left) / (right - left);
        assert!((model.upper(at_node) - model.lower(at_node)).abs() < 1e-13);
    }

    #[test]
    fn roots_in_unit_interval() {
        // (u − 0.1)(u − 0.5)(u − 0.9) = u³ − 1.5u² + 0.59u − 0.045.
        let roots = Cubic([-0.045, 0.59, -1.5, 1.0]).roots_in_unit();
        assert_eq!(roots.len(), 3);
        for (root, expected) in roots.iter().zip([0.1, 0.5, 0.9]) {
            assert!((root - expected).abs() < 1e-15, "{roots:?}");
        }
        // A double root (a touch) is reported once; a root outside (0, 1)
        // does not count.
        assert_eq!(Cubic([0.25, -1.0, 1.0, 0.0]).roots_in_unit(), vec![0.5]);
        assert_eq!(Cubic([-2.0, 1.0, 0.0, 0.0]).roots_in_unit(), Vec::<f64>::new());
        let linear = Cubic([-0.5, 1.0, 0.0, 0.0]).roots_in_unit();
        assert!(linear.len() == 1 && (linear[0] - 0.5).abs() < 1e-15, "{linear:?}");
    }

    #[test]
    fn range_on_unit_finds_interior_peak() {
        // 1 − 4(u − 0.4)² peaks at 1 inside the interval.
        let peak = Cubic([1.0 - 4.0 * 0.16, 8.0 * 0.4, -4.0, 0.0]);
        let (lo, hi) = peak.range_on_unit();
        assert!((hi - 1.0).abs() < 1e-15);
        assert!((lo - peak.eval(1.0)).abs() < 1e-15);
        // u³ − u has its minimum at 1/√3.
        let (lo, hi) = Cubic([0.0, -1.0, 0.0, 1.0]).range_on_unit();
        assert!((lo + 2.0 / (3.0 * 3f64.sqrt())).abs() < 1e-15);
        assert_eq!(hi, 0.0);
    }
}
