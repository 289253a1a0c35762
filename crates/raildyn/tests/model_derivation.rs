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

