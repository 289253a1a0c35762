//! Pseudo-arclength continuation of periodic orbits of `x' = f(x, p)` in the parameter `p`.
//!
//! Unknowns `z = (x₀, T, p) ∈ ℝⁿ⁺²`; along a branch `G(z) = 0` with the `n + 1` equations of
//! single shooting (periodicity `x(T; x₀, p) − x₀` and the phase condition
//! `⟨f(x̂₀, p̂), x₀ − x̂₀⟩`, `x̂₀` the predicted point), whose Jacobian from the variational equations
//! is
//!
//! ```text
//! J = [ Φ − I   f(x(T))   ξ ]      (Φ = ∂x(T)/∂x₀, ξ = ∂x(T)/∂p, no finite differences)
//!     [ f̂ᵀ       0        0 ]
//! ```
//!
//! * Tangent: the null vector `τ` of `J`, from the bordered system `[J; (Wτ₋)ᵀ] τ = eₙ₊₂`
//!   (oriented by the previous tangent `τ₋`), normalised in the weighted norm
//!   `‖z‖²_W = Σ (zᵢ/sᵢ)²` with the caller's scales `s` for state, period and parameter.
//! * Predictor `z* = z + h τ`; corrector: Newton on `[G(z); ⟨Wτ, z − z*⟩] = 0` (the pseudo-arclength
//!   condition), converged by the criteria of [`find_periodic_orbit`](crate::find_periodic_orbit).
//!   It is a chord method: the matrix is the one of the point the step starts from (its
//!   variational flow is at hand), the iterations integrate `x(T)` alone (some thirty times
//!   cheaper than with `Φ` and `ξ` for a vehicle of tens of states), and a variational flow at
//!   the iterate refreshes the matrix whenever a step shrinks by less than 0.3 of the previous one.
//!   Convergence is judged by the same criteria as Newton's, and the returned point is always
//!   re-integrated with its variational equations and must meet the residual criterion on that
//!   flow too, so its multipliers, tangent and residual are exact for it; the chord changes the
//!   path to the point, not the point's tolerances.
//!   Step control: a failed or too-far (`‖z − z*‖_W > h`) or too-sharply-turning (`⟨τ, τ₋⟩_W <
//!   0.9`) step is retried at half the length; after a success the length is scaled by
//!   `target / iterations` (within ½–2) up to `max_step`, a chord iteration counting as half a
//!   Newton iteration.
//! * Folds of cycles: a sign change of `dp/ds` (`τ_p`) between consecutive points. The fold is
//!   located by Brent's method on `σ ↦ τ_p(z(σ))`, `z(σ)` the point corrected from `z + στ`, to
//!   `10⁻¹⁰` of the step, and reported with its own multipliers (one of which is then 1, double).
//! * Grazings: a sign change of `max σᵢ` or `min σᵢ` over the orbit (the range of switching
//!   function `i`, [`Flow::switching_range`]) between consecutive points is an orbit that starts
//!   (or stops) touching surface `i`. It is located like a fold, by Brent's method on
//!   `σ ↦ max σᵢ (z(σ))` (or `min`), to `10⁻¹⁰` of the step, and recorded as a [`Grazing`] with
//!   its orbit; another surface grazed at the same point (a symmetric orbit touches `σ = ±δ`
//!   together) is recorded with it without a second search. The branch steps over a grazing like
//!   any point: the predictor from the non-grazing side, the corrector on the far side (the flow
//!   locates every excursion across a surface, so it is continuous through the grazing, though
//!   not smooth: its Jacobian changes like the square root of the penetration, and the branch
//!   has a corner there), and the step control halving the step until the corrector converges;
//!   a step across a grazing is exempt from the turning test (the corner's turn does not shrink
//!   with the step), and the step after it starts no longer than the one that crossed it.
//! * Stops: `p` leaves `parameter_range`, the amplitude leaves `amplitude_range`, `max_points`
//!   reached, or the step length falls below `min_step` (the reason is recorded).
//! * Start at a Hopf point `(x*, p_H)` with critical eigenpair `iω`, `v`: the branch leaves
//!   `z_H = (x*, 2π/ω, p_H)` along `τ = (Re v, 0, 0)`, so the first predictor is
//!   `x₀ = x* + ε Re v/‖Re v‖_W`, `T = 2π/ω`; or from a given cycle, corrected by shooting first.

