//! The nonlinear vehicle: `M q̈ + C q̇ + K q = Σ_wheels Bᵀ F(γ) + Σ_wheelsets flange forces`, as a
//! [`numeric::VectorField`] in the state `x = (q, q̇)` with the speed `V` as its parameter.
//!
//! * `M`, `C`, `K`: the mass, suspension damping and suspension-plus-gravitational stiffness of
//!   raildyn's derived equations of motion evaluated with `f = f′ = 0` (so they hold everything
//!   but the creep forces, and do not depend on `V`).
//! * Creepages of every wheel from the kinematics of raildyn's assembly (the same assumptions as
//!   its linear derivation, evaluated here numerically, wheel by wheel): a wheel on side `s = ±1`
//!   (contact at lateral `c = s l`) of a wheelset at offset `a` on a body with lateral `y` and yaw
//!   `ψ` has `γ = −c ψ̇/V − s λ (y + aψ)/r₀` and `γ′ = (ẏ + aψ̇)/V − ψ`; its linear creep force
//!   `F_lin = (−f γ, −f′ γ′)` is scaled by the [`CreepLaw`] with `N = W/2`, and does virtual work
//!   through `Bᵀ F = (F_y, −c F_x + a F_y)` on `(y, ψ)`.
//! * Flange contact per wheelset (axle displacement `y_w = y + aψ`): `−k_f (y_w − δ)` for
//!   `y_w > δ`, `−k_f (y_w + δ)` for `y_w < −δ`, zero between; the switching surfaces are
//!   `y_w = ±δ`, across which the force is continuous and only its slope jumps.
//!
//! * Wheel–rail geometry ([`WheelRailGeometry`]): linear by default (constant `λ` above, and the
//!   gravitational stiffness inside `K`, as raildyn derives them); or, from a profile pair
//!   ([`crate::geometry`]), the longitudinal creepage `γ = −c ψ̇/V − s Δr(y_w)/(2 r₀)` and, per
//!   wheelset, the lateral gravitational force `W F_g(y_w)/W` (from the contact angles) in place
//!   of raildyn's `−k_g y_w`, which is then taken out of `K`. The linear system
//!   ([`NonlinearVehicle::linear_system`]) is then raildyn's with the two-arc radii set so that
//!   `λ = ½ Δr′(0)` and `k_g = −W (F_g/W)′(0)`: the first-order Taylor expansion of the field at
//!   the centre. Beyond the table the functions are held at their end values and the flange model
//!   must have taken over (a switching surface marks each end, `y_w = ±range`).
//!
//! Assumes everything raildyn's derivation assumes (small displacements and yaw, no spin creep,
//! no roll degree of freedom, constant speed along the track, the contact points at `±l` whatever
//! `y`, horizontal creep forces, equal normal loads) except the linearity of the creep law, the
//! absence of the flange and, with profiles, the linearity of the geometry.

use std::collections::BTreeMap;

use numeric::{DMatrix, SpeedDependentSystem, VectorField};
use raildyn::derivation::Derivation;
use raildyn::system::{SymbolicSystem, VehicleSystem};
use raildyn::{ModelError, Vehicle};

use crate::creep::CreepLaw;
use crate::geometry::{ProfileGeometry, WheelRailGeometry};

/// The nonlinear parts of a vehicle: creep law, friction and flange.
#[derive(Clone, Debug, PartialEq)]
pub struct Nonlinearity {
    /// The creep law.
    pub creep_law: CreepLaw,
    /// `μ`; ignored by the linear law (which the file reader then refuses to be given).
    pub friction_coefficient: f64,
    /// Flange contact `(clearance δ, stiffness k_f)`, if any.
    pub flange: Option<Flange>,
}

/// Flange contact of every wheelset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flange {
    /// `δ`, the lateral play before the flange touches (file length unit).
    pub clearance: f64,
    /// `k_f`, the lateral stiffness of the flange contact (force per length).
    pub stiffness: f64,
}

