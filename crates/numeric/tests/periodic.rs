//! Flow with sensitivities and events, shooting and Floquet multipliers, against closed forms.

mod fields;

use std::f64::consts::PI;
use std::ops::ControlFlow;

use fields::{OneSidedSpring, SUBCRITICAL, SUPERCRITICAL, VanDerPol};
use numeric::{
    DMatrix, Dopri5Options, FlowOptions, NumericError, ShootingOptions, VectorField, find_periodic_orbit,
    floquet_multipliers, flow, simulate,
};

/// The supercritical normal form's solution from `(r₀, 0)`: `r² = p/(1 + (p/r₀² − 1)e^{−2pt})`, `θ = t`.
fn supercritical_solution(r0: f64, p: f64, t: f64) -> [f64; 2] {
    let r = (p / (1.0 + (p / (r0 * r0) - 1.0) * (-2.0 * p * t).exp())).sqrt();
    [r * t.cos(), r * t.sin()]
}

/// `r' = p r − r³`, `θ' = 1 + r²`: radial and angular motion coupled, still in closed form.
struct TwistedHopf;

impl VectorField for TwistedHopf {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], p: f64, out: &mut [f64]) {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let (g, w) = (p - r2, 1.0 + r2);
        out[0] = g * x[0] - w * x[1];
        out[1] = g * x[1] + w * x[0];
    }
    fn jacobian(&self, x: &[f64], p: f64, out: &mut DMatrix<f64>) {
        let (a, b) = (x[0], x[1]);
        let r2 = a * a + b * b;
        let (g, w) = (p - r2, 1.0 + r2);
        out[(0, 0)] = g - 2.0 * a * a - 2.0 * a * b;
        out[(0, 1)] = -2.0 * a * b - w - 2.0 * b * b;
        out[(1, 0)] = -2.0 * a * b + w + 2.0 * a * a;
        out[(1, 1)] = g - 2.0 * b * b + 2.0 * a * b;
    }
    fn parameter_derivative(&self, x: &[f64], _p: f64, out: &mut [f64]) {
        out.copy_from_slice(x);
    }
}

/// From `(r₀, 0)`: `r² = p/(1 + c e^{−2pt})`, `c = p/r₀² − 1`, `θ = t + ½ ln((e^{2pt} + c)/(1 + c))`.
fn twisted_solution(r0: f64, p: f64, t: f64) -> [f64; 2] {
    let c = p / (r0 * r0) - 1.0;
    let r = (p / (1.0 + c * (-2.0 * p * t).exp())).sqrt();
    let theta = t + 0.5 * (((2.0 * p * t).exp() + c) / (1.0 + c)).ln();
    [r * theta.cos(), r * theta.sin()]
}

fn fixed_steps(h: f64) -> FlowOptions {
    // Tolerances so loose that every step of length h is accepted: a fixed-step integration.
    let integrator =
        Dopri5Options { rtol: 1e6, atol: 1e6, initial_step: Some(h), max_step: Some(h), max_steps: 1 << 20 };
    FlowOptions { integrator, record_trajectory: false }
}

/// `x' = −ζx + y`, `y' = −x − ζy`: from `(1, 0)`, `x = e^{−ζt}(cos t, −sin t)`.
struct DampedRotation;

impl VectorField for DampedRotation {
    fn dimension(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], zeta: f64, out: &mut [f64]) {
        out[0] = -zeta * x[0] + x[1];
        out[1] = -x[0] - zeta * x[1];
    }
    fn jacobian(&self, _x: &[f64], zeta: f64, out: &mut DMatrix<f64>) {
        out.copy_from_slice(&[-zeta, -1.0, 1.0, -zeta]);
    }
    fn parameter_derivative(&self, x: &[f64], _zeta: f64, out: &mut [f64]) {
        out[0] = -x[0];
        out[1] = -x[1];
    }
}