use std::ops::ControlFlow;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::critical::brent;
use crate::error::{NumericError, Result, ensure_dimension, ensure_finite};
use crate::floquet::{FloquetMultipliers, floquet_multipliers};
use crate::flow::{Flow, StateRange, flow, simulate};
use crate::shooting::{Factored, ShootingOptions, find_periodic_orbit, solve};
use crate::vector_field::VectorField;

/// A chord step must shrink at least by this factor over the previous one, or the corrector's
/// matrix is refreshed by a variational flow at the current iterate.
const CHORD_CONTRACTION: f64 = 0.3;

/// The chord iterations' plain integrations are this much tighter than the variational ones.
const PLAIN_FLOW_TIGHTENING: f64 = 10.0;

/// Where a branch of periodic orbits starts.
#[derive(Debug, Clone, PartialEq)]
pub enum BranchStart {
    /// At a Hopf point: the equilibrium `x*` at `p_H`, its critical eigenvalue `iω` (`ω > 0`) and
    /// eigenvector `v`; the first cycle is sought at distance `step` (weighted norm) from `x*`.
    Hopf {
        /// `x*`.
        equilibrium: DVector<f64>,
        /// `p_H`.
        parameter: f64,
        /// `ω`.
        frequency: f64,
        /// `v` with `A v = iω v`.
        eigenvector: DVector<Complex64>,
    },
    /// At a cycle near `(state, period)` at `parameter`, corrected by shooting first, followed
    /// towards increasing (`increasing_parameter`) or decreasing `p`.
    Cycle {
        /// A point near the cycle.
        state: DVector<f64>,
        /// Its period, roughly.
        period: f64,
        /// The parameter.
        parameter: f64,
        /// The direction in `p` to go.
        increasing_parameter: bool,
    },
}

/// How a branch point's amplitude is measured from the orbit's componentwise range.
#[derive(Debug, Clone)]
pub enum Amplitude {
    /// `maxₜ ‖x(t) − c‖∞`; `None` takes `c` = the Hopf equilibrium, or the origin for a cycle start.
    MaxNormAbout(Option<DVector<f64>>),
    /// `maxₜ xᵢ(t)` for the component `i`.
    ComponentMax(usize),
    /// A caller's measure of the range.
    Custom(fn(&StateRange) -> f64),
}

/// Typical sizes of the unknowns, which weight the arclength norm `Σ (zᵢ/sᵢ)²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationScales {
    /// Of every state component.
    pub state: f64,
    /// Of the period.
    pub period: f64,
    /// Of the parameter.
    pub parameter: f64,
}

impl Default for ContinuationScales {
    fn default() -> Self {
        Self { state: 1.0, period: 1.0, parameter: 1.0 }
    }
}

/// Settings of [`continue_periodic_orbits`].
#[derive(Debug, Clone)]
pub struct ContinuationOptions {
    /// Integration and Newton criteria, for the corrector and the initial shooting (the corrector
    /// gets `max(4, max_iterations / 3)` iterations before the step is halved).
    pub shooting: ShootingOptions,
    /// The first step (weighted arclength), also the distance of the first cycle from a Hopf point.
    pub initial_step: f64,
    /// Smallest step before giving up.
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Newton iterations aimed at per step.
    pub target_iterations: usize,
    /// Stop when `p` leaves this interval.
    pub parameter_range: (f64, f64),
    /// Stop when the amplitude leaves this interval.
    pub amplitude_range: (f64, f64),
    /// Largest number of branch points.
    pub max_points: usize,
    /// The arclength weights.
    pub scales: ContinuationScales,
    /// The amplitude measure.
    pub amplitude: Amplitude,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            shooting: ShootingOptions::default(),
            initial_step: 1e-2,
            min_step: 1e-8,
            max_step: 0.1,
            target_iterations: 4,
            parameter_range: (f64::NEG_INFINITY, f64::INFINITY),
            amplitude_range: (0.0, f64::INFINITY),
            max_points: 200,
            scales: ContinuationScales::default(),
            amplitude: Amplitude::MaxNormAbout(None),
        }
    }
}

/// One periodic orbit of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// `p`.
    pub parameter: f64,
    /// `T`.
    pub period: f64,
    /// The amplitude ([`ContinuationOptions::amplitude`]).
    pub amplitude: f64,
    /// A point `x₀` of the orbit.
    pub initial_state: DVector<f64>,
    /// The Floquet multipliers.
    pub multipliers: FloquetMultipliers,
    /// Whether every nontrivial multiplier is inside the unit circle.
    pub stable: bool,
    /// `dp/ds`, the parameter component of the unit tangent (changes sign at a fold).
    pub parameter_slope: f64,
    /// Weighted arclength from the branch's first point.
    pub arclength: f64,
    /// `‖x(T) − x₀‖∞`.
    pub periodicity_residual: f64,
    /// Newton iterations of its corrector.
    pub iterations: usize,
    /// The range of every switching function over the orbit (see [`Flow::switching_range`]).
    pub switching_range: StateRange,
    /// The range of every state component over the orbit, interior extrema included (see
    /// [`Flow::range`]).
    pub range: StateRange,
}