/// One wheel on the rails.
#[derive(Clone, Debug)]
struct Wheel {
    lateral: usize,
    yaw: usize,
    /// Longitudinal offset `a` of its wheelset on the body.
    offset: f64,
    /// `+1` for wheel A (contact at `+l`), `−1` for wheel B.
    side: f64,
}

/// One wheelset (for the flange).
#[derive(Clone, Debug)]
pub struct Axle {
    /// Index of the lateral coordinate of the body carrying it.
    pub lateral: usize,
    /// Index of that body's yaw coordinate.
    pub yaw: usize,
    /// Longitudinal offset `a` on the body.
    pub offset: f64,
    /// Its name: the body's description, with the wheelset's number on a rigid bogie.
    pub name: String,
}

/// A vehicle with nonlinear creep and flange contact, in the file's units.
#[derive(Clone, Debug)]
pub struct NonlinearVehicle {
    coordinates: Vec<(String, String)>,
    mass: DMatrix<f64>,
    mass_inverse: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    wheels: Vec<Wheel>,
    axles: Vec<Axle>,
    creep: [f64; 2],
    conicity: f64,
    rolling_radius: f64,
    contact_half_distance: f64,
    normal_load: f64,
    nonlinearity: Nonlinearity,
    geometry: WheelRailGeometry,
    /// `W`, the axle load (the gravitational force of a profile pair is `W F_g/W`).
    axle_load: f64,
    linear: VehicleSystem,
    /// The non-zero entries `(i, k, value)` of `M⁻¹`, `C` and `K` (the matrices are sparse: `M`
    /// is diagonal for these models), for evaluating the field quickly.
    sparse: [Vec<(usize, usize, f64)>; 3],
}

fn nonzero(m: &DMatrix<f64>) -> Vec<(usize, usize, f64)> {
    let mut out = Vec::new();
    for i in 0..m.nrows() {
        for k in 0..m.ncols() {
            if m[(i, k)] != 0.0 {
                out.push((i, k, m[(i, k)]));
            }
        }
    }
    out
}

fn bound(bindings: &BTreeMap<String, f64>, name: &str) -> Result<f64, ModelError> {
    bindings.get(name).copied().ok_or_else(|| ModelError::Form(format!("the vehicle has no value for {name}")))
}

impl NonlinearVehicle {
    /// Builds the nonlinear model of `vehicle` (deriving its kind's equations once).
    pub fn new(vehicle: &Vehicle, nonlinearity: Nonlinearity) -> Result<NonlinearVehicle, ModelError> {
        let symbolic = SymbolicSystem::derive(vehicle.kind())?;
        NonlinearVehicle::from_symbolic(&symbolic, vehicle, nonlinearity)
    }

    /// Builds the nonlinear model from an already derived symbolic system of the vehicle's kind.
    pub fn from_symbolic(
        symbolic: &SymbolicSystem,
        vehicle: &Vehicle,
        nonlinearity: Nonlinearity,
    ) -> Result<NonlinearVehicle, ModelError> {
        NonlinearVehicle::from_symbolic_with_geometry(symbolic, vehicle, nonlinearity, &WheelRailGeometry::Linear)
    }

    /// Builds the nonlinear model with the wheel–rail `geometry` (deriving its kind's equations once).
    pub fn with_geometry(
        vehicle: &Vehicle,
        nonlinearity: Nonlinearity,
        geometry: &WheelRailGeometry,
    ) -> Result<NonlinearVehicle, ModelError> {
        let symbolic = SymbolicSystem::derive(vehicle.kind())?;
        NonlinearVehicle::from_symbolic_with_geometry(&symbolic, vehicle, nonlinearity, geometry)
    }

