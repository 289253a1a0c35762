//! Nonlinear wheel–rail geometry from a profile pair: the rolling radius difference `Δr(y)`, the
//! lateral gravitational force per axle load `F_g(y)/W` (from the contact angles) and the roll
//! angle `φ(y)`, as functions of the wheelset's lateral displacement `y`.
//!
//! The contact points come from the `profile` crate (`profile::geometry::sweep`, the computation
//! of `cargo xtask contact-geometry` and of a vehicle file's `wheel_profile_file` /
//! `rail_profile_file`), in the vehicle's `contact_mode`, tabulated every `step` mm over `±range`
//! mm. Between the table points each function is **Steffen's monotone piecewise cubic**
//! (M. Steffen, *A simple method for monotonic interpolation in one dimension*, Astron.
//! Astrophys. 239, 443–450, 1990): a cubic Hermite interpolant whose node slopes are limited so
//! that it is monotone wherever the data are, has extrema only at table points and so never
//! overshoots. It is C¹: value and first derivative are continuous (the vector field's exact
//! Jacobian uses the first derivative, which is continuous), the second derivative jumps at the
//! table points. A plain C² spline was not used because a contact-point jump (S1002 on 60E1 jumps
//! about 10 mm towards the gauge corner as soon as the wheelset leaves the centre) makes `Δr`
//! jump by a fraction of a millimetre between two table points, and a spline rings around such a
//! step; Steffen's interpolant turns the jump into one steep monotone ramp over that table step
//! and stays flat on either side. The ramp's width is the table step, so what a cycle crossing a
//! jump sees depends on the step (at first order); the step is a file key for that reason.
//!
//! Outside the table the functions are never extrapolated: the caller asks [`ProfileGeometry::at`]
//! and gets `None`; the vehicle model holds the end values there and requires the flange model to
//! take over before the table ends (see [`crate::model`]).
//!
//! The model's equations (in [`crate::model`]), with `s = ±1` the side (`+1` the right wheel, which
//! `y > 0` moves towards, raildyn's wheel A) and `y_w` the axle's lateral displacement:
//! longitudinal creepage `γ = −s l ψ̇/V − s Δr(y_w)/(2 r₀)` (the wheelset's spin adjusts so that the
//! mean radius change cancels, as the linear model's `r = r₀ ± λ y` does), lateral gravitational
//! force `W F_g(y_w)/W` with `F_g/W = −tan((δ_R − δ_L)/2)` (equal normal forces, no friction, as
//! `profile::geometry` derives it). Their first-order Taylor expansion at `y = 0` is the linear
//! model with `λ = ½ Δr′(0)` and gravitational stiffness `k_g = −W (F_g/W)′(0)` = `W ε/l`.

use std::path::Path;

use profile::contact::Profile;
use profile::geometry::{self, Mode, Track};
use raildyn::units::Dimension;
use raildyn::{ConicitySource, Vehicle};

/// Default half-width of the table (mm): the range of `cargo xtask contact-geometry`.
pub const DEFAULT_RANGE_MM: f64 = geometry::DEFAULT_RANGE_MM;
/// Default table step (mm).
pub const DEFAULT_STEP_MM: f64 = 0.05;
/// The finest table step accepted (mm).
pub const MIN_STEP_MM: f64 = 0.005;
/// The coarsest table step accepted (mm).
pub const MAX_STEP_MM: f64 = 0.5;

/// Steffen's monotone piecewise-cubic Hermite interpolant of a table `(xᵢ, yᵢ)`.
#[derive(Clone, Debug, PartialEq)]
pub struct MonotoneCubic {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The node slopes.
    slope: Vec<f64>,
}