/// A located grazing: the orbit between branch points `after` and `after + 1` at which the
/// maximum (`maximum`) or the minimum of switching function `surface` over the orbit is zero, so
/// that the orbit touches that surface without crossing it.
#[derive(Debug, Clone, PartialEq)]
pub struct Grazing {
    /// The orbit there.
    pub point: BranchPoint,
    /// The index of the branch point before it.
    pub after: usize,
    /// The surface `σᵢ = 0` touched.
    pub surface: usize,
    /// Its maximum over the orbit crossed zero (`false`: its minimum).
    pub maximum: bool,
    /// Located by the root finder (`false`: it failed, and `point` is the branch point after the
    /// crossing).
    pub refined: bool,
}

/// A located fold (saddle-node) of cycles, between branch points `after` and `after + 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Fold {
    /// The orbit at the fold (its `parameter_slope` ≈ 0).
    pub point: BranchPoint,
    /// The index of the branch point before it.
    pub after: usize,
    /// Located by the root finder on `dp/ds` (`false`: it failed, and `point` is the bracketing
    /// branch point with the smaller `|dp/ds|`).
    pub refined: bool,
}

/// Why continuation stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// `p` left `parameter_range`.
    ParameterRange,
    /// The amplitude left `amplitude_range`.
    AmplitudeRange,
    /// `max_points` points were computed.
    MaxPoints,
    /// The step fell below `min_step`; the last failure is given.
    StepTooSmall(NumericError),
}

/// A branch of periodic orbits.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// The points, in the order followed.
    pub points: Vec<BranchPoint>,
    /// The folds located between them.
    pub folds: Vec<Fold>,
    /// The grazings located between them, in the order followed.
    pub grazings: Vec<Grazing>,
    /// Why it ended.
    pub stop: StopReason,
}

/// Whether `max σᵢ` or `min σᵢ` of some surface has another sign in `after` than in `before`.
fn crosses_grazing(before: &StateRange, after: &StateRange) -> bool {
    (0..before.min.len().min(after.min.len()))
        .any(|i| before.max[i] * after.max[i] < 0.0 || before.min[i] * after.min[i] < 0.0)
}

/// `max σᵢ` (`maximum`) or `min σᵢ` of `range`.
fn graze_value(range: &StateRange, surface: usize, maximum: bool) -> f64 {
    if maximum { range.max[surface] } else { range.min[surface] }
}

/// A corrected point with the flow at it.
struct Corrected {
    z: DVector<f64>,
    flow: Flow,
    iterations: usize,
    /// Newton iterations' worth of the work: a chord iteration counts half, since it converges
    /// linearly where Newton converges quadratically (what the step control compares with
    /// `target_iterations`).
    effort: f64,
}

struct Continuer<'a, F: ?Sized> {
    field: &'a F,
    options: &'a ContinuationOptions,
    n: usize,
    /// Squared inverse scales: `⟨a, b⟩_W = Σ wᵢ aᵢ bᵢ`.
    weights: DVector<f64>,
    centre: DVector<f64>,
}