    /// Builds the nonlinear model with the wheel–rail `geometry` from an already derived symbolic
    /// system of the vehicle's kind.
    pub fn from_symbolic_with_geometry(
        symbolic: &SymbolicSystem,
        vehicle: &Vehicle,
        nonlinearity: Nonlinearity,
        geometry: &WheelRailGeometry,
    ) -> Result<NonlinearVehicle, ModelError> {
        let bindings: BTreeMap<String, f64> = vehicle.symbols().into_iter().collect();
        let contact = raildyn::model::contact_geometry(&mut Derivation::default())?;
        let linear = match geometry {
            WheelRailGeometry::Linear => symbolic.evaluate_symbols(&bindings)?,
            WheelRailGeometry::Profiles(tables) => {
                symbolic.evaluate_symbols(&taylor_bindings(&contact, &bindings, tables)?)?
            }
        };
        let mut without_creep = bindings.clone();
        without_creep.insert("f".into(), 0.0);
        without_creep.insert("f_p".into(), 0.0);
        let suspension = symbolic.evaluate_symbols(&without_creep)?;
        let n = suspension.coordinate_count();
        // With f = f′ = 0 nothing depends on the speed; any speed gives C and K.
        let (damping, stiffness) = (suspension.damping(1.0), suspension.stiffness(1.0));
        if damping != suspension.damping(2.0) || stiffness != suspension.stiffness(2.0) {
            return Err(ModelError::Form("the suspension depends on the speed".into()));
        }
        let mass = suspension.mass().clone();
        let mut stiffness = stiffness;
        let mass_inverse = mass
            .clone()
            .cholesky()
            .ok_or_else(|| ModelError::Form("the mass matrix is not positive definite".into()))?
            .inverse();
        let conicity = raildyn::evaluate::evaluate(&contact.conicity, &bindings)?;
        // With a profile pair the gravitational force is rebuilt from the contact angles: take
        // raildyn's linear −k_g y_w (y_w = y + aψ of each wheelset) out of K.
        let gravitational_stiffness = raildyn::evaluate::evaluate(&contact.gravitational_stiffness, &bindings)?;
        let mut wheels = Vec::new();
        let mut axles = Vec::new();
        for body in &symbolic.model.assembly.bodies {
            let several = body.wheelsets_on_rails.len() > 1;
            for (k, offset) in body.wheelsets_on_rails.iter().enumerate() {
                let offset = raildyn::evaluate::evaluate(offset, &bindings)?;
                for side in [1.0, -1.0] {
                    wheels.push(Wheel { lateral: body.lateral, yaw: body.yaw, offset, side });
                }
                let name = if several {
                    format!("{}, wheelset {}", body.description, k + 1)
                } else {
                    body.description.clone()
                };
                if matches!(geometry, WheelRailGeometry::Profiles(_)) {
                    for (i, wi) in [(body.lateral, 1.0), (body.yaw, offset)] {
                        for (j, wj) in [(body.lateral, 1.0), (body.yaw, offset)] {
                            stiffness[(i, j)] -= gravitational_stiffness * wi * wj;
                        }
                    }
                }
                axles.push(Axle { lateral: body.lateral, yaw: body.yaw, offset, name });
            }
        }
        let vehicle = NonlinearVehicle {
            coordinates: (0..n).map(|i| linear.coordinate(i)).collect(),
            mass,
            mass_inverse,
            damping,
            stiffness,
            wheels,
            axles,
            creep: [bound(&bindings, "f")?, bound(&bindings, "f_p")?],
            conicity,
            rolling_radius: bound(&bindings, "r0")?,
            contact_half_distance: bound(&bindings, "l")?,
            normal_load: bound(&bindings, "W")? / 2.0,
            nonlinearity,
            geometry: geometry.clone(),
            axle_load: bound(&bindings, "W")?,
            linear,
            sparse: [Vec::new(), Vec::new(), Vec::new()],
        };
        let mut vehicle = vehicle;
        vehicle.sparse = [nonzero(&vehicle.mass_inverse), nonzero(&vehicle.damping), nonzero(&vehicle.stiffness)];
        let finite =
            vehicle.mass_inverse.iter().chain(&vehicle.damping).chain(&vehicle.stiffness).all(|x| x.is_finite())
                && [vehicle.conicity, vehicle.normal_load].iter().all(|x| x.is_finite());
        if !finite {
            return Err(ModelError::Form("the nonlinear model has a non-finite coefficient".into()));
        }
        Ok(vehicle)
    }

    /// The number of second-order coordinates `n` (the state has `2n`).
    pub fn coordinate_count(&self) -> usize {
        self.mass.nrows()
    }