#[test]
fn fixed_step_dormand_prince_is_fifth_order_on_a_known_solution() {
    // On a linear field the local error is (R(hλ) − e^{hλ}) x with R the method's stability
    // polynomial, R − e^z = (1/600 − 1/720) z⁶ + …: global order exactly 5.
    let (zeta, t_end): (f64, f64) = (0.1, 10.0);
    let exact = [(-zeta * t_end).exp() * t_end.cos(), -(-zeta * t_end).exp() * t_end.sin()];
    let error = |steps: usize| {
        let end = flow(&DampedRotation, &[1.0, 0.0], zeta, t_end, &fixed_steps(t_end / steps as f64)).unwrap();
        assert_eq!(end.statistics.steps, steps);
        ((end.state[0] - exact[0]).powi(2) + (end.state[1] - exact[1]).powi(2)).sqrt()
    };
    let errors: Vec<f64> = [25, 50, 100, 200].into_iter().map(error).collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 5.0).abs() < 0.15, "observed order {order:.3} from errors {errors:?}");
    }
    // On the nonlinear twisted field the observed order is 5 to 6 at these steps (the h⁶ term
    // is still visible): at least fifth order.
    let (p, r0) = (1.0, 0.3);
    let exact = twisted_solution(r0, p, 4.0);
    let error = |steps: usize| {
        let end = flow(&TwistedHopf, &[r0, 0.0], p, 4.0, &fixed_steps(4.0 / steps as f64)).unwrap();
        ((end.state[0] - exact[0]).powi(2) + (end.state[1] - exact[1]).powi(2)).sqrt()
    };
    let order = (error(100) / error(200)).log2();
    assert!((4.8..6.2).contains(&order), "nonlinear observed order {order:.3}");
}

#[test]
fn adaptive_error_is_proportional_to_the_tolerance() {
    let (p, r0, t_end) = (1.0, 0.3, 4.0);
    let exact = supercritical_solution(r0, p, t_end);
    let error = |rtol: f64| {
        let integrator = Dopri5Options { rtol, atol: rtol * 1e-3, ..Dopri5Options::default() };
        let end =
            flow(&SUPERCRITICAL, &[r0, 0.0], p, t_end, &FlowOptions { integrator, record_trajectory: false }).unwrap();
        ((end.state[0] - exact[0]).powi(2) + (end.state[1] - exact[1]).powi(2)).sqrt()
    };
    let tolerances = [1e-6, 1e-8, 1e-10];
    let errors: Vec<f64> = tolerances.iter().map(|&t| error(t)).collect();
    for (e, t) in errors.iter().zip(tolerances) {
        // Within a decade of the tolerance: global error ~ tolerance for this non-stiff problem.
        assert!(*e < 10.0 * t && *e > t / 1000.0, "error {e:e} at rtol {t:e}");
    }
    // Log-log slope between the extremes ≈ 1 (proportionality), 0.8–1.2.
    let slope = (errors[0] / errors[2]).log10() / 4.0;
    assert!((0.8..1.2).contains(&slope), "slope {slope:.3}, errors {errors:?}");
}

#[test]
fn supercritical_hopf_cycle_has_radius_root_p_period_two_pi_and_multiplier_exp_minus_four_pi_p() {
    for p in [0.05_f64, 0.3, 1.0] {
        // A deliberately poor guess: 30 % off in radius, off the x-axis, 5 % off in period.
        let guess = [1.3 * p.sqrt() * 0.8, 1.3 * p.sqrt() * 0.6];
        let orbit =
            find_periodic_orbit(&SUPERCRITICAL, &guess, 2.0 * PI * 1.05, p, &ShootingOptions::default()).unwrap();
        let radius = orbit.initial_state.norm();
        assert!((radius - p.sqrt()).abs() < 1e-9, "p = {p}: radius {radius} vs √p {}", p.sqrt());
        assert!((orbit.period - 2.0 * PI).abs() < 1e-9, "p = {p}: period {}", orbit.period);
        // (e) periodicity and the trivial multiplier, stated tolerances.
        assert!(orbit.periodicity_residual < 1e-9, "residual {:e}", orbit.periodicity_residual);
        assert!(orbit.multipliers.trivial_defect() < 1e-8, "|μ − 1| = {:e}", orbit.multipliers.trivial_defect());
        assert!(orbit.multipliers.flow_invariance_defect < 1e-8);
        let mu = orbit.multipliers.nontrivial[0];
        let expected = (-4.0 * PI * p).exp();
        assert!((mu.re - expected).abs() < 1e-8 * expected.max(1e-3) && mu.im.abs() < 1e-9, "p = {p}: μ = {mu}");
        assert!(orbit.multipliers.is_stable());
        // Newton converges quadratically: a handful of iterations.
        assert!(orbit.iterations <= 8, "{} iterations", orbit.iterations);
    }
}