impl<F: VectorField + ?Sized> Continuer<'_, F> {
    fn inner(&self, a: &DVector<f64>, b: &DVector<f64>) -> f64 {
        (0..a.len()).map(|i| self.weights[i] * a[i] * b[i]).sum()
    }

    fn normalise(&self, mut v: DVector<f64>) -> DVector<f64> {
        let norm = self.inner(&v, &v).sqrt();
        v /= norm;
        v
    }

    fn flow_at(&self, z: &DVector<f64>) -> Result<Flow> {
        let n = self.n;
        let (t, p) = (z[n], z[n + 1]);
        if t <= 0.0 {
            return Err(NumericError::DegenerateOrbit { reason: "the period left (0, ∞)" });
        }
        flow(self.field, &z.as_slice()[..n], p, t, &self.options.shooting.flow)
    }

    /// The `(n + 1) × (n + 2)` Jacobian `J` at `z` with phase normal `phase`, bordered by `row`.
    fn bordered(&self, flow: &Flow, phase: &[f64], row: &DVector<f64>) -> DMatrix<f64> {
        let n = self.n;
        let mut m = DMatrix::zeros(n + 2, n + 2);
        m.view_mut((0, 0), (n, n)).copy_from(&flow.state_transition);
        for i in 0..n {
            m[(i, i)] -= 1.0;
            m[(i, n)] = flow.derivative[i];
            m[(i, n + 1)] = flow.parameter_sensitivity[i];
            m[(n, i)] = phase[i];
        }
        for j in 0..n + 2 {
            m[(n + 1, j)] = row[j];
        }
        m
    }

    /// `x(T)` alone at `z` (no variational equations): the residual of a chord iteration.
    fn state_at(&self, z: &DVector<f64>) -> Result<DVector<f64>> {
        let n = self.n;
        let (t, p) = (z[n], z[n + 1]);
        if t <= 0.0 {
            return Err(NumericError::DegenerateOrbit { reason: "the period left (0, ∞)" });
        }
        // Ten times tighter than the variational flow: the chord converges to the root of this
        // map, which must lie well inside the tolerance of the variational flow's root (the two
        // differ by the integration error over `1 − μ`, large near a Hopf point or a fold).
        let mut integrator = self.options.shooting.flow.integrator.clone();
        integrator.rtol /= PLAIN_FLOW_TIGHTENING;
        integrator.atol /= PLAIN_FLOW_TIGHTENING;
        let run =
            simulate(self.field, &z.as_slice()[..n], (0.0, t), |_| p, &integrator, |_| ControlFlow::Continue(()))?;
        Ok(run.state)
    }

    /// `[G(z); ⟨normal, z − predicted⟩/‖normal‖_W]` from `x(T)` at `z`.
    fn residual(
        &self,
        z: &DVector<f64>,
        end: &DVector<f64>,
        predicted: &DVector<f64>,
        phase: &[f64],
        normal: &DVector<f64>,
    ) -> DVector<f64> {
        let n = self.n;
        let mut g = DVector::zeros(n + 2);
        for i in 0..n {
            g[i] = end[i] - z[i];
            g[n] += phase[i] * (z[i] - predicted[i]);
        }
        g[n + 1] = self.inner(normal, &(z - predicted)) / self.inner(normal, normal).sqrt();
        g
    }

    /// Newton on `[G(z); ⟨normal, z − predicted⟩] = 0` from `predicted`, as a chord method (see
    /// the module documentation): the matrix from `reference`'s flow (the branch point the step
    /// started from) or from a variational flow, refreshed by one at the current iterate when a
    /// step contracts by less than [`CHORD_CONTRACTION`]; the returned point is always verified
    /// with a variational flow at it, whose data it carries.
    fn correct(&self, predicted: &DVector<f64>, normal: &DVector<f64>, reference: Option<&Flow>) -> Result<Corrected> {
        let (n, shooting) = (self.n, &self.options.shooting);
        let mut phase = vec![0.0; n];
        self.field.evaluate(&predicted.as_slice()[..n], predicted[n + 1], &mut phase);
        ensure_finite(phase.iter(), "vector field f(x, p)")?;
        if phase.iter().all(|&v| v == 0.0) {
            return Err(NumericError::DegenerateOrbit { reason: "the predicted point is an equilibrium" });
        }
        const WHAT: &str = "continuation corrector matrix";
        let newton_limit = (shooting.max_iterations / 3).max(4);
        let iteration_limit = 3 * newton_limit;
        let row = normal.component_mul(&self.weights) / self.inner(normal, normal).sqrt();
        let mut matrix = reference.map(|flow| Factored::new(self.bordered(flow, &phase, &row), WHAT)).transpose()?;
        let mut refresh = matrix.is_none();
        let mut newton = 0;
        let mut z = predicted.clone();
        let (mut last_step, mut previous_step) = (f64::INFINITY, f64::INFINITY);
        let mut first_within = None;
        let mut residual = f64::INFINITY;
        for iteration in 0..=iteration_limit {
            let mut variational = None;
            let end = if refresh {
                let flow = self.flow_at(&z)?;
                matrix = Some(Factored::new(self.bordered(&flow, &phase, &row), WHAT)?);
                newton += 1;
                let end = flow.state.clone();
                variational = Some(flow);
                end
            } else {
                self.state_at(&z)?
            };
            let mut g = self.residual(&z, &end, predicted, &phase, normal);
            let step_bound = shooting.step_tolerance * (1.0 + z.amax());
            let residual_bound = shooting.residual_tolerance * (1.0 + z.rows(0, n).amax());
            residual = g.amax();
            // Newton, once within the criteria, has gone far past them; a chord iteration
            // converges linearly, so it goes on (cheaply) until the residual is a hundredth of
            // the bound or the steps stop shrinking (the integration's noise floor).
            let settled = residual <= 0.01 * residual_bound || last_step >= CHORD_CONTRACTION * previous_step;
            let within = residual <= residual_bound && last_step <= step_bound;
            if within && first_within.is_none() {
                first_within = Some((iteration, newton));
            }
            if within && settled {
                let flow = match variational {
                    Some(flow) => flow,
                    None => {
                        let flow = self.flow_at(&z)?;
                        g = self.residual(&z, &flow.state, predicted, &phase, normal);
                        residual = g.amax();
                        flow
                    }
                };
                if residual <= residual_bound {
                    // The step control's measure: the work until the criteria first held.
                    let (iterations, newtons) = first_within.unwrap_or((iteration, newton));
                    let effort = newtons as f64 + (iterations + 1 - newtons) as f64 / 3.0;
                    return Ok(Corrected { z, flow, iterations: iteration, effort });
                }
                // The variational integration (error control over more components) disagrees with
                // the plain one by more than the tolerance: Newton from its own matrix.
                matrix = Some(Factored::new(self.bordered(&flow, &phase, &row), WHAT)?);
                newton += 1;
            }
            if iteration == iteration_limit || newton > newton_limit {
                break;
            }
            let delta = matrix.as_ref().map_or(Err(NumericError::SingularJacobian { what: WHAT }), |m| m.solve(&-g))?;
            let step = delta.amax();
            refresh = step > CHORD_CONTRACTION * last_step;
            z += &delta;
            previous_step = last_step;
            last_step = step;
        }
        Err(NumericError::NewtonDidNotConverge { what: "continuation corrector", iterations: newton_limit, residual })
    }

    /// The unit tangent at a corrected point, oriented along `previous`.
    fn tangent(&self, corrected: &Corrected, previous: &DVector<f64>) -> Result<DVector<f64>> {
        let n = self.n;
        let row = previous.component_mul(&self.weights);
        let mut rhs = DVector::zeros(n + 2);
        rhs[n + 1] = 1.0;
        let m = self.bordered(&corrected.flow, corrected.flow.derivative.as_slice(), &row);
        Ok(self.normalise(solve(m, rhs, "continuation tangent system")?))
    }

    fn point(&self, corrected: &Corrected, tangent: &DVector<f64>, arclength: f64) -> Result<BranchPoint> {
        let n = self.n;
        let flow = &corrected.flow;
        let multipliers = floquet_multipliers(&flow.state_transition, flow.derivative.as_slice())?;
        let amplitude = match &self.options.amplitude {
            Amplitude::MaxNormAbout(Some(centre)) => flow.range.max_norm_about(centre.as_slice()),
            Amplitude::MaxNormAbout(None) => flow.range.max_norm_about(self.centre.as_slice()),
            Amplitude::ComponentMax(i) => flow.range.max[*i],
            Amplitude::Custom(measure) => measure(&flow.range),
        };
        let x0 = corrected.z.rows(0, n).into_owned();
        let periodicity_residual = (&flow.state - &x0).amax();
        Ok(BranchPoint {
            parameter: corrected.z[n + 1],
            period: corrected.z[n],
            amplitude,
            initial_state: x0,
            stable: multipliers.is_stable(),
            multipliers,
            parameter_slope: tangent[n + 1],
            arclength,
            periodicity_residual,
            iterations: corrected.iterations,
            switching_range: flow.switching_range.clone(),
            range: flow.range.clone(),
        })
    }

    /// A step of length `h` from `(z, τ)`: the corrected point, its tangent, or why not.
    fn step(
        &self,
        z: &DVector<f64>,
        reference: Option<&Flow>,
        tangent: &DVector<f64>,
        h: f64,
    ) -> Result<(Corrected, DVector<f64>)> {
        let predicted = z + tangent * h;
        let corrected = self.correct(&predicted, tangent, reference)?;
        let moved = &corrected.z - &predicted;
        if self.inner(&moved, &moved).sqrt() > h {
            return Err(NumericError::ContinuationFailed {
                parameter: corrected.z[self.n + 1],
                reason: "the corrector moved further than the step",
            });
        }
        let new_tangent = self.tangent(&corrected, tangent)?;
        // Across a grazing the branch has a corner (the flow's Jacobian changes like the square
        // root of the penetration): the turn there is the branch's, not a step too long.
        let across_grazing =
            reference.is_some_and(|r| crosses_grazing(&r.switching_range, &corrected.flow.switching_range));
        if !across_grazing && self.inner(&new_tangent, tangent) < 0.9 {
            return Err(NumericError::ContinuationFailed {
                parameter: corrected.z[self.n + 1],
                reason: "the branch turns too sharply for the step",
            });
        }
        Ok((corrected, new_tangent))
    }

    /// The point between `from` and the one a step `h` further along `tangent` at which
    /// `measure` of the corrected point is zero, given its values at the two ends (of opposite
    /// signs): Brent's method on the arclength `σ ↦ measure(z(σ))`, `z(σ)` corrected from
    /// `z + στ`, to `10⁻¹⁰` of the step. Folds and grazings are both located so.
    fn locate_on_step(
        &self,
        from: &Corrected,
        tangent: &DVector<f64>,
        h: f64,
        (at_start, at_end): (f64, f64),
        measure: impl Fn(&Corrected) -> Result<f64>,
    ) -> Result<(Corrected, DVector<f64>)> {
        let (z, reference) = (&from.z, Some(&from.flow));
        let value = |sigma: f64| measure(&self.correct(&(z + tangent * sigma), tangent, reference)?);
        let (sigma, _) = brent(value, (0.0, at_start), (h, at_end), None, |_| 1e-10 * h, 100)?;
        let corrected = self.correct(&(z + tangent * sigma), tangent, reference)?;
        let located_tangent = self.tangent(&corrected, tangent)?;
        Ok((corrected, located_tangent))
    }

    /// The fold between `(z, τ)` and the point a step `h` further, where `τ_p` changes sign.
    fn locate_fold(
        &self,
        from: &Corrected,
        tangent: &DVector<f64>,
        h: f64,
        slope_end: f64,
    ) -> Result<(Corrected, DVector<f64>)> {
        let n = self.n;
        let slope = |corrected: &Corrected| Ok(self.tangent(corrected, tangent)?[n + 1]);
        self.locate_on_step(from, tangent, h, (tangent[n + 1], slope_end), slope)
    }

    /// The grazing of `surface` between `from` and the point a step `h` further along `tangent`,
    /// where the orbit's `max σ` (`maximum`) or `min σ` is `value_end`, of the other sign.
    fn locate_grazing(
        &self,
        from: &Corrected,
        tangent: &DVector<f64>,
        h: f64,
        (surface, maximum): (usize, bool),
        value_end: f64,
    ) -> Result<(Corrected, DVector<f64>)> {
        let value = |corrected: &Corrected| Ok(graze_value(&corrected.flow.switching_range, surface, maximum));
        let start = graze_value(&from.flow.switching_range, surface, maximum);
        self.locate_on_step(from, tangent, h, (start, value_end), value)
    }

    /// The grazings between `from` and `to` (a step `h` along `tangent`), each located.
    fn grazings_between(
        &self,
        from: &Corrected,
        to: &Corrected,
        to_point: &BranchPoint,
        tangent: &DVector<f64>,
        h: f64,
        (after, arclength): (usize, f64),
    ) -> Result<Vec<Grazing>> {
        let (before, beyond) = (&from.flow.switching_range, &to.flow.switching_range);
        let crossing: Vec<(usize, bool)> = (0..before.min.len())
            .flat_map(|i| [(i, true), (i, false)])
            .filter(|&(i, maximum)| graze_value(before, i, maximum) * graze_value(beyond, i, maximum) < 0.0)
            .collect();
        let mut out: Vec<Grazing> = Vec::new();
        for &(surface, maximum) in &crossing {
            if out.iter().any(|g| g.surface == surface && g.maximum == maximum) {
                continue;
            }
            let end = graze_value(beyond, surface, maximum);
            let (point, refined) = match self.locate_grazing(from, tangent, h, (surface, maximum), end) {
                Ok((at, grazing_tangent)) => {
                    let offset = &at.z - &from.z;
                    (self.point(&at, &grazing_tangent, arclength + self.inner(&offset, &offset).sqrt())?, true)
                }
                Err(_) => (to_point.clone(), false),
            };
            // The other surfaces grazed at the same point (to within the root finder's accuracy
            // relative to their change over the step) come with it.
            let together: Vec<(usize, bool)> = crossing
                .iter()
                .copied()
                .filter(|&(i, m)| {
                    let change = graze_value(before, i, m).abs() + graze_value(beyond, i, m).abs();
                    (i, m) != (surface, maximum)
                        && refined
                        && graze_value(&point.switching_range, i, m).abs() <= 1e-6 * change
                })
                .collect();
            out.push(Grazing { point: point.clone(), after, surface, maximum, refined });
            for (i, m) in together {
                if !out.iter().any(|g| g.surface == i && g.maximum == m) {
                    out.push(Grazing { point: point.clone(), after, surface: i, maximum: m, refined });
                }
            }
        }
        out.sort_by(|a, b| a.point.arclength.total_cmp(&b.point.arclength));
        Ok(out)
    }
}