    /// Name of coordinate `i` and the body it belongs to.
    pub fn coordinate(&self, i: usize) -> (String, String) {
        self.coordinates[i].clone()
    }

    /// The wheelsets, in the order of the flange's switching surfaces (two per wheelset).
    pub fn axles(&self) -> &[Axle] {
        &self.axles
    }

    /// The nonlinear parts.
    pub fn nonlinearity(&self) -> &Nonlinearity {
        &self.nonlinearity
    }

    /// The wheel–rail geometry.
    pub fn geometry(&self) -> &WheelRailGeometry {
        &self.geometry
    }

    /// The profile pair's tables, if the geometry is from profiles.
    fn profiles(&self) -> Option<&ProfileGeometry> {
        match &self.geometry {
            WheelRailGeometry::Linear => None,
            WheelRailGeometry::Profiles(tables) => Some(tables),
        }
    }

    /// The same vehicle with other nonlinear parts.
    pub fn with_nonlinearity(&self, nonlinearity: Nonlinearity) -> NonlinearVehicle {
        NonlinearVehicle { nonlinearity, ..self.clone() }
    }

    /// raildyn's linear system of the vehicle (creep included), derived symbolically.
    pub fn linear_system(&self) -> &VehicleSystem {
        &self.linear
    }

    /// `N = W/2`, the normal load of one wheel.
    pub fn normal_load(&self) -> f64 {
        self.normal_load
    }

    /// The suspension damping matrix `C` (creep excluded).
    pub fn suspension_damping(&self) -> &DMatrix<f64> {
        &self.damping
    }

    /// The mass matrix `M`.
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// The lateral displacement `y + aψ` of `axle` in state `x`.
    pub fn axle_displacement(&self, axle: &Axle, x: &[f64]) -> f64 {
        x[axle.lateral] + axle.offset * x[axle.yaw]
    }

    /// Creepages `(γ, γ′)` of `wheel` and their derivatives by `x` (as sparse `(index, value)`
    /// lists) and by `V`.
    fn creepages(&self, wheel: &Wheel, x: &[f64], speed: f64) -> CreepageMap {
        let n = self.coordinate_count();
        let (y, psi) = (wheel.lateral, wheel.yaw);
        let (a, s) = (wheel.offset, wheel.side);
        let c = s * self.contact_half_distance;
        // The rolling-radius term −s Δr(y_w)/(2 r₀) and its slope (−spin): 2λ y_w when linear.
        let (radius_term, spin) = match self.profiles() {
            None => (None, s * self.conicity / self.rolling_radius),
            Some(tables) => {
                let g = tables.held(x[y] + a * x[psi]);
                let half = 0.5 * s / self.rolling_radius;
                (Some(-half * g.delta_r), half * g.delta_r_slope)
            }
        };
        // One division (the field evaluates this at every stage).
        let inverse = 1.0 / speed;
        let longitudinal = [(y, -spin), (psi, -spin * a), (n + psi, -c * inverse)];
        let lateral = [(psi, -1.0), (n + y, inverse), (n + psi, a * inverse)];
        let value = |terms: &[(usize, f64); 3]| terms.iter().map(|(i, k)| k * x[*i]).sum::<f64>();
        let gamma_x = match radius_term {
            None => value(&longitudinal),
            Some(term) => term - c * x[n + psi] * inverse,
        };
        let inverse_square = inverse * inverse;
        CreepageMap {
            gamma: [gamma_x, value(&lateral)],
            by_state: [longitudinal, lateral],
            // Only the velocity terms carry 1/V.
            by_speed: [c * x[n + psi] * inverse_square, -(x[n + y] + a * x[n + psi]) * inverse_square],
        }
    }

