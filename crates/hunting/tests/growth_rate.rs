//! The Hopf point's growth-rate slope `σ = Re dλ/dV` (from the left and right eigenvectors and
//! `∂A/∂V`) against a central difference of the critical eigenvalue's real part, by nalgebra's
//! eigenvalues at `V_c(1 ± h)`. The amplitude law `r = (σ (V − V_c)/|a|)^{1/(k−1)}` scales σ and the
//! averaged coefficient `a` together, so the shooting tests cannot see a common factor in both; this
//! pins σ, and with it `a` and `l₁`.

use hunting::{CreepLaw, NonlinearVehicle, Nonlinearity, hopf_point, linear_critical_speed};
use numeric::SpeedDependentSystem;
use std::path::Path;

const FILES: [&str; 5] = [
    "wickens-wheelset.toml",
    "wickens-bogie.toml",
    "flexible-bogie.toml",
    "passenger-coach.toml",
    "hunting-wheelset.toml",
];

#[test]
fn the_growth_rate_slope_is_the_derivative_of_the_critical_real_part() {
    for file in FILES {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
        let v = raildyn::Vehicle::from_file(&path).unwrap();
        let m = NonlinearVehicle::new(
            &v,
            Nonlinearity { creep_law: CreepLaw::Cubic, friction_coefficient: 0.3, flange: None },
        )
        .unwrap();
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
