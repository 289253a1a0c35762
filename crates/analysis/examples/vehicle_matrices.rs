//! Prints the exact matrices `M`, `C(V) = C₀ + C₁/V`, `K(V) = K₀ + K₁/V` of a vehicle file as JSON
//! (every entry an exact rational `"n/d"`, in the file's units), for the NumPy/SymPy comparison in
//! `benches/python/` and for anyone who wants to check the derived model with another tool:
//!
//! ```sh
//! cargo run -q -p analysis --example vehicle_matrices -- vehicles/passenger-coach.toml > coach.json
//! ```

use algebra::{Matrix, Rational};
use raildyn::Vehicle;
use raildyn::system::SymbolicSystem;

fn matrix(m: &Matrix<Rational>) -> String {
    let rows: Vec<String> = (0..m.rows())
        .map(|i| {
            let entries: Vec<String> = (0..m.rows()).map(|k| format!("\"{}\"", m.get(i, k))).collect();
            format!("[{}]", entries.join(", "))
        })
        .collect();
    format!("[\n    {}\n  ]", rows.join(",\n    "))
}

fn main() {
    let Some(file) = std::env::args().nth(1) else {
        eprintln!("usage: vehicle_matrices VEHICLE.toml");
        std::process::exit(2);
    };
    let vehicle = Vehicle::from_file(&file).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1)
    });
    let symbolic = SymbolicSystem::derive(vehicle.kind()).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1)
    });
    let exact = symbolic.exact(&vehicle).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1)
    });
    let list = |ms: &[Matrix<Rational>]| ms.iter().map(matrix).collect::<Vec<_>>().join(", ");
    println!(
        "{{\n  \"file\": \"{file}\",\n  \"model\": \"{}\",\n  \"reference_speed\": \"{}\",\n  \"mass\": {},\n  \
         \"damping\": [{}],\n  \"stiffness\": [{}]\n}}",
        vehicle.kind().name(),
        exact.reference_speed,
        matrix(&exact.mass),
        list(&exact.damping),
        list(&exact.stiffness)
    );
}