    /// The creep force `F = (F_x, F_y)` of `wheel`, its Jacobian by `F_lin` and the linear force.
    fn creep_force(&self, gamma: [f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let linear = [-self.creep[0] * gamma[0], -self.creep[1] * gamma[1]];
        let limit = self.nonlinearity.friction_coefficient * self.normal_load;
        self.nonlinearity.creep_law.force(linear, limit)
    }

    /// Adds `Bᵀ F` of `wheel` to the generalised force `q`.
    fn add_virtual_work(&self, wheel: &Wheel, force: [f64; 2], q: &mut [f64]) {
        let c = wheel.side * self.contact_half_distance;
        q[wheel.lateral] += force[1];
        q[wheel.yaw] += -c * force[0] + wheel.offset * force[1];
    }

    /// The generalised creep forces `Σ Bᵀ F` at state `x` and speed `V`.
    pub fn creep_generalised_force(&self, x: &[f64], speed: f64) -> Vec<f64> {
        let mut q = vec![0.0; self.coordinate_count()];
        for wheel in &self.wheels {
            let map = self.creepages(wheel, x, speed);
            let (force, _) = self.creep_force(map.gamma);
            self.add_virtual_work(wheel, force, &mut q);
        }
        q
    }

    /// The leading nonlinear term of the generalised creep forces (the law's lowest-order
    /// correction at every wheel), homogeneous of degree [`CreepLaw::leading_degree`] in `x`.
    ///
    /// With a profile pair, the geometry's own second-order terms are added: the interpolant's
    /// pieces at the centre give `Δr = 2λ y + c₂^± y² + …` and `F_g/W = −(k_g/W) y + g₂^± y² + …`
    /// (`±` the side of `y`; they do not vanish, as the cubic pieces on either side of a table point
    /// differ), of degree 2 like the Shen–Hedrick–Elkins law's correction; the creepages are taken
    /// at first order (the Taylor model's), so the result is homogeneous of degree 2 in `x` for
    /// every amplitude, inside the table or not.
    pub fn leading_creep_correction(&self, x: &[f64], speed: f64) -> Vec<f64> {
        let mut q = vec![0.0; self.coordinate_count()];
        let limit = self.nonlinearity.friction_coefficient * self.normal_load;
        let Some(tables) = self.profiles() else {
            for wheel in &self.wheels {
                let map = self.creepages(wheel, x, speed);
                let linear = [-self.creep[0] * map.gamma[0], -self.creep[1] * map.gamma[1]];
                let correction = self.nonlinearity.creep_law.leading_correction(linear, limit);
                self.add_virtual_work(wheel, correction, &mut q);
            }
            return q;
        };
        let zero = vec![0.0; x.len()];
        for wheel in &self.wheels {
            let map = self.creepages(wheel, &zero, speed);
            let gamma = map.by_state.map(|terms| terms.iter().map(|(i, k)| k * x[*i]).sum::<f64>());
            let linear = [-self.creep[0] * gamma[0], -self.creep[1] * gamma[1]];
            let mut correction = self.nonlinearity.creep_law.leading_correction(linear, limit);
            let y = x[wheel.lateral] + wheel.offset * x[wheel.yaw];
            let (c2, _) = tables.second_order_at_centre(y >= 0.0);
            // δγ = −s c₂ y²/(2 r₀), through the linear creep coefficient.
            correction[0] += self.creep[0] * wheel.side * c2 * y * y / (2.0 * self.rolling_radius);
            self.add_virtual_work(wheel, correction, &mut q);
        }
        for axle in &self.axles {
            let y = self.axle_displacement(axle, x);
            let (_, g2) = tables.second_order_at_centre(y >= 0.0);
            let force = self.axle_load * g2 * y * y;
            q[axle.lateral] += force;
            q[axle.yaw] += axle.offset * force;
        }
        q
    }

    /// The linear creep force of every wheel, `F_lin = L x` at speed `V`, as the 2 × 2n matrix `L`
    /// and the virtual-work map `B` (2 × n) of each wheel.
    pub fn wheel_maps(&self, speed: f64) -> Vec<(DMatrix<f64>, DMatrix<f64>)> {
        let n = self.coordinate_count();
        let zero = vec![0.0; 2 * n];
        self.wheels
            .iter()
            .map(|wheel| {
                let map = self.creepages(wheel, &zero, speed);
                let mut l = DMatrix::zeros(2, 2 * n);
                for (row, terms) in map.by_state.iter().enumerate() {
                    for (i, k) in terms {
                        l[(row, *i)] += -self.creep[row] * k;
                    }
                }
                let mut b = DMatrix::zeros(2, n);
                let c = wheel.side * self.contact_half_distance;
                b[(0, wheel.yaw)] += -c;
                b[(1, wheel.lateral)] += 1.0;
                b[(1, wheel.yaw)] += wheel.offset;
                (l, b)
            })
            .collect()
    }

    /// `M⁻¹`.
    pub fn mass_inverse(&self) -> &DMatrix<f64> {
        &self.mass_inverse
    }

    /// The lateral force on `axle` from the rails beside the creep forces (the flange's, and with a
    /// profile pair the gravitational force) at state `x`, and its slope `∂F/∂y_w`.
    fn flange_force(&self, axle: &Axle, x: &[f64]) -> (f64, f64) {
        let y = self.axle_displacement(axle, x);
        let (gravity, gravity_slope) = match self.profiles() {
            None => (0.0, 0.0),
            Some(tables) => {
                let g = tables.held(y);
                (self.axle_load * g.gravity, self.axle_load * g.gravity_slope)
            }
        };
        let (force, slope) = self.flange_contact(y);
        (force + gravity, slope + gravity_slope)
    }

    /// The flange contact force at axle displacement `y` and its slope.
    fn flange_contact(&self, y: f64) -> (f64, f64) {
        let Some(flange) = self.nonlinearity.flange else { return (0.0, 0.0) };
        if y > flange.clearance {
            (-flange.stiffness * (y - flange.clearance), -flange.stiffness)
        } else if y < -flange.clearance {
            (-flange.stiffness * (y + flange.clearance), -flange.stiffness)
        } else {
            (0.0, 0.0)
        }
    }

    /// Power of the creep forces `Σ Bᵀ F · q̇` and dissipation of the dampers `q̇ᵀ C q̇` at `x`.
    pub fn powers(&self, x: &[f64], speed: f64) -> (f64, f64) {
        let n = self.coordinate_count();
        let qd = &x[n..];
        let creep = self.creep_generalised_force(x, speed);
        let creep_power = creep.iter().zip(qd).map(|(f, v)| f * v).sum();
        let mut dissipation = 0.0;
        for i in 0..n {
            for k in 0..n {
                dissipation += qd[i] * self.damping[(i, k)] * qd[k];
            }
        }
        (creep_power, dissipation)
    }
}

impl NonlinearVehicle {
    /// `f`, `∂f/∂x` and `∂f/∂V` at `(x, V)`, each where asked for: one piece of code for the three
    /// [`VectorField`] methods, so that a variational flow (which needs all three at every stage)
    /// evaluates every wheel's creepages and creep law once, not three times.
    ///
    /// No allocation: the generalised forces `Q` (and their derivatives) are accumulated in the
    /// upper halves of the outputs (`value[..n]`, the first `n` rows of `jacobian`,
    /// `by_speed[..n]`), which hold `ẋ = v`'s part and are written last; `M⁻¹ Q` goes to the lower.
    fn field(
        &self,
        x: &[f64],
        speed: f64,
        mut value: Option<&mut [f64]>,
        mut jacobian: Option<&mut DMatrix<f64>>,
        mut by_speed: Option<&mut [f64]>,
    ) {
        let n = self.coordinate_count();
        if let Some(q) = value.as_deref_mut() {
            q[..n].fill(0.0);
        }
        if let Some(dq) = jacobian.as_deref_mut() {
            // dq[(i, j)] = ∂Qᵢ/∂x_j, Q the net generalised force.
            for i in 0..n {
                for k in 0..n {
                    dq[(i, k)] = -self.stiffness[(i, k)];
                    dq[(i, n + k)] = -self.damping[(i, k)];
                }
            }
        }
        if let Some(q) = by_speed.as_deref_mut() {
            q[..n].fill(0.0);
        }
        for wheel in &self.wheels {
            let map = self.creepages(wheel, x, speed);
            let (force, by_linear) = self.creep_force(map.gamma);
            if let Some(q) = value.as_deref_mut() {
                self.add_virtual_work(wheel, force, &mut q[..n]);
            }
            if let Some(dq) = jacobian.as_deref_mut() {
                // ∂F/∂x_j = Σ_r (∂F/∂F_lin,r)(−f_r ∂γ_r/∂x_j).
                let c = wheel.side * self.contact_half_distance;
                for (r, terms) in map.by_state.iter().enumerate() {
                    for (j, k) in terms {
                        let fx = by_linear[0][r] * (-self.creep[r] * k);
                        let fy = by_linear[1][r] * (-self.creep[r] * k);
                        dq[(wheel.lateral, *j)] += fy;
                        dq[(wheel.yaw, *j)] += -c * fx + wheel.offset * fy;
                    }
                }
            }
            if let Some(q) = by_speed.as_deref_mut() {
                let by_linear_speed = [-self.creep[0] * map.by_speed[0], -self.creep[1] * map.by_speed[1]];
                let force = [
                    by_linear[0][0] * by_linear_speed[0] + by_linear[0][1] * by_linear_speed[1],
                    by_linear[1][0] * by_linear_speed[0] + by_linear[1][1] * by_linear_speed[1],
                ];
                self.add_virtual_work(wheel, force, &mut q[..n]);
            }
        }
        if value.is_some() || jacobian.is_some() {
            for axle in &self.axles {
                let (force, slope) = self.flange_force(axle, x);
                if let Some(q) = value.as_deref_mut() {
                    q[axle.lateral] += force;
                    q[axle.yaw] += axle.offset * force;
                }
                if let Some(dq) = jacobian.as_deref_mut()
                    && slope != 0.0
                {
                    for (i, wi) in [(axle.lateral, 1.0), (axle.yaw, axle.offset)] {
                        dq[(i, axle.lateral)] += wi * slope;
                        dq[(i, axle.yaw)] += wi * slope * axle.offset;
                    }
                }
            }
        }
        let [mass_inverse, damping, stiffness] = &self.sparse;
        if let Some(out) = value {
            let (q, acceleration) = out.split_at_mut(n);
            for &(i, k, c) in damping {
                q[i] -= c * x[n + k];
            }
            for &(i, k, c) in stiffness {
                q[i] -= c * x[k];
            }
            acceleration.fill(0.0);
            for &(i, k, c) in mass_inverse {
                acceleration[i] += c * q[k];
            }
            q.copy_from_slice(&x[n..]);
        }
        if let Some(out) = jacobian {
            for j in 0..2 * n {
                for i in 0..n {
                    out[(n + i, j)] = 0.0;
                }
            }
            for &(i, k, c) in mass_inverse {
                for j in 0..2 * n {
                    let term = c * out[(k, j)];
                    out[(n + i, j)] += term;
                }
            }
            for j in 0..2 * n {
                for i in 0..n {
                    out[(i, j)] = if j == n + i { 1.0 } else { 0.0 };
                }
            }
        }
        if let Some(out) = by_speed {
            let (q, acceleration) = out.split_at_mut(n);
            acceleration.fill(0.0);
            for &(i, k, c) in mass_inverse {
                acceleration[i] += c * q[k];
            }
            q.fill(0.0);
        }
    }
}

struct CreepageMap {
    gamma: [f64; 2],
    by_state: [[(usize, f64); 3]; 2],
    by_speed: [f64; 2],
}

impl VectorField for NonlinearVehicle {
    fn dimension(&self) -> usize {
        2 * self.coordinate_count()
    }