/// Follows a branch of periodic orbits in `p` (see the module documentation).
///
/// # Errors
/// [`NumericError::InvalidArgument`] for inconsistent options or start data (a non-positive
/// frequency, steps not `0 < min_step ≤ initial_step ≤ max_step`, an amplitude component out of
/// range); the errors of [`find_periodic_orbit`] for a cycle start; a first step from a Hopf point
/// that does not converge at any step down to `min_step` as [`NumericError::ContinuationFailed`].
/// Once the branch has a point, later failures end it with [`StopReason::StepTooSmall`].
pub fn continue_periodic_orbits<F: VectorField + ?Sized>(
    field: &F,
    start: &BranchStart,
    options: &ContinuationOptions,
) -> Result<Branch> {
    let n = field.dimension();
    validate(options, n)?;
    let scales = options.scales;
    let weights = DVector::from_fn(n + 2, |i, _| {
        let s = if i < n {
            scales.state
        } else if i == n {
            scales.period
        } else {
            scales.parameter
        };
        1.0 / (s * s)
    });
    let centre = match start {
        BranchStart::Hopf { equilibrium, .. } => equilibrium.clone(),
        BranchStart::Cycle { .. } => DVector::zeros(n),
    };
    let continuer = Continuer { field, options, n, weights, centre };

    let mut points = Vec::new();
    let mut folds = Vec::new();
    let mut grazings = Vec::new();
    let (mut current, mut tangent, mut h);
    match start {
        BranchStart::Hopf { equilibrium, parameter, frequency, eigenvector } => {
            ensure_dimension("Hopf equilibrium length", n, equilibrium.len())?;
            ensure_dimension("Hopf eigenvector length", n, eigenvector.len())?;
            ensure_finite(equilibrium.iter().chain([*parameter, *frequency].iter()), "Hopf point")?;
            if frequency.is_nan() || *frequency <= 0.0 {
                return Err(NumericError::InvalidArgument { what: "Hopf frequency", reason: "must be positive" });
            }
            let mut direction = DVector::zeros(n + 2);
            for i in 0..n {
                direction[i] = eigenvector[i].re;
            }
            if direction.iter().all(|&v| v == 0.0) {
                return Err(NumericError::InvalidArgument { what: "Hopf eigenvector", reason: "has a zero real part" });
            }
            let hopf = DVector::from_fn(n + 2, |i, _| {
                if i < n {
                    equilibrium[i]
                } else if i == n {
                    2.0 * std::f64::consts::PI / frequency
                } else {
                    *parameter
                }
            });
            let direction = continuer.normalise(direction);
            // The first cycle: steps from the Hopf point, halved until one converges.
            h = options.initial_step;
            let first = loop {
                match continuer.step(&hopf, None, &direction, h) {
                    Ok(found) => break found,
                    Err(_) if h * 0.5 < options.min_step => {
                        return Err(NumericError::ContinuationFailed {
                            parameter: *parameter,
                            reason: "no cycle found near the Hopf point down to the smallest step",
                        });
                    }
                    Err(_) => h *= 0.5,
                }
            };
            let (corrected, first_tangent) = first;
            points.push(continuer.point(&corrected, &first_tangent, 0.0)?);
            current = corrected;
            tangent = first_tangent;
        }
        BranchStart::Cycle { state, period, parameter, increasing_parameter } => {
            let orbit = find_periodic_orbit(field, state.as_slice(), *period, *parameter, &options.shooting)?;
            let mut z0 = DVector::zeros(n + 2);
            z0.rows_mut(0, n).copy_from(&orbit.initial_state);
            z0[n] = orbit.period;
            z0[n + 1] = orbit.parameter;
            let corrected = Corrected {
                flow: continuer.flow_at(&z0)?,
                z: z0,
                iterations: orbit.iterations,
                effort: orbit.iterations as f64,
            };
            let mut along_p = DVector::zeros(n + 2);
            along_p[n + 1] = if *increasing_parameter { 1.0 } else { -1.0 };
            // Bordered by e_p: the tangent with τ_p = ±1, then normalised.
            let first_tangent = continuer.tangent(&corrected, &along_p.component_div(&continuer.weights))?;
            points.push(continuer.point(&corrected, &first_tangent, 0.0)?);
            current = corrected;
            tangent = first_tangent;
            h = options.initial_step;
        }
    }

    let mut arclength = 0.0;
    let stop = loop {
        if points.len() >= options.max_points {
            break StopReason::MaxPoints;
        }
        let (corrected, new_tangent) = match continuer.step(&current.z, Some(&current.flow), &tangent, h) {
            Ok(found) => found,
            Err(error) => {
                h *= 0.5;
                if h < options.min_step {
                    break StopReason::StepTooSmall(error);
                }
                continue;
            }
        };
        let p = corrected.z[n + 1];
        if p < options.parameter_range.0 || p > options.parameter_range.1 {
            break StopReason::ParameterRange;
        }
        let slope_before = tangent[n + 1];
        let offset = &corrected.z - &current.z;
        let step_arclength = continuer.inner(&offset, &offset).sqrt();
        // The amplitude first: a branch that reaches a Hopf point passes through it (to the same
        // cycles a half period on), where dp/ds changes sign too, and that is not a fold.
        let point = continuer.point(&corrected, &new_tangent, arclength + step_arclength)?;
        let amplitude = point.amplitude;
        if amplitude < options.amplitude_range.0 || amplitude > options.amplitude_range.1 {
            break StopReason::AmplitudeRange;
        }
        if slope_before * new_tangent[n + 1] < 0.0 {
            let fold = match continuer.locate_fold(&current, &tangent, h, new_tangent[n + 1]) {
                Ok((at_fold, fold_tangent)) => {
                    let offset = &at_fold.z - &current.z;
                    let fold_arclength = arclength + continuer.inner(&offset, &offset).sqrt();
                    Fold {
                        point: continuer.point(&at_fold, &fold_tangent, fold_arclength)?,
                        after: points.len() - 1,
                        refined: true,
                    }
                }
                // Not refined: the end of the step nearer the fold (smaller |dp/ds|) stands for it.
                Err(_) if new_tangent[n + 1].abs() < slope_before.abs() => Fold {
                    point: continuer.point(&corrected, &new_tangent, arclength + step_arclength)?,
                    after: points.len() - 1,
                    refined: false,
                },
                Err(_) => Fold { point: points[points.len() - 1].clone(), after: points.len() - 1, refined: false },
            };
            folds.push(fold);
        }
        let grazed =
            continuer.grazings_between(&current, &corrected, &point, &tangent, h, (points.len() - 1, arclength))?;
        let crossed_grazing = !grazed.is_empty();
        grazings.extend(grazed);
        arclength += step_arclength;
        let iterations = corrected.effort.max(1.0);
        points.push(point);
        current = corrected;
        tangent = new_tangent;
        let grown = h * (options.target_iterations as f64 / iterations).clamp(0.5, 2.0);
        // Past a grazing the branch's curvature is singular: no longer step than the one that crossed.
        h = if crossed_grazing { grown.min(h) } else { grown }.min(options.max_step);
    };
    Ok(Branch { points, folds, grazings, stop })
}