impl MonotoneCubic {
    /// The interpolant of `x` (strictly increasing, at least two points) and `y`, all finite.
    ///
    /// # Errors
    /// Fewer than two points, lengths that differ, a non-finite value or an `x` that does not
    /// increase, in words.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<MonotoneCubic, String> {
        if x.len() < 2 || x.len() != y.len() {
            return Err(format!("a table needs at least two points of (x, y), found {} x and {} y", x.len(), y.len()));
        }
        if let Some(k) = x.iter().chain(&y).position(|v| !v.is_finite()) {
            return Err(format!("the table has a non-finite value (entry {k})"));
        }
        if let Some(k) = x.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!("the table's x does not increase at point {} ({} after {})", k + 2, x[k + 1], x[k]));
        }
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let s: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let mut slope = vec![0.0; n];
        if n == 2 {
            slope = vec![s[0], s[0]];
        } else {
            for i in 1..n - 1 {
                // Steffen's eq. (11): the parabola's slope, limited by both secants.
                let p = (s[i - 1] * h[i] + s[i] * h[i - 1]) / (h[i - 1] + h[i]);
                slope[i] = (s[i - 1].signum() + s[i].signum())
                    * s[i - 1].abs().min(s[i].abs()).min(0.5 * p.abs())
                    * if s[i - 1] == 0.0 || s[i] == 0.0 { 0.0 } else { 1.0 };
            }
            // The ends (Steffen's eqs. 26, 27): the end parabola's slope, limited to twice the secant.
            let end = |s0: f64, s1: f64, h0: f64, h1: f64| {
                let p = s0 * (1.0 + h0 / (h0 + h1)) - s1 * h0 / (h0 + h1);
                if p * s0 <= 0.0 {
                    0.0
                } else if p.abs() > 2.0 * s0.abs() {
                    2.0 * s0
                } else {
                    p
                }
            };
            slope[0] = end(s[0], s[1], h[0], h[1]);
            slope[n - 1] = end(s[n - 2], s[n - 3], h[n - 2], h[n - 3]);
        }
        Ok(MonotoneCubic { x, y, slope })
    }

    /// `[x₀, x_last]`.
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The cubic of the interval holding `t` (the right one at a node, the left one at the last
    /// node): `(xᵢ, yᵢ, dᵢ, b, a)` with `y = yᵢ + dᵢ τ + b τ² + a τ³`, `τ = t − xᵢ`.
    fn piece(&self, t: f64, right: bool) -> (f64, f64, f64, f64, f64) {
        let n = self.x.len();
        let k = if right { self.x.partition_point(|&v| v <= t) } else { self.x.partition_point(|&v| v < t) };
        let i = k.clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let s = (self.y[i + 1] - self.y[i]) / h;
        let (d0, d1) = (self.slope[i], self.slope[i + 1]);
        (self.x[i], self.y[i], d0, (3.0 * s - 2.0 * d0 - d1) / h, (d0 + d1 - 2.0 * s) / (h * h))
    }

    /// Value and first derivative at `t`, or `None` outside the table.
    pub fn at(&self, t: f64) -> Option<(f64, f64)> {
        let (lo, hi) = self.range();
        if !(lo..=hi).contains(&t) {
            return None;
        }
        let (x0, y0, d, b, a) = self.piece(t, true);
        let tau = t - x0;
        Some((y0 + tau * (d + tau * (b + tau * a)), d + tau * (2.0 * b + 3.0 * tau * a)))
    }

    /// The second derivative at `t` from the right (`right`) or from the left, inside the table.
    pub fn second_derivative(&self, t: f64, right: bool) -> Option<f64> {
        let (lo, hi) = self.range();
        if !(lo..=hi).contains(&t) {
            return None;
        }
        let (x0, _, _, b, a) = self.piece(t, right);
        Some(2.0 * b + 6.0 * a * (t - x0))
    }

    /// The table.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.x.iter().copied().zip(self.y.iter().copied())
    }
}

/// How the wheel–rail geometry enters the nonlinear model (`[nonlinear] wheel_rail_geometry`).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum WheelRailGeometry {
    /// Constant conicity λ and gravitational stiffness, as in the paper and `analyze`.
    #[default]
    Linear,
    /// `Δr(y)`, `F_g(y)/W` and `φ(y)` from the vehicle's profile pair.
    Profiles(Box<ProfileGeometry>),
}

impl WheelRailGeometry {
    /// The key's accepted names.
    pub const NAMES: [&'static str; 2] = ["linear", "profiles"];

    /// `"linear"` or `"profiles"`.
    pub fn name(&self) -> &'static str {
        match self {
            WheelRailGeometry::Linear => "linear",
            WheelRailGeometry::Profiles(_) => "profiles",
        }
    }
}

