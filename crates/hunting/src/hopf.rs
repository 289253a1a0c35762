//! The Hopf bifurcation at the linear critical speed: its type and the amplitude equation.
//!
//! At `V_c`, `A(V_c)` (the linear state matrix) has eigenvalues `±iω` with right eigenvector `p`
//! (`A p = iω p`) and left eigenvector `w` (`wᵀ A = iω wᵀ`), normalised so that the reference
//! wheelset's lateral displacement `eᵀp = 1` and `wᵀp = 1`. Writing the motion as
//! `x = r Re(p e^{iθ})` (`r` the amplitude of that wheelset) and averaging the projection
//! `wᵀ N(x)` of the nonlinear creep term over one turn of `θ` gives
//!
//! `ṙ = σ (V − V_c) r + a r^k`,   `σ = Re dλ/dV = Re wᵀ (∂A/∂V) p`,
//! `a = 2 ⟨Re(e^{−iθ} wᵀ N_k(Re(p e^{iθ})))⟩_θ`,
//!
//! `N_k` the law's leading nonlinear term, homogeneous of degree `k`. For the
//! Shen–Hedrick–Elkins law `k = 2` (the leading correction `−F|F|/(3μN)` has no second derivative
//! at `F = 0`, so Kuznetsov's first Lyapunov coefficient does not exist: the averaged `a` is the
//! coefficient that decides); for the cubic law `k = 3`, and the first Lyapunov coefficient
//! `l₁ = Re⟨q, C(p, p, p̄)⟩/(2ω)` (Kuznetsov, *Elements of Applied Bifurcation Theory*, §3.5,
//! with no quadratic term) is computed too from the trilinear form in closed form, a second route
//! to `a = ω l₁/4` (for `x = z p + z̄ p̄`, `r = 2|z|`).
//!
//! With `σ > 0` (the vehicle loses stability as `V` rises) the bifurcation is supercritical
//! for `a < 0` (a stable cycle grows above `V_c`) and subcritical for `a > 0` (an unstable
//! cycle exists below `V_c`); the predicted amplitude is `r = (−σ(V − V_c)/a)^{1/(k−1)}`.
//! The average is a trapezoidal sum over [`AVERAGING_POINTS`] angles (spectrally accurate for
//! the smooth law; for `|F|` with a kink where a wheel's force ellipse degenerates, second order).

use numeric::{Complex64, DVector, SpeedDependentSystem};
use raildyn::ModelError;

use crate::creep::CreepLaw;
use crate::model::NonlinearVehicle;

/// Angles of the averaging sum.
pub const AVERAGING_POINTS: usize = 4096;

/// Which side of `V_c` the cycles born at the Hopf point lie, and their stability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HopfType {
    /// Stable cycles above `V_c`.
    Supercritical,
    /// Unstable cycles below `V_c`.
    Subcritical,
}

impl HopfType {
    /// `"supercritical"` or `"subcritical"`.
    pub fn name(self) -> &'static str {
        match self {
            HopfType::Supercritical => "supercritical",
            HopfType::Subcritical => "subcritical",
        }
    }
}

/// The local analysis at the linear critical speed.
#[derive(Clone, Debug)]
pub struct HopfPoint {
    /// `V_c`.
    pub critical_speed: f64,
    /// `ω` (rad/s).
    pub frequency: f64,
    /// `σ = Re dλ/dV`.
    pub growth_rate_slope: f64,
    /// `k`, the degree of the leading nonlinear term.
    pub degree: u32,
    /// `a`, the averaged coefficient of `r^k`.
    pub coefficient: f64,
    /// For the cubic law: Kuznetsov's first Lyapunov coefficient `l₁` and `a = ω l₁ / 4` from it.
    pub lyapunov: Option<(f64, f64)>,
    /// The type.
    pub kind: HopfType,
    /// Index of the wheelset whose lateral displacement is the amplitude `r`.
    pub reference_axle: usize,
    /// `p`, normalised as above.
    pub right: DVector<Complex64>,
}

impl HopfPoint {
    /// The amplitude `r` the amplitude equation predicts at `speed`, where a cycle exists.
    pub fn predicted_amplitude(&self, speed: f64) -> Option<f64> {
        let ratio = -self.growth_rate_slope * (speed - self.critical_speed) / self.coefficient;
        (ratio > 0.0).then(|| ratio.powf(1.0 / (self.degree as f64 - 1.0)))
    }

    /// The state `r Re(p e^{iθ})` on the predicted cycle.
    pub fn cycle_state(&self, amplitude: f64, phase: f64) -> Vec<f64> {
        let rotation = Complex64::from_polar(1.0, phase);
        self.right.iter().map(|p| amplitude * (p * rotation).re).collect()
    }

    /// The phrase naming the kind of `coefficient`.
    pub fn coefficient_kind(&self) -> &'static str {
        if self.degree == 2 {
            "averaged quadratic coefficient a of dr/dt = σ(V − V_c) r + a r² (the first Lyapunov coefficient does \
             not exist for this law)"
        } else {
            "averaged cubic coefficient a of dr/dt = σ(V − V_c) r + a r³ (equal to ω l₁/4, l₁ the first Lyapunov \
             coefficient)"
        }
    }
}