fn validate(options: &ContinuationOptions, n: usize) -> Result<()> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let s = options.scales;
    if !(positive(options.min_step)
        && options.min_step <= options.initial_step
        && options.initial_step <= options.max_step
        && options.max_step.is_finite())
    {
        return Err(NumericError::InvalidArgument {
            what: "continuation steps",
            reason: "need 0 < min_step ≤ initial_step ≤ max_step, all finite",
        });
    }
    if !(positive(s.state) && positive(s.period) && positive(s.parameter)) {
        return Err(NumericError::InvalidArgument {
            what: "continuation scales",
            reason: "must be positive and finite",
        });
    }
    if options.target_iterations == 0 || options.max_points == 0 {
        return Err(NumericError::InvalidArgument {
            what: "continuation options",
            reason: "target_iterations and max_points must be positive",
        });
    }
    if let Amplitude::ComponentMax(i) = options.amplitude
        && i >= n
    {
        return Err(NumericError::InvalidArgument {
            what: "amplitude component",
            reason: "exceeds the state dimension",
        });
    }
    if options.parameter_range.0.is_nan()
        || options.parameter_range.1.is_nan()
        || options.amplitude_range.0.is_nan()
        || options.amplitude_range.1.is_nan()
    {
        return Err(NumericError::NonFinite { what: "continuation ranges" });
    }
    Ok(())
}