#[test]
fn subcritical_branches_and_their_stability() {
    let p: f64 = -0.2;
    let disc = (1.0 + 4.0 * p).sqrt();
    for (r2, stable) in [((1.0 + disc) / 2.0, true), ((1.0 - disc) / 2.0, false)] {
        let r = f64::sqrt(r2);
        let orbit =
            find_periodic_orbit(&SUBCRITICAL, &[1.05 * r, 0.0], 2.0 * PI, p, &ShootingOptions::default()).unwrap();
        assert!((orbit.initial_state.norm() - r).abs() < 1e-9, "radius {} vs {r}", orbit.initial_state.norm());
        // d(r g)/dr = 2r²(1 − 2r²) on the cycle.
        let expected = (2.0 * PI * 2.0 * r2 * (1.0 - 2.0 * r2)).exp();
        let mu = orbit.multipliers.nontrivial[0];
        assert!((mu.re - expected).abs() < 1e-8 * expected, "r² = {r2}: μ = {mu}, expected {expected}");
        assert_eq!(orbit.multipliers.is_stable(), stable, "r² = {r2}");
    }
}

#[test]
fn multipliers_near_one_are_resolved_by_deflation() {
    // Just beside the fold (p = −1/4 + 1e-6) the nontrivial multiplier is 1 − O(1e-2). The orbit
    // itself is ill-conditioned there (Newton's matrix ~ 1/(1 − μ)), so the stated tolerance is
    // 1e-7; the deflated multiplier is not perturbed by the trivial one next to it.
    let p: f64 = -0.25 + 1e-6;
    let r2 = (1.0 + (1.0 + 4.0 * p).sqrt()) / 2.0;
    let orbit = find_periodic_orbit(&SUBCRITICAL, &[r2.sqrt(), 0.0], 2.0 * PI, p, &ShootingOptions::default()).unwrap();
    let expected = (2.0 * PI * 2.0 * r2 * (1.0 - 2.0 * r2)).exp();
    let mu = orbit.multipliers.nontrivial[0];
    assert!((1.0 - expected) > 1e-3 && (1.0 - expected) < 2e-2, "closed form {expected}");
    assert!((mu.re - expected).abs() < 1e-7, "μ = {mu}, expected {expected}");
    assert!(orbit.multipliers.trivial_defect() < 1e-6, "{:e}", orbit.multipliers.trivial_defect());
}

#[test]
fn event_location_gives_the_piecewise_linear_period_and_exact_sensitivities() {
    let spring = OneSidedSpring { clearance: 0.4 };
    let (b, k) = (1.0, 3.0);
    let (t1, right, period) = spring.closed_form(b, k);
    let x0 = [-b, 0.0];
    let end = flow(&spring, &x0, k, period, &FlowOptions::default()).unwrap();
    // Two crossings of x = δ, at the closed-form times, to 1e-9.
    assert_eq!(end.events.len(), 2, "{:?}", end.events);
    assert!((end.events[0].time - t1).abs() < 1e-9, "entry {} vs {t1}", end.events[0].time);
    assert!((end.events[1].time - (t1 + right)).abs() < 1e-9, "exit {} vs {}", end.events[1].time, t1 + right);
    // After the closed-form period the state is back, to 1e-9.
    assert!((end.state[0] - x0[0]).abs() < 1e-9 && (end.state[1] - x0[1]).abs() < 1e-9, "{}", end.state);

    // Φ and ξ against central differences of the flow (in this test only), across both switches.
    let h = 1e-5;
    let state = |x: [f64; 2], k: f64| flow(&spring, &x, k, period, &FlowOptions::default()).unwrap().state;
    for j in 0..2 {
        let (mut plus, mut minus) = (x0, x0);
        plus[j] += h;
        minus[j] -= h;
        let column = (state(plus, k) - state(minus, k)) / (2.0 * h);
        for i in 0..2 {
            let exact = end.state_transition[(i, j)];
            assert!((column[i] - exact).abs() < 1e-7, "Φ[{i},{j}] = {exact} vs difference {}", column[i]);
        }
    }
    let dk = (state(x0, k + h) - state(x0, k - h)) / (2.0 * h);
    for i in 0..2 {
        assert!(
            (dk[i] - end.parameter_sensitivity[i]).abs() < 1e-7,
            "ξ[{i}] {} vs {}",
            end.parameter_sensitivity[i],
            dk[i]
        );
    }
    // Conservative (trace f_x = 0): det Φ = 1 (Liouville), an independent check.
    assert!((end.state_transition.determinant() - 1.0).abs() < 1e-9);
    // The period from the events of a longer run: successive entries are one period apart.
    let long = flow(&spring, &x0, k, 3.5 * period, &FlowOptions::default()).unwrap();
    let entries: Vec<f64> = long.events.iter().step_by(2).map(|e| e.time).collect();
    assert_eq!(entries.len(), 4);
    for pair in entries.windows(2) {
        assert!((pair[1] - pair[0] - period).abs() < 1e-9, "period from events {}", pair[1] - pair[0]);
    }
}