/// The Hopf analysis of `vehicle` at its linear critical speed `critical_speed` (frequency
/// `frequency` rad/s, from the eigenvalue scan), the amplitude measured on `reference_axle`.
pub fn hopf_point(
    vehicle: &NonlinearVehicle,
    critical_speed: f64,
    frequency: f64,
    reference_axle: usize,
) -> Result<HopfPoint, ModelError> {
    let law = vehicle.nonlinearity().creep_law;
    let Some(degree) = law.leading_degree() else {
        return Err(ModelError::Form("the linear creep law has no nonlinear term: there is no Hopf type".into()));
    };
    let system = vehicle.linear_system();
    let a = system.state_matrix(critical_speed);
    let fail = |what: &str, e: numeric::NumericError| ModelError::Form(format!("{what}: {e}"));
    let values = numeric::eigenvalues(&a).map_err(|e| fail("eigenvalues at the critical speed", e))?;
    let lambda = *values
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|x, y| (x.im - frequency).abs().total_cmp(&(y.im - frequency).abs()))
        .ok_or_else(|| ModelError::Form("no oscillatory eigenvalue at the critical speed".into()))?;
    let right = numeric::eigenvector(&a, lambda).map_err(|e| fail("right eigenvector", e))?;
    let left = numeric::eigenvector(&a.transpose(), lambda).map_err(|e| fail("left eigenvector", e))?;
    let n = vehicle.coordinate_count();
    let axle = &vehicle.axles()[reference_axle];
    let mut e = DVector::<Complex64>::zeros(2 * n);
    e[axle.lateral] += Complex64::new(1.0, 0.0);
    e[axle.yaw] += Complex64::new(axle.offset, 0.0);
    let reference = e.dot(&right);
    if reference.norm() < 1e-9 * right.iter().fold(0.0f64, |m, z| m.max(z.norm())) {
        return Err(ModelError::Form("the critical mode does not move the reference wheelset".into()));
    }
    let right = right / reference;
    let left = &left / left.dot(&right);
    // A(V) = A₀ + A₁/V exactly (the creep damping), so ∂A/∂V = −A₁/V².
    let a2 = system.state_matrix(2.0 * critical_speed);
    let a1 = (&a - &a2) / (1.0 / critical_speed - 1.0 / (2.0 * critical_speed));
    let da = a1 * (-1.0 / (critical_speed * critical_speed));
    let dac = da.map(|x| Complex64::new(x, 0.0));
    let sigma = left.dot(&(&dac * &right)).re;
    if sigma.is_nan() || sigma <= 0.0 {
        return Err(ModelError::Form(format!(
            "the critical eigenvalue does not cross into instability as the speed rises (Re dλ/dV = {sigma:e})"
        )));
    }
    let mut sum = 0.0;
    let mut x = vec![0.0; 2 * n];
    for j in 0..AVERAGING_POINTS {
        let theta = 2.0 * std::f64::consts::PI * j as f64 / AVERAGING_POINTS as f64;
        let rotation = Complex64::from_polar(1.0, theta);
        for (xi, p) in x.iter_mut().zip(right.iter()) {
            *xi = (p * rotation).re;
        }
        let force = vehicle.leading_creep_correction(&x, critical_speed);
        let projected = project(vehicle, &left, &force);
        sum += (projected * rotation.conj()).re;
    }
    let coefficient = 2.0 * sum / AVERAGING_POINTS as f64;
    if !coefficient.is_finite() || coefficient == 0.0 {
        return Err(ModelError::Form(format!("the averaged coefficient is {coefficient:e}: no Hopf type")));
    }
    let lyapunov = (law == CreepLaw::Cubic).then(|| {
        let g21 = cubic_trilinear_projection(vehicle, &left, &right, critical_speed);
        let l1 = g21.re / (2.0 * lambda.im);
        (l1, lambda.im * l1 / 4.0)
    });
    let kind = if coefficient < 0.0 { HopfType::Supercritical } else { HopfType::Subcritical };
    Ok(HopfPoint {
        critical_speed,
        frequency: lambda.im,
        growth_rate_slope: sigma,
        degree,
        coefficient,
        lyapunov,
        kind,
        reference_axle,
        right,
    })
}

/// `wᵀ (0, M⁻¹ Q)` for a generalised force `Q`.
fn project(vehicle: &NonlinearVehicle, left: &DVector<Complex64>, force: &[f64]) -> Complex64 {
    let n = vehicle.coordinate_count();
    let acceleration = vehicle.mass_inverse() * DVector::from_column_slice(force);
    (0..n).map(|i| left[n + i] * acceleration[i]).sum()
}

/// `⟨q, C(p, p, p̄)⟩ = wᵀ C(p, p, p̄)` for the cubic law, from the closed-form trilinear form of
/// `G(F) = −κ F (F·F)`, `κ = 4/(27 (μN)²)`: `D³G[u, v, w] = −2κ (u (v·w) + v (u·w) + w (u·v))`.
fn cubic_trilinear_projection(
    vehicle: &NonlinearVehicle,
    left: &DVector<Complex64>,
    right: &DVector<Complex64>,
    speed: f64,
) -> Complex64 {
    let n = vehicle.coordinate_count();
    let limit = vehicle.nonlinearity().friction_coefficient * vehicle.normal_load();
    let kappa = 4.0 / (27.0 * limit * limit);
    let mut q = DVector::<Complex64>::zeros(n);
    for (l, b) in vehicle.wheel_maps(speed) {
        let lc = l.map(|x| Complex64::new(x, 0.0));
        let p = &lc * right;
        let pbar = p.map(|z| z.conj());
        let dot = |u: &DVector<Complex64>, v: &DVector<Complex64>| u[0] * v[0] + u[1] * v[1];
        let c = (&p * (dot(&p, &pbar) * 2.0) + &pbar * dot(&p, &p)) * Complex64::new(-2.0 * kappa, 0.0);
        q += b.transpose().map(|x| Complex64::new(x, 0.0)) * c;
    }
    let minv = vehicle.mass_inverse().map(|x| Complex64::new(x, 0.0));
    let acceleration = minv * q;
    (0..n).map(|i| left[n + i] * acceleration[i]).sum()
}
