//! The derived models against the paper's printed equations.
use algebra::{Var, parse};

#[test]
fn wheelset_groups_and_matrix() {
    let m = raildyn::wheelset().unwrap();
    for g in &m.groups {
        println!("{} = {}   [{}]", g.name, g.value, g.defined_by);
    }
    println!("{}", m.grouped);
    println!("{}", m.physical);
    let p = m.characteristic_polynomial().unwrap();
    println!("{p}");
    let _ = Var::new("s");
    let _ = parse("1").unwrap();
}

#[test]
fn bogie_groups_and_matrix() {
    let m = raildyn::bogie().unwrap();
    for g in &m.groups {
        println!("{} = {}   [{}]", g.name, g.value, g.defined_by);
    }
    println!("{}", m.grouped);
}

#[test]
fn critical_speed_symbolic_and_eigen() {
    let m = raildyn::wheelset().unwrap();
    let spec = raildyn::vehicle::VehicleSpec::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/wickens-wheelset.toml"
    ))
    .unwrap();
    let b = raildyn::evaluate::group_bindings(&m, &spec).unwrap();
    let cp = raildyn::stability::undamped_critical_point(&m).unwrap();
    println!("vc^2 = {}", cp.speed_sq);
    println!("nuc^2 = {}", cp.frequency_sq);
    let vc = raildyn::stability::evaluate_in_groups(&cp.speed_sq, &b).unwrap().sqrt();
    let g0 = raildyn::stability::undamped(&m.grouped);
    let c = raildyn::stability::critical_speed_from_eigenvalues(&g0, &b, 0.05, 5.0).unwrap().unwrap();
    println!("vc {vc} eigen {}", c.parameter);
    assert!((vc - c.parameter).abs() < 1e-10 * vc);
}
