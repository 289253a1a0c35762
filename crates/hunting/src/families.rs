//! Families of hunting cycles: which linear mode a cycle (or a branch of them) belongs to.
//!
//! * Every Hopf point of the equilibrium in a speed range, not only the first: each oscillatory
//!   mode of the linear system whose real part crosses zero upwards (numeric's
//!   [`modal_sweep`](numeric::modal_sweep), branches matched from speed to speed, on a grid of
//!   [`SWEEP_SAMPLES`] speeds; each crossing refined by bisection on the real part of the
//!   eigenvalue nearest the matched branch). A vehicle with two bogies has two hunting modes of
//!   nearly equal frequency, and each is a Hopf point of its own family of cycles.
//! * Each mode is described as `analyze` describes its critical mode: the share of every body in
//!   it by [`numeric::body_shares`] (the same function), and its frequency; and by the phase of
//!   every body's first coordinate relative to the dominant body's (the coach's two hunting modes
//!   have nearly equal shares and frequencies, and differ in the bogies' relative phase).
//! * A cycle's family: the mode its shape is closest to. The shape of a cycle is the fundamental
//!   harmonic `ĉ = (2/T) ∫₀ᵀ q(t) e^{−iωt} dt` of its displacements (Gauss–Legendre, 5 points
//!   per integration step); it is compared with each mode's displacements `φ` by the modal
//!   assurance criterion `MAC = |ĉᴴφ|² / (|ĉ|² |φ|²)` (1 for proportional shapes, whatever the
//!   phase). The family is the mode of the largest MAC when that is at least
//!   [`FAMILY_ASSURANCE`], else unknown. A branch is labelled by its cycle of least amplitude
//!   (nearest a Hopf point, where a cycle is the mode's shape to first order): the family it
//!   joins.
//!
//! Assumes the modes of the range's Hopf points are distinct in shape (a MAC well below
//! [`FAMILY_ASSURANCE`] between them; the report gives the MAC of every label).

use std::ops::ControlFlow;

use numeric::{Complex64, Dopri5Options, SpeedDependentSystem, VectorField, simulate};

use crate::model::NonlinearVehicle;

/// Speeds of the grid on which mode crossings are bracketed.
pub const SWEEP_SAMPLES: usize = 400;

/// The least MAC at which a cycle is said to belong to a mode's family.
pub const FAMILY_ASSURANCE: f64 = 0.9;

/// A Hopf point of the equilibrium: a mode that becomes unstable at `speed`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearHopf {
    /// The speed where its real part crosses zero.
    pub speed: f64,
    /// Its eigenvalue there (`Re ≈ 0`, `Im = ω > 0`).
    pub eigenvalue: Complex64,
    /// The share of every body in the mode (`numeric::body_shares`, as `analyze`).
    pub shares: Vec<(String, f64)>,
    /// The body with the largest share.
    pub dominant_body: String,
    /// The phase (degrees, in (−180, 180]) of every body's first coordinate relative to the
    /// dominant body's first coordinate: what tells apart two modes in which the same bodies
    /// share alike (two bogies hunting in phase or in antiphase).
    pub phases: Vec<(String, f64)>,
    /// The displacement part of its eigenvector (for the MAC).
    pub shape: Vec<Complex64>,
}

impl LinearHopf {
    /// The frequency in Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.eigenvalue.im / std::f64::consts::TAU
    }

    /// A short name: the frequency and the dominant body.
    pub fn name(&self) -> String {
        format!(
            "{} Hz mode of {} (Hopf point at {})",
            sigfig::sig(self.frequency_hz(), 5),
            self.dominant_body,
            sigfig::sig(self.speed, 7)
        )
    }
}

/// The family a cycle or branch belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// The index into the study's Hopf points, or `None`: unknown.
    pub mode: Option<usize>,
    /// The largest MAC found (against `mode`'s shape when it is known); `None` when there is no
    /// Hopf point in the speed range to compare with.
    pub assurance: Option<f64>,
    /// Which cycle the label was read from, in words.
    pub from: String,
}