#[test]
fn shooting_result_is_independent_of_the_integrator_tolerance() {
    let orbit_at = |rtol: f64| {
        let mut options = ShootingOptions::default();
        options.flow.integrator.rtol = rtol;
        options.flow.integrator.atol = rtol * 1e-2;
        options.residual_tolerance = (rtol * 10.0).max(1e-9);
        find_periodic_orbit(&VanDerPol, &[2.0, 0.0], 6.5, 1.0, &options).unwrap()
    };
    let (loose, tight) = (orbit_at(1e-8), orbit_at(1e-12));
    // Stated digits: the period to 7 significant digits at rtol 1e-8 (it is 10 at 1e-12).
    assert!((loose.period - tight.period).abs() < 1e-7 * tight.period, "{} vs {}", loose.period, tight.period);
    assert!((loose.range.max[0] - tight.range.max[0]).abs() < 1e-7, "amplitude");
    // The literature value of van der Pol's period at μ = 1 is 6.6632868593 (e.g. Hairer, Nørsett &
    // Wanner, Solving ODEs I, fig. II.16.x and Strogatz's tables quote 6.6633).
    assert!((tight.period - 6.663_286_859_3).abs() < 1e-9, "period {}", tight.period);
    assert!(tight.multipliers.is_stable());
    // The amplitude of van der Pol's cycle at μ = 1 is 2.0086 (to the printed 5 digits).
    assert!((tight.range.max[0] - 2.0086).abs() < 5e-5, "amplitude {}", tight.range.max[0]);
}

#[test]
fn a_slow_ramp_is_followed_adiabatically_and_can_be_stopped() {
    // p(t) = 0.5 − 0.004 t over 100 time units: the envelope of x stays near √p(t).
    let ramp = |t: f64| 0.5 - 0.004 * t;
    let mut peaks = Vec::new();
    let result =
        simulate(&SUPERCRITICAL, &[0.5_f64.sqrt(), 0.0], (0.0, 100.0), ramp, &Dopri5Options::default(), |step| {
            if let Some(e) = step.extremum(0).filter(|e| e.maximum) {
                peaks.push((e.time, e.value));
            }
            ControlFlow::Continue(())
        })
        .unwrap();
    assert!(!result.stopped_early && result.time == 100.0);
    assert!(peaks.len() >= 15, "{} peaks", peaks.len());
    for (t, value) in peaks.iter().filter(|(t, _)| ramp(*t) >= 0.25) {
        // Slow ramp: u = r² obeys u' = 2u(p − u); quasi-statically u = p + δ with
        // p' = −2pδ, so r ≈ √(p + a/(2p)) for p' = −a (first order in a/p²).
        let p = ramp(*t);
        let expected = (p + 0.004 / (2.0 * p)).sqrt();
        // Stated tolerance 1e-3 relative while a/p² ≤ 0.064 (the neglected terms are O((a/p²)²)).
        assert!((value - expected).abs() < 1e-3 * expected, "t = {t}: peak {value} vs {expected}");
    }
    // The observer may stop the run: at the first peak below 0.6.
    let stopped =
        simulate(&SUPERCRITICAL, &[0.5_f64.sqrt(), 0.0], (0.0, 100.0), ramp, &Dopri5Options::default(), |step| {
            match step.extremum(0) {
                Some(e) if e.maximum && e.value < 0.6 => ControlFlow::Break(()),
                _ => ControlFlow::Continue(()),
            }
        })
        .unwrap();
    assert!(stopped.stopped_early && stopped.time < 100.0);
    // 0.6 = √p at p = 0.36, i.e. t ≈ 35.
    assert!((stopped.time - 35.0).abs() < 3.0, "stopped at {}", stopped.time);
}

