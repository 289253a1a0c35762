//! The derived models against the paper's printed equations.
use algebra::Var;

#[test]
fn wheelset_groups_reproduce_the_derived_matrix_and_are_free_of_s_and_w() {
    let m = raildyn::wheelset().unwrap();
    let (s, w) = (Var::new("s"), Var::new("w"));
    for g in &m.groups {
        let vars = g.value.variables();
        assert!(!vars.contains(&s) && !vars.contains(&w), "{} depends on s or w: {}", g.name, g.value);
    }
    // Re-expressing the grouped matrix in physical quantities gives the derived one back.
    for i in 0..2 {
        for k in 0..2 {
            let back = m.groups_to_physical(&algebra::RatFunc::from_poly(m.grouped.get(i, k).clone())).unwrap();
            assert_eq!(&back, m.nondimensional.get(i, k), "entry ({i},{k})");
        }
    }
    // Quartic in s; the s⁴ coefficient is the product of the s² coefficients of the diagonal.
    let p = m.characteristic_polynomial().unwrap();
    assert_eq!(p.degree_in(s), Some(4));
    let lead = &m.grouped.get(0, 0).coefficient(s, 2) * &m.grouped.get(1, 1).coefficient(s, 2);
    assert_eq!(p.coefficient(s, 4), lead);
    // A printed-syntax round trip of the derived matrix entry.
    let text = m.grouped.get(1, 1).to_string();
    assert_eq!(&algebra::parse_poly(&text).unwrap(), m.grouped.get(1, 1));
}

#[test]
fn bogie_model_contains_the_wheelset_groups_and_beta() {
    let m = raildyn::bogie().unwrap();
    for name in ["mu", "mu_p", "alpha", "eps1", "eps2", "eps2b", "beta", "gamma", "jbar", "mubar", "eps1s", "eps2s"] {
        assert!(m.group(name).is_some(), "bogie model lacks group {name}");
    }
    let p = m.characteristic_polynomial().unwrap();
    assert_eq!(p.degree_in(Var::new("s")), Some(4));
}
