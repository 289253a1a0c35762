//! Benchmarks (targets from issue #14): a wheelset bifurcation diagram of 200 speeds (< 1 s) and a
//! 100 s ramp-down of a bogie vehicle (< 1 s).

use criterion::{Criterion, criterion_main};
use hunting::branch::continue_branch;
use hunting::{HuntingVehicle, NonlinearVehicle, RampSettings, ramp_down};
use std::hint::black_box;
use std::path::Path;

mod setup {
    pub mod wheelset_diagram;
}
use setup::wheelset_diagram::{DIAGRAM_POINTS, DiagramStart, wheelset_diagram_start};

fn load(file: &str) -> NonlinearVehicle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vehicles").join(file);
    let v = HuntingVehicle::from_file(&path).unwrap();
    NonlinearVehicle::new(&v.vehicle, v.nonlinear.nonlinearity).unwrap()
}

fn bifurcation_diagram(c: &mut Criterion) {
    let DiagramStart { model, top, settings } = wheelset_diagram_start().unwrap();
    c.bench_function("wheelset bifurcation diagram, 200 speeds", |b| {
        b.iter(|| {
            let branch = continue_branch(&model, &top, false, &settings, "top").unwrap();
            assert_eq!(branch.points.len(), DIAGRAM_POINTS, "{}", branch.end);
            black_box(branch.points.len())
        })
    });
}

fn ramp(c: &mut Criterion) {
    let model = load("hunting-coach.toml");
    let settings = RampSettings {
        start_speed: 100.0,
        end_speed: 50.0,
        rate: 0.5,
        initial_amplitude: 0.006,
        settle_time: 1.0,
        reference_axle: 0,
        integrator: numeric::Dopri5Options { rtol: 1e-6, atol: 1e-9, max_steps: 10_000_000, ..Default::default() },
        history_stride: 100,
        stop_when_decayed: false,
    };
    c.bench_function("bogie vehicle ramp-down, 100 s", |b| {
        b.iter(|| {
            // Not stopped when the motion decays: always the full 100 s.
            let r = ramp_down(&model, &settings).unwrap();
            black_box(r.steps)
        })
    });
}

/// Private so that the function `criterion_group!` generates needs no docs.
mod group {
    criterion::criterion_group! {
        name = benches;
        config = criterion::Criterion::default().sample_size(10);
        targets = super::bifurcation_diagram, super::ramp
    }
}
criterion_main!(group::benches);