#[test]
fn simulate_locates_events_like_flow() {
    let spring = OneSidedSpring { clearance: 0.4 };
    let (b, k) = (1.0, 3.0);
    let (t1, right, period) = spring.closed_form(b, k);
    let options = Dopri5Options { rtol: 1e-10, atol: 1e-12, ..Dopri5Options::default() };
    let result = simulate(&spring, &[-b, 0.0], (0.0, period), |_| k, &options, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(result.events.len(), 2);
    assert!((result.events[0].time - t1).abs() < 1e-9);
    assert!((result.events[1].time - t1 - right).abs() < 1e-9);
}

#[test]
fn bad_requests_are_typed_errors() {
    let options = ShootingOptions::default();
    assert!(matches!(
        flow(&SUPERCRITICAL, &[1.0], 0.1, 1.0, &FlowOptions::default()),
        Err(NumericError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        flow(&SUPERCRITICAL, &[1.0, f64::NAN], 0.1, 1.0, &FlowOptions::default()),
        Err(NumericError::NonFinite { .. })
    ));
    assert!(matches!(
        flow(&SUPERCRITICAL, &[1.0, 0.0], 0.1, 0.0, &FlowOptions::default()),
        Err(NumericError::InvalidInterval { .. })
    ));
    assert!(matches!(
        find_periodic_orbit(&SUPERCRITICAL, &[0.0, 0.0], 6.0, 0.1, &options),
        Err(NumericError::DegenerateOrbit { .. })
    ));
    // Below the Hopf point there is no cycle: Newton must fail with a typed error, not loop.
    let result = find_periodic_orbit(&SUPERCRITICAL, &[0.5, 0.0], 6.0, -0.5, &options);
    assert!(
        matches!(
            result,
            Err(NumericError::NewtonDidNotConverge { .. }
                | NumericError::SingularJacobian { .. }
                | NumericError::DegenerateOrbit { .. })
        ),
        "{result:?}"
    );
    assert!(matches!(
        floquet_multipliers(&DMatrix::identity(2, 2), &[0.0, 0.0]),
        Err(NumericError::DegenerateOrbit { .. })
    ));
    let bad = ShootingOptions { max_iterations: 0, ..ShootingOptions::default() };
    assert!(matches!(
        find_periodic_orbit(&SUPERCRITICAL, &[0.5, 0.0], 6.0, 0.1, &bad),
        Err(NumericError::InvalidArgument { .. })
    ));
}

#[test]
fn shooting_across_switching_surfaces_agrees_with_a_long_simulation() {
    // Two methods: the period read off the surface crossings of a long simulation that has
    // settled onto the stable cycle, and Newton shooting with event-located variational equations
    // (started from the simulation's end, as a user would: Newton is undamped and needs a guess
    // near the orbit).
    let field = fields::StoppedVanDerPol { clearance: 1.0, stiffness: 4.0 };
    let options = Dopri5Options { rtol: 1e-11, atol: 1e-13, ..Dopri5Options::default() };
    let run = simulate(&field, &[0.5, 0.0], (0.0, 300.0), |_| 1.0, &options, |_| ControlFlow::Continue(())).unwrap();
    let entries: Vec<f64> = run.events.iter().map(|e| e.time).collect();
    let n = entries.len();
    assert!(n > 50, "{n} crossings");
    // Entries and exits alternate: one period is two crossings.
    let simulated = entries[n - 1] - entries[n - 3];

    let orbit =
        find_periodic_orbit(&field, run.state.as_slice(), simulated * 1.02, 1.0, &ShootingOptions::default()).unwrap();
    assert!(orbit.periodicity_residual < 1e-9);
    assert!((simulated - orbit.period).abs() < 1e-8, "simulated {simulated} vs shooting {}", orbit.period);
    // The trivial multiplier stays at 1 across the kinks only if Φ is right there.
    assert!(orbit.multipliers.trivial_defect() < 1e-7, "|μ − 1| = {:e}", orbit.multipliers.trivial_defect());
    assert!(orbit.multipliers.is_stable());
    assert!(orbit.range.max[0] > 1.0, "the cycle must reach the surface");
    // A guess near the equilibrium's side of the phase plane makes Newton converge to the
    // equilibrium, which is refused, not returned as an orbit.
    assert!(matches!(
        find_periodic_orbit(&field, &[1.5, 0.0], 6.0, 1.0, &ShootingOptions::default()),
        Err(NumericError::DegenerateOrbit { .. })
    ));
}
