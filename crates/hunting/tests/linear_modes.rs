//! The linear side of the hunting study against nalgebra (Schur eigenvalues, complex SVD), not
//! against numeric's eigen routines that the study uses.
//!
//! * The Hopf point's growth-rate slope `σ = Re dλ/dV` (from the left and right eigenvectors and
//!   `∂A/∂V`) against a central difference of the critical eigenvalue's real part, by nalgebra's
//!   eigenvalues at `V_c(1 ± h)`. The amplitude law `r = (σ (V − V_c)/|a|)^{1/(k−1)}` scales σ and
//!   the averaged coefficient `a` together, so the shooting tests cannot see a common factor in both;
//!   this pins σ, and with it `a` and `l₁`.
//! * Every Hopf point's body phases (degrees, sign included) against the phases of the null vector
//!   of `A − λI` by SVD, and its frequency against `Im λ/2π` of nalgebra's root there.

use hunting::families::linear_hopf_points;
use hunting::{CreepLaw, NonlinearVehicle, Nonlinearity, hopf_point, linear_critical_speed};
use numeric::{Complex64, DMatrix, SpeedDependentSystem};
use std::path::Path;

const FILES: [&str; 5] = [
    "wickens-wheelset.toml",
    "wickens-bogie.toml",
    "flexible-bogie.toml",
    "passenger-coach.toml",
    "hunting-wheelset.toml",
];

/// The file's linear vehicle with a smooth (cubic) creep law; the linear quantities do not depend on it.
fn model(file: &str) -> NonlinearVehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    let v = raildyn::Vehicle::from_file(&path).unwrap();
    NonlinearVehicle::new(&v, Nonlinearity { creep_law: CreepLaw::Cubic, friction_coefficient: 0.3, flange: None })
        .unwrap()
}

#[test]
fn the_growth_rate_slope_is_the_derivative_of_the_critical_real_part() {
    for file in FILES {
        let m = model(file);
        let (vc, w) = linear_critical_speed(&m, 0.3, 3000.0).unwrap().expect("a critical speed");
        let hopf = hopf_point(&m, vc, w, 0).unwrap();
        // The root nearest iω at V: the critical one (the coach's second hunting mode is 0.05 m/s away,
        // far beyond h V_c ≈ 1e-3 m/s).
        let re = |speed: f64| {
            let values = m.linear_system().state_matrix(speed).complex_eigenvalues();
            values.iter().min_by(|x, y| (x.im - w).abs().total_cmp(&(y.im - w).abs())).unwrap().re
        };
        let h = 1e-5;
        let difference = (re(vc * (1.0 + h)) - re(vc * (1.0 - h))) / (2.0 * h * vc);
        let error = (hopf.growth_rate_slope / difference - 1.0).abs();
        // Truncation O(h²) and rounding |λ| ε / (h V_c): both far below 1e-5 here.
        assert!(
            error < 1e-5,
            "{file}: σ = {} against the central difference {difference}: {error:e}",
            hopf.growth_rate_slope
        );
    }
}

#[test]
fn every_hopf_points_phases_and_frequency_are_those_of_its_eigenvector_by_svd() {
    let m = model("hunting-coach.toml");
    let modes = linear_hopf_points(&m, (55.0, 100.0)).unwrap();
    assert!(modes.len() >= 2, "the coach has two hunting modes");
    let system = m.linear_system();
    for mode in &modes {
        let a = system.state_matrix(mode.speed);
        let root = *a
            .complex_eigenvalues()
            .iter()
            .min_by(|x, y| (*x - mode.eigenvalue).norm().total_cmp(&(*y - mode.eigenvalue).norm()))
            .unwrap();
        assert!(
            (mode.frequency_hz() / (root.im / std::f64::consts::TAU) - 1.0).abs() < 1e-9,
            "{} Hz",
            mode.frequency_hz()
        );
        let shifted = a.map(|x| Complex64::new(x, 0.0)) - DMatrix::<Complex64>::identity(a.nrows(), a.ncols()) * root;
        let svd = shifted.svd(false, true);
        let least = (0..svd.singular_values.len())
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .unwrap();
        let phi: Vec<Complex64> = svd.v_t.unwrap().row(least).iter().map(|z| z.conj()).collect();
        let first = |body: &str| (0..system.coordinate_count()).find(|&i| system.coordinate(i).1 == body).unwrap();
        let reference = phi[first(&mode.dominant_body)];
        for (body, degrees) in &mode.phases {
            let expected = (phi[first(body)] / reference).arg().to_degrees();
            // Compared on the circle: ±180° are the same phase.
            let gap = (degrees - expected + 540.0).rem_euclid(360.0) - 180.0;
            assert!(gap.abs() < 1e-4, "{body} at {}: {degrees}° against {expected}° by SVD", mode.speed);
        }
    }
}
