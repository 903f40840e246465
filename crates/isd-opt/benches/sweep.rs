//! A 1000 × 1000 pitch × flywheel-mass sweep of the seed's ball-screw design
//! on Smith & Wang's road, formatted as CSV in memory (the file write is
//! measured end to end by `isd sweep`).

use criterion::{Criterion, criterion_group, criterion_main};
use isd_opt::{Range, Sweep};
use isd_tf::{FlywheelShape, ParallelIsd, Road, Vehicle};

fn sweep(c: &mut Criterion) {
    let vehicle = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 0.0,
    };
    let design = ParallelIsd {
        spring: 1e5,
        damper: 1e3,
        inertance: 0.0,
    };
    let s = Sweep::new(
        &vehicle,
        &design.network(),
        ParallelIsd::INERTER,
        (0.059, FlywheelShape::Disc),
        &Road::SMITH_WANG,
        (
            Range {
                min: 0.005,
                max: 0.04,
                points: 1000,
            },
            Range {
                min: 0.1,
                max: 3.0,
                points: 1000,
            },
        ),
    )
    .unwrap();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("1000x1000_csv_in_memory", |b| {
        b.iter(|| {
            let mut bytes = 0;
            s.run(
                |out, p| {
                    use std::fmt::Write;
                    let m = &p.measures;
                    let _ = writeln!(
                        out,
                        "{},{},{},{:?},{:?},{:?}",
                        p.pitch,
                        p.flywheel_mass,
                        p.inertance,
                        m.comfort.ok(),
                        m.tyre_load.ok(),
                        m.travel.ok()
                    );
                },
                |rows, _| {
                    bytes += rows.iter().map(String::len).sum::<usize>();
                    Ok::<(), ()>(())
                },
            )
            .unwrap();
            bytes
        })
    });
    group.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
