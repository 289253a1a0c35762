//! Checks shared by the model tests (`tests/model.rs`, `tests/geometry.rs`): the exact Jacobian
//! and `∂f/∂V` of a [`NonlinearVehicle`] against central differences of its field.

use hunting::NonlinearVehicle;
use numeric::{DMatrix, VectorField};

/// The largest absolute entry.
pub fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// `f_x(x, V)` and `f_V(x, V)` against central differences with steps `relative_step · max(|x_j|,
/// 10⁻⁶)` and `10⁻⁶ V`, each entry to 10⁻⁶ of the largest. A step smaller than the geometry
/// table's interval keeps both sides of a difference on one cubic piece.
pub fn finite_difference_check(model: &NonlinearVehicle, x: &[f64], speed: f64, relative_step: f64, label: &str) {
    let dim = model.dimension();
    let mut jacobian = DMatrix::zeros(dim, dim);
    model.jacobian(x, speed, &mut jacobian);
    let scale = max_abs(&jacobian);
    let (mut plus, mut minus) = (vec![0.0; dim], vec![0.0; dim]);
    for j in 0..dim {
        let h = relative_step * x[j].abs().max(1e-6);
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        model.evaluate(&xp, speed, &mut plus);
        model.evaluate(&xm, speed, &mut minus);
        for i in 0..dim {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!((fd - jacobian[(i, j)]).abs() <= 1e-6 * scale, "{label}: ∂f{i}/∂x{j} {fd} vs {}", jacobian[(i, j)]);
        }
    }
    let mut by_speed = vec![0.0; dim];
    model.parameter_derivative(x, speed, &mut by_speed);
    let h = 1e-6 * speed;
    model.evaluate(x, speed + h, &mut plus);
    model.evaluate(x, speed - h, &mut minus);
    let scale = by_speed.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
    for i in 0..dim {
        let fd = (plus[i] - minus[i]) / (2.0 * h);
        assert!((fd - by_speed[i]).abs() <= 1e-6 * scale, "{label}: ∂f{i}/∂V {fd} vs {}", by_speed[i]);
    }
}
