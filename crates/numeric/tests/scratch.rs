#![allow(missing_docs)]
use numeric::*;

fn wheelset(v: f64) -> Result<DMatrix<f64>> {
    let (mu, alpha, j, e1, e2) = (16.7, 0.571, 0.640, 0.1176, 0.0694 + 0.6562);
    SecondOrderSystem {
        mass: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, j]),
        damping: DMatrix::from_row_slice(2, 2, &[mu / v, 0.0, 0.0, mu / v]),
        stiffness: DMatrix::from_row_slice(2, 2, &[e2, -mu, mu * alpha, e1]),
    }
    .state_matrix()
}

#[test]
fn explore() {
    for k in 0..=16 {
        let v = 0.05 + k as f64 * (4.95 / 16.0);
        let e = eigenvalues(&wheelset(v).unwrap()).unwrap();
        println!("{v:.4} {:?}", e.iter().map(|z| format!("{:.4}{:+.4}i", z.re, z.im)).collect::<Vec<_>>());
    }
    let scan = scan_stability(wheelset, 0.05, 5.0, &ScanOptions::default()).unwrap();
    println!("{:#?}", scan.crossings);
    println!("evals {} res {:?}", scan.evaluations, scan.resolution);
    for s in &scan.abscissa_samples {
        println!("  {:.5} {:.5}", s.0, s.1);
    }
    let (mu, alpha, j, e1, e2): (f64, f64, f64, f64, f64) = (16.7, 0.571, 0.640, 0.1176, 0.0694 + 0.6562);
    let a0 = e1 * e2 + mu * mu * alpha;
    let c2 = (j * (e1 + e2).powi(2) + (1.0 + j).powi(2) * a0) / ((1.0 + j) * (e1 + e2)) - (e1 + j * e2);
    println!("analytic v = {:.15}  got {:.15}", mu / c2.sqrt(), scan.crossings[0].parameter);
    println!("analytic w = {:.15}", ((e1 + e2) / (1.0 + j)).sqrt());
    let t = std::time::Instant::now();
    for _ in 0..1000 {
        let _ = scan_stability(wheelset, 0.05, 5.0, &ScanOptions::default()).unwrap();
    }
    println!("scan time {:?}", t.elapsed() / 1000);
    let a = wheelset(1.0).unwrap();
    let t = std::time::Instant::now();
    for _ in 0..100000 {
        std::hint::black_box(eigenvalues(std::hint::black_box(&a)).unwrap());
    }
    println!("eig time {:?}", t.elapsed() / 100000);
    let t = std::time::Instant::now();
    for _ in 0..100000 {
        std::hint::black_box(wheelset(std::hint::black_box(1.0)).unwrap());
    }
    println!("build time {:?}", t.elapsed() / 100000);
}

#[test]
fn eig_cost_by_v() {
    for k in 0..=8 {
        let v = 0.05 + k as f64 * (4.95 / 8.0);
        let a = wheelset(v).unwrap();
        let mut best = std::time::Duration::MAX;
        for _ in 0..50 {
            let t = std::time::Instant::now();
            for _ in 0..2000 {
                std::hint::black_box(eigenvalues(std::hint::black_box(&a)).unwrap());
            }
            best = best.min(t.elapsed() / 2000);
        }
        println!("v={v:.3} eig {best:?}");
    }
}

#[test]
fn scan_only() {
    let mut best = std::time::Duration::MAX;
    for _ in 0..300 {
        let t = std::time::Instant::now();
        for _ in 0..20 {
            std::hint::black_box(scan_stability(wheelset, 0.05, 5.0, &ScanOptions::default()).unwrap());
        }
        best = best.min(t.elapsed() / 20);
    }
    println!("scan best {best:?}");
}

#[test]
fn grid_sizes() {
    for n in [6, 8, 10, 12, 16] {
        let opts = ScanOptions { initial_intervals: n, ..ScanOptions::default() };
        let mut best = std::time::Duration::MAX;
        let mut scan = None;
        for _ in 0..200 {
            let t = std::time::Instant::now();
            for _ in 0..10 {
                scan = Some(scan_stability(wheelset, 0.05, 5.0, &opts).unwrap());
            }
            best = best.min(t.elapsed() / 10);
        }
        let scan = scan.unwrap();
        println!(
            "N={n} evals={} samples={} crossings={} p={:.15} best={best:?}",
            scan.evaluations,
            scan.abscissa_samples.len(),
            scan.crossings.len(),
            scan.crossings[0].parameter
        );
    }
}