/// The tabulated functions of one profile pair, lengths in the vehicle file's unit.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileGeometry {
    /// `Δr(y) = r_R − r_L`.
    delta_r: MonotoneCubic,
    /// `F_g(y)/W = −tan((δ_R − δ_L)/2)`.
    gravity: MonotoneCubic,
    /// `φ(y)`, the roll angle (rad, right wheel up; 0 without roll).
    roll: MonotoneCubic,
    /// The table's half-width (file length unit).
    pub range: f64,
    /// The table's half-width (mm).
    pub range_mm: f64,
    /// The table step (mm).
    pub step_mm: f64,
    /// `roll` or `no_roll`.
    pub contact_mode: &'static str,
    /// The pair, in words (`wheel.csv on rail.csv`).
    pub pair: String,
    /// The length unit's size in mm.
    pub mm_per_unit: f64,
}

/// The geometry at one displacement: `(Δr, dΔr/dy, F_g/W, d(F_g/W)/dy)`, lengths in file units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometryAt {
    /// `Δr`.
    pub delta_r: f64,
    /// `dΔr/dy`.
    pub delta_r_slope: f64,
    /// `F_g/W`.
    pub gravity: f64,
    /// `d(F_g/W)/dy`.
    pub gravity_slope: f64,
}

impl ProfileGeometry {
    /// The profile pair of `vehicle` (its `wheel_profile_file`, `rail_profile_file`, track and
    /// `contact_mode`), tabulated over `±range_mm` every `step_mm`.
    ///
    /// # Errors
    /// A vehicle without a profile pair, an unreadable profile, a range or step out of bounds, or a
    /// displacement within the range at which the profiles lose contact, in words.
    pub fn from_vehicle(vehicle: &Vehicle, range_mm: f64, step_mm: f64) -> Result<ProfileGeometry, String> {
        let ConicitySource::Profiles(pair) = &vehicle.wheel_rail_sources().conicity else {
            return Err("the vehicle has no profile pair: give wheel_profile_file and rail_profile_file (with the \
                        track keys) in its wheel–rail data, or use wheel_rail_geometry = \"linear\""
                .into());
        };
        if !(MIN_STEP_MM..=MAX_STEP_MM).contains(&step_mm) {
            return Err(format!("a table step of {step_mm} mm is outside {MIN_STEP_MM}–{MAX_STEP_MM} mm"));
        }
        if !(range_mm.is_finite() && range_mm >= 10.0 * step_mm) {
            return Err(format!("a table range of ±{range_mm} mm is not at least ten steps of {step_mm} mm"));
        }
        let read = |path: &str| Profile::from_file(Path::new(path)).map_err(|e| e.to_string());
        let (wheel, rail) = (read(&pair.wheel_path)?, read(&pair.rail_path)?);
        let track = Track {
            gauge_mm: pair.track_gauge_mm,
            rail_inclination: pair.rail_inclination_rad,
            back_to_back_mm: pair.back_to_back_mm,
            rolling_radius_mm: pair.rolling_radius_mm,
            gauge_depth_mm: geometry::GAUGE_DEPTH_MM,
        };
        let placed = geometry::place(&wheel, &rail, track).map_err(|e| e.to_string())?;
        let mode = Mode::from_name(pair.contact_mode).unwrap_or(Mode::Roll);
        let names = format!("{} on {}", pair.wheel_path, pair.rail_path);
        let samples = geometry::sweep(&placed, range_mm, step_mm, mode).map_err(|e| format!("{names}: {e}"))?;
        let mm_per_unit = 1000.0 * vehicle.units().si_factor(Dimension::Length);
        let y: Vec<f64> = samples.iter().map(|s| s.shift_mm / mm_per_unit).collect();
        let table = |values: Vec<f64>| MonotoneCubic::new(y.clone(), values).map_err(|e| format!("{names}: {e}"));
        Ok(ProfileGeometry {
            delta_r: table(samples.iter().map(|s| s.delta_r_mm() / mm_per_unit).collect())?,
            gravity: table(samples.iter().map(|s| s.gravitational_force_per_load()).collect())?,
            roll: table(samples.iter().map(|s| s.roll).collect())?,
            range: y[y.len() - 1].min(-y[0]),
            range_mm,
            step_mm,
            contact_mode: mode.name(),
            pair: names,
            mm_per_unit,
        })
    }

    /// The geometry at displacement `y` (file units), or `None` outside the table.
    pub fn at(&self, y: f64) -> Option<GeometryAt> {
        let (delta_r, delta_r_slope) = self.delta_r.at(y)?;
        let (gravity, gravity_slope) = self.gravity.at(y)?;
        Some(GeometryAt { delta_r, delta_r_slope, gravity, gravity_slope })
    }