    fn evaluate(&self, x: &[f64], speed: f64, out: &mut [f64]) {
        self.field(x, speed, Some(out), None, None);
    }

    fn jacobian(&self, x: &[f64], speed: f64, out: &mut DMatrix<f64>) {
        self.field(x, speed, None, Some(out), None);
    }

    fn parameter_derivative(&self, x: &[f64], speed: f64, out: &mut [f64]) {
        self.field(x, speed, None, None, Some(out));
    }

    fn evaluate_with_derivatives(
        &self,
        x: &[f64],
        speed: f64,
        value: &mut [f64],
        jacobian: &mut DMatrix<f64>,
        parameter_derivative: &mut [f64],
    ) {
        self.field(x, speed, Some(value), Some(jacobian), Some(parameter_derivative));
    }

    /// Two surfaces per wheelset for the flange (`y_w = ±δ`), then, with a profile pair, two per
    /// wheelset at the table's ends (`y_w = ±range`, where the geometry's slopes stop).
    fn switching_count(&self) -> usize {
        let flange = if self.nonlinearity.flange.is_some() { 2 * self.axles.len() } else { 0 };
        let table = if self.profiles().is_some() { 2 * self.axles.len() } else { 0 };
        flange + table
    }

    fn switching(&self, x: &[f64], out: &mut [f64]) {
        let mut k = 0;
        for (clearance, present) in [
            (self.nonlinearity.flange.map_or(0.0, |f| f.clearance), self.nonlinearity.flange.is_some()),
            (self.profiles().map_or(0.0, |t| t.range), self.profiles().is_some()),
        ] {
            if !present {
                continue;
            }
            for axle in &self.axles {
                let y = self.axle_displacement(axle, x);
                out[k] = y - clearance;
                out[k + 1] = y + clearance;
                k += 2;
            }
        }
    }
}

/// The bindings of the first-order Taylor model of a profile pair: the two-arc radii `R`, `R′` set
/// so that raildyn's `λ = Rδ₀/(R − R′)` is `½ Δr′(0)` and its gravitational stiffness is
/// `k_g = −W (F_g/W)′(0)` (δ₀ as the file gives it), checked by evaluating both.
fn taylor_bindings(
    contact: &raildyn::model::Contact,
    bindings: &BTreeMap<String, f64>,
    tables: &ProfileGeometry,
) -> Result<BTreeMap<String, f64>, ModelError> {
    let centre = tables
        .at(0.0)
        .ok_or_else(|| ModelError::Form(format!("the profile table of {} does not hold y = 0", tables.pair)))?;
    let lambda = 0.5 * centre.delta_r_slope;
    let weight = bound(bindings, "W")?;
    let stiffness = -weight * centre.gravity_slope;
    let original = raildyn::evaluate::evaluate(&contact.gravitational_stiffness, bindings)?;
    let delta0 = bound(bindings, "delta0")?;
    if !(lambda.is_finite() && lambda > 0.0 && stiffness.is_finite() && stiffness > 0.0 && delta0 > 0.0) {
        return Err(ModelError::Form(format!(
            "{} at the centre: λ = ½ dΔr/dy = {lambda:e} and k_g/W = {:e} per length unit; the linear model at the \
             centre needs both positive",
            tables.pair,
            stiffness / weight
        )));
    }
    // raildyn's k_g is inversely proportional to R − R′ (W/(R − R′)).
    let gap = bound(bindings, "R")? - bound(bindings, "R_p")?;
    let new_gap = gap * original / stiffness;
    let tread = lambda * new_gap / delta0;
    let mut out = bindings.clone();
    out.insert("R".into(), tread);
    out.insert("R_p".into(), tread - new_gap);
    let check = [
        (raildyn::evaluate::evaluate(&contact.conicity, &out)?, lambda),
        (raildyn::evaluate::evaluate(&contact.gravitational_stiffness, &out)?, stiffness),
    ];
    if !check.iter().all(|(got, want)| (got - want).abs() <= 1e-12 * want.abs()) {
        return Err(ModelError::Form(format!(
            "the Taylor model's two-arc radii do not reproduce λ and k_g: {check:?}"
        )));
    }
    Ok(out)
}

/// The linear critical speed of the vehicle's linear system on `[lower, upper]` (file units), by
/// raildyn's eigenvalue scan: the speed, the frequency (rad/s) of the critical mode.
pub fn linear_critical_speed(
    vehicle: &NonlinearVehicle,
    lower: f64,
    upper: f64,
) -> Result<Option<(f64, f64)>, ModelError> {
    let crossing = raildyn::system::critical_speed_from_eigenvalues(vehicle.linear_system(), lower, upper)?;
    Ok(crossing.map(|c| (c.parameter, c.frequency)))
}