/// Every upward crossing of a mode's real part in `(low, high)`, by increasing speed.
///
/// # Errors
/// When the linear system's eigenvalues or a mode shape cannot be computed.
pub fn linear_hopf_points(vehicle: &NonlinearVehicle, (low, high): (f64, f64)) -> Result<Vec<LinearHopf>, String> {
    let system = vehicle.linear_system();
    let speeds: Vec<f64> =
        (0..SWEEP_SAMPLES).map(|k| low + (high - low) * k as f64 / (SWEEP_SAMPLES - 1) as f64).collect();
    let sweep = numeric::modal_sweep(system, &speeds).map_err(|e| format!("modal sweep: {e}"))?;
    let mut out = Vec::new();
    for branch in &sweep.branches {
        for w in branch.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if !(a.eigenvalue.im > 0.0 && a.eigenvalue.re < 0.0 && b.eigenvalue.re >= 0.0) {
                continue;
            }
            // The eigenvalue of A(V) nearest the branch, interpolated between the bracket's ends.
            let nearest = |v: f64| -> Result<Complex64, numeric::NumericError> {
                let guess = a.eigenvalue + (b.eigenvalue - a.eigenvalue) * ((v - a.speed) / (b.speed - a.speed));
                let values = numeric::eigenvalues(&system.state_matrix(v))?;
                Ok(values.into_iter().min_by(|x, y| (x - guess).norm().total_cmp(&(y - guess).norm())).expect("2n > 0"))
            };
            // Bisection (numeric's Brent is internal to it): 1e-13 of the speed in some 40 steps
            // of one eigenvalue problem each.
            let (mut below, mut above) = (a.speed, b.speed);
            while above - below > 1e-13 * above.abs() {
                let mid = 0.5 * (below + above);
                if nearest(mid).map_err(|e| format!("eigenvalues: {e}"))?.re < 0.0 {
                    below = mid;
                } else {
                    above = mid;
                }
            }
            let speed = 0.5 * (below + above);
            let eigenvalue = nearest(speed).map_err(|e| format!("eigenvalues: {e}"))?;
            let shares = numeric::body_shares(system, speed, eigenvalue).map_err(|e| format!("mode shape: {e}"))?;
            let dominant_body =
                shares.iter().max_by(|x, y| x.1.total_cmp(&y.1)).map(|x| x.0.clone()).unwrap_or_default();
            let phi = numeric::eigenvector(&system.state_matrix(speed), eigenvalue)
                .map_err(|e| format!("mode shape: {e}"))?;
            let shape: Vec<Complex64> = phi.iter().take(system.coordinate_count()).copied().collect();
            let first = |body: &str| (0..shape.len()).find(|&i| system.coordinate(i).1 == body).map(|i| shape[i]);
            let reference = first(&dominant_body).unwrap_or(Complex64::new(1.0, 0.0));
            let phases = shares
                .iter()
                .filter_map(|(body, _)| first(body).map(|z| (body.clone(), (z / reference).arg().to_degrees())))
                .collect();
            out.push(LinearHopf { speed, eigenvalue, shares, dominant_body, phases, shape });
        }
    }
    out.sort_by(|x, y| x.speed.total_cmp(&y.speed));
    Ok(out)
}

/// `MAC(a, b) = |aᴴb|² / (|a|² |b|²)`.
pub fn modal_assurance(a: &[Complex64], b: &[Complex64]) -> f64 {
    let dot: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let norm = |v: &[Complex64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>();
    dot.norm_sqr() / (norm(a) * norm(b))
}

/// The fundamental harmonic `(2/T) ∫₀ᵀ q(t) e^{−2πit/T} dt` of the displacements over the cycle
/// through `x0` of period `period` at `speed`.
///
/// # Errors
/// When the integration fails.
pub fn fundamental_harmonic(
    vehicle: &NonlinearVehicle,
    x0: &[f64],
    period: f64,
    speed: f64,
    integrator: &Dopri5Options,
) -> Result<Vec<Complex64>, String> {
    let n = vehicle.coordinate_count();
    let omega = std::f64::consts::TAU / period;
    let mut sum = vec![Complex64::new(0.0, 0.0); n];
    let mut x = vec![0.0; vehicle.dimension()];
    simulate(
        vehicle,
        x0,
        (0.0, period),
        |_| speed,
        integrator,
        |step| {
            let (t0, t1) = (step.start_time(), step.end_time());
            for (node, weight) in crate::cycles::GAUSS_NODES.iter().zip(crate::cycles::GAUSS_WEIGHTS) {
                let t = t0 + (t1 - t0) * node;
                step.state_at(t, &mut x);
                let phase = Complex64::from_polar(weight * (t1 - t0) * 2.0 / period, -omega * t);
                for (s, q) in sum.iter_mut().zip(&x[..n]) {
                    *s += phase * q;
                }
            }
            ControlFlow::Continue(())
        },
    )
    .map_err(|e| format!("integrating the cycle at V = {}: {e}", sigfig::sig(speed, 6)))?;
    Ok(sum)
}

/// The family of a cycle of fundamental harmonic `harmonic` among `modes` (see the module
/// documentation); `from` says which cycle it is.
pub fn family_of(modes: &[LinearHopf], harmonic: &[Complex64], from: String) -> Family {
    let best = modes
        .iter()
        .enumerate()
        .map(|(k, m)| (k, modal_assurance(harmonic, &m.shape)))
        .max_by(|x, y| x.1.total_cmp(&y.1));
    match best {
        Some((k, mac)) if mac >= FAMILY_ASSURANCE => Family { mode: Some(k), assurance: Some(mac), from },
        Some((_, mac)) => Family { mode: None, assurance: Some(mac), from },
        None => Family { mode: None, assurance: None, from },
    }
}
