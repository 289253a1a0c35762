//! Numbers from a vehicle file: the physical symbols bound to its values and
//! the non-dimensional groups evaluated from them.
//!
//! A coned wheel (`R = ∞`) is the limit `κ = 1/R → 0`: every group is first
//! rewritten in the curvature `κ`, then evaluated at `κ = 0`, so that
//! `λ = δ₀`, `ε = 0` come out of the same expressions rather than being typed in.

use crate::derivation::ModelError;
use crate::model::Model;
use crate::vehicle::{TreadRadius, VehicleSpec};
use algebra::{Poly, RatFunc, Var};
use std::collections::BTreeMap;

/// Values of named symbols (physical quantities or groups), in one unit system.
pub type Bindings = BTreeMap<String, f64>;

/// The physical symbols of the model bound to the file's values (in the file's units).
/// The tread radius `R` is absent for a coned wheel.
pub fn physical_bindings(spec: &VehicleSpec) -> Bindings {
    let mut b = Bindings::new();
    let mut put = |k: &str, v: f64| {
        b.insert(k.to_owned(), v);
    };
    put("V0", spec.reference_speed());
    put("r0", spec.rolling_radius());
    put("l", spec.contact_half_distance());
    put("d", spec.suspension_half_span());
    put("m", spec.wheelset_mass());
    put("C", spec.wheelset_yaw_inertia());
    put("W", spec.axle_load());
    put("k1", spec.k_longitudinal());
    put("k2", spec.k_lateral());
    put("d1", spec.c_longitudinal());
    put("d2", spec.c_lateral());
    put("f", spec.creep_longitudinal());
    put("f_p", spec.creep_lateral());
    put("R_p", spec.rail_head_radius());
    put("delta0", spec.contact_angle());
    if let TreadRadius::Finite(r) = spec.tread_radius() {
        put("R", r);
    }
    if let Some(bogie) = spec.bogie() {
        put("Mb", bogie.bogie_mass());
        put("Ib", bogie.bogie_yaw_inertia());
        put("b", bogie.semi_wheelbase());
    }
    b
}

/// Evaluates `e` with the bindings; when `R` is unbound (coned wheel), as the limit `1/R → 0`.
pub fn evaluate(e: &RatFunc, bindings: &Bindings) -> Result<f64, ModelError> {
    let lookup = |v: Var| bindings.get(v.name()).copied();
    if bindings.contains_key("R") || !e.variables().iter().any(|v| v.name() == "R") {
        return e.eval_f64(&lookup).map_err(ModelError::in_step("evaluate"));
    }
    let kappa = Var::new("kappa_R");
    let inverse = RatFunc::from_poly(Poly::int(1))
        .checked_div(&RatFunc::from_poly(Poly::var(kappa)))
        .map_err(ModelError::in_step("coned limit"))?;
    let in_curvature = e.substitute(Var::new("R"), &inverse).map_err(ModelError::in_step("coned limit"))?;
    let at_zero = |v: Var| if v == kappa { Some(0.0) } else { lookup(v) };
    in_curvature.eval_f64(&at_zero).map_err(ModelError::in_step("coned limit (R = ∞)"))
}

/// Every group of `model` evaluated for the vehicle, together with the physical bindings.
pub fn group_bindings(model: &Model, spec: &VehicleSpec) -> Result<Bindings, ModelError> {
    let mut b = physical_bindings(spec);
    for g in &model.groups {
        let value = evaluate(&g.value, &b)?;
        b.insert(g.name.to_owned(), value);
    }
    // Derived geometric quantities used by the text (effective conicity λ, ε = l/(R − R′)).
    for (name, step) in [("lambda", "WS-ROLLING-RADIUS"), ("eps", "WS-CONTACT-ANGLE")] {
        if let Some(e) = model.derivation.step(step).and_then(|s| s.results.iter().find(|(n, _)| n == name)) {
            let value = evaluate(&e.1, &b)?;
            b.insert(name.to_owned(), value);
        }
    }
    Ok(b)
}
