//! What the property tests share: random physical quarter cars.
#![allow(dead_code)]

use isd_tf::{ParallelIsd, Vehicle};
use proptest::prelude::*;

/// Vehicle and design from (m_s, m_u, k_t, c_t, k, c, b).
pub fn quarter_car_parameters(
    (ms, mu, kt, ct, k, c, b): (f64, f64, f64, f64, f64, f64, f64),
) -> (Vehicle, ParallelIsd) {
    (
        Vehicle {
            sprung_mass: ms,
            unsprung_mass: mu,
            tyre_stiffness: kt,
            tyre_damping: ct,
        },
        ParallelIsd {
            spring: k,
            damper: c,
            inertance: b,
        },
    )
}

/// A physical vehicle and parallel ISD design.
pub fn physical() -> impl Strategy<Value = (Vehicle, ParallelIsd)> {
    (
        50.0..2000.0f64,
        10.0..200.0f64,
        5e4..1e6f64,
        prop_oneof![Just(0.0), 0.0..5000.0f64],
        5e3..3e5f64,
        200.0..1e4f64,
        prop_oneof![Just(0.0), 0.0..1000.0f64],
    )
        .prop_map(quarter_car_parameters)
}