    /// The geometry at `y` held at the table's end value beyond it (slopes zero there): what the
    /// model uses, with the flange model taking over before the end.
    pub fn held(&self, y: f64) -> GeometryAt {
        let (lo, hi) = self.delta_r.range();
        match self.at(y) {
            Some(g) => g,
            None => {
                let end = if y > hi { hi } else { lo };
                let g = self.at(end).expect("the end is in the table");
                GeometryAt { delta_r_slope: 0.0, gravity_slope: 0.0, ..g }
            }
        }
    }

    /// `(½ Δr″, ½ (F_g/W)″)` at `y = 0` from the side of `sign(y)`: the coefficients of the
    /// interpolant's second-order term at the centre (its cubic pieces there are smooth).
    pub fn second_order_at_centre(&self, positive: bool) -> (f64, f64) {
        let d = self.delta_r.second_derivative(0.0, positive).unwrap_or(0.0);
        let g = self.gravity.second_derivative(0.0, positive).unwrap_or(0.0);
        (0.5 * d, 0.5 * g)
    }

    /// The roll angle `φ(y)` (rad), or `None` outside the table.
    pub fn roll(&self, y: f64) -> Option<f64> {
        self.roll.at(y).map(|(phi, _)| phi)
    }

    /// The contact-angle difference `δ_R − δ_L = −2 atan(F_g/W)` at `y`, or `None` outside the table.
    pub fn contact_angle_difference(&self, y: f64) -> Option<f64> {
        self.gravity.at(y).map(|(g, _)| -2.0 * g.atan())
    }

    /// The `Δr` table `(y, Δr)`, file units.
    pub fn delta_r_table(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.delta_r.points()
    }

    /// The `F_g/W` table `(y, F_g/W)`.
    pub fn gravity_table(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.gravity.points()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steffen_interpolant_reproduces_a_line_and_never_overshoots_a_step() {
        let x: Vec<f64> = (0..11).map(|k| k as f64 * 0.1).collect();
        let line = MonotoneCubic::new(x.clone(), x.iter().map(|v| 3.0 * v - 1.0).collect()).unwrap();
        for t in [0.0, 0.05, 0.33, 0.999, 1.0] {
            let (v, d) = line.at(t).unwrap();
            assert!((v - (3.0 * t - 1.0)).abs() < 1e-14 && (d - 3.0).abs() < 1e-12, "{t}: {v} {d}");
        }
        // A jump of 1 between x = 0.5 and 0.6: monotone, within [0, 1], flat away from the ramp.
        let step =
            MonotoneCubic::new(x.clone(), x.iter().map(|&v| if v > 0.55 { 1.0 } else { 0.0 }).collect()).unwrap();
        let mut previous = -1.0;
        for k in 0..=1000 {
            let t = k as f64 * 1e-3;
            let (v, d) = step.at(t).unwrap();
            assert!((0.0..=1.0).contains(&v) && v >= previous && d >= 0.0, "{t}: {v} {d}");
            if !(0.5..=0.6).contains(&t) {
                assert!(v == 0.0 || v == 1.0, "{t}: {v}");
            }
            previous = v;
        }
        assert!(step.at(1.0 + 1e-12).is_none() && step.at(-1e-12).is_none());
    }

    #[test]
    fn derivative_is_continuous_and_matches_differences() {
        let x: Vec<f64> = (0..41).map(|k| -2.0 + k as f64 * 0.1).collect();
        let f = MonotoneCubic::new(x.clone(), x.iter().map(|v| v.sin() + 0.3 * v * v * v).collect()).unwrap();
        for t in [-1.73, -0.5, 0.0, 0.04, 1.2, 1.95] {
            let h = 1e-6;
            let fd = (f.at(t + h).unwrap().0 - f.at(t - h).unwrap().0) / (2.0 * h);
            assert!((fd - f.at(t).unwrap().1).abs() < 1e-6, "{t}");
        }
        // C¹ at a node: the two pieces' slopes agree there.
        for node in [-1.0, 0.0, 0.7] {
            let (left, right) = (f.at(node - 1e-12).unwrap().1, f.at(node + 1e-12).unwrap().1);
            assert!((left - right).abs() < 1e-9, "{node}");
        }
    }
}
