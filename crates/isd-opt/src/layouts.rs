//! Smith & Wang's layout comparison: every layout's free elements optimised
//! (certified) at the same static stiffness, each against the best spring
//! and damper with that static stiffness.

use crate::optimise::{Constraint, Objective, OptError, Optimum, Options, Problem, Variable};
use crate::study::Interval;
use isd_tf::{Element, Measure, Network, ParallelIsd, Road, Vehicle};
use rayon::prelude::*;

/// One layout of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Its name.
    pub name: String,
    /// The vehicle it is on (a flywheel's mass added where it is carried).
    pub vehicle: Vehicle,
    /// The design: values of whatever is fixed.
    pub network: Network,
    /// The spring that sets the static stiffness (fixed at each level).
    pub static_spring: usize,
    /// The other free elements, by leaf, with their bounds.
    pub free: Vec<(usize, Interval)>,
}

impl Layout {
    /// The layouts of a spec: each design whose static stiffness one
    /// parallel spring sets, its other elements free within `bounds` by kind
    /// — but an inerter's non-idealities (the device's) and an element the
    /// design does not have (a parallel layout's inertance of 0), which stay.
    /// Also says which designs are left out, and why.
    pub fn of_model(model: &isd_spec::Model, bounds: &KindBounds) -> (Vec<Layout>, Vec<String>) {
        let mut left_out = Vec::new();
        let mut layouts = Vec::new();
        for d in &model.designs {
            let Some(network) = d.network() else {
                left_out.push(format!(
                    "{:?} is left out: a rational admittance has no elements to vary",
                    d.name
                ));
                continue;
            };
            let Some(static_spring) = Layout::static_spring(&network) else {
                left_out.push(format!(
                    "{:?} is left out: no single spring in parallel sets its static stiffness",
                    d.name
                ));
                continue;
            };
            let fixed = |leaf: usize, value: f64| {
                let s = &d.sources[leaf];
                s.ends_with(".series_stiffness") || s.ends_with(".parallel_damping") || value == 0.0
            };
            let free = network
                .elements()
                .iter()
                .enumerate()
                .filter(|(leaf, (_, v))| *leaf != static_spring && !fixed(*leaf, *v))
                .map(|(leaf, (kind, _))| (leaf, bounds.of(*kind)))
                .collect();
            layouts.push(Layout {
                name: d.name.clone(),
                vehicle: model.vehicle_for(d),
                network,
                static_spring,
                free,
            });
        }
        (layouts, left_out)
    }

    /// The spring that alone sets `network`'s static stiffness: a spring
    /// directly in the top-level parallel, every other branch blocking a
    /// constant force (a damper or inerter in it). `None` when there is none.
    pub fn static_spring(network: &Network) -> Option<usize> {
        let Network::Parallel(branches) = network else {
            return None;
        };
        let mut leaf = 0;
        let mut found = None;
        for b in branches {
            if let Network::Spring(k) = b {
                if found.is_some() || network.static_stiffness() != *k {
                    return None;
                }
                found = Some(leaf);
            }
            leaf += b.leaves();
        }
        found
    }
}

/// Bounds of the free elements by kind (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KindBounds {
    /// Springs other than the static one (N/m).
    pub spring: Interval,
    /// Dampers (N·s/m).
    pub damper: Interval,
    /// Inerters (kg).
    pub inerter: Interval,
}

impl KindBounds {
    /// The bounds of an element of `kind`.
    pub fn of(&self, kind: Element) -> Interval {
        match kind {
            Element::Spring => self.spring,
            Element::Damper => self.damper,
            Element::Inerter => self.inerter,
        }
    }
}

/// One layout at one static stiffness.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutResult {
    /// The layout's index in the comparison.
    pub layout: usize,
    /// The static stiffness (N/m).
    pub static_stiffness: f64,
    /// The certified optimum of its free elements.
    pub optimum: Result<Optimum, OptError>,
}

/// The comparison's answers at one static stiffness.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    /// The static stiffness (N/m).
    pub static_stiffness: f64,
    /// The best spring and damper with this static stiffness (the damper
    /// within its bounds), certified.
    pub passive: Result<Optimum, OptError>,
    /// Every layout, in order.
    pub layouts: Vec<LayoutResult>,
}

/// What a layout comparison asks: one measure minimised on one road,
/// subject to constraints, at each static stiffness.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The bare vehicle (the spring–damper reference's).
    pub vehicle: Vehicle,
    /// The random road.
    pub road: Road,
    /// What is minimised.
    pub measure: Measure,
    /// Constraints every layout (and the reference) meets.
    pub constraints: Vec<Constraint>,
    /// The reference's damper bounds (N·s/m).
    pub damper: Interval,
    /// The static stiffnesses (N/m).
    pub levels: Vec<f64>,
    /// Solver options.
    pub options: Options,
}

impl Comparison {
    /// Every layout's certified optimum at each static stiffness, and the
    /// best spring–damper at each; the problems are solved in parallel.
    pub fn run(&self, layouts: &[Layout]) -> Vec<Level> {
        let Comparison {
            vehicle,
            road,
            measure,
            constraints,
            damper,
            levels,
            options,
        } = self;
        let (measure, damper) = (*measure, *damper);
        let solve = |vehicle: Vehicle, base: Network, variables: Vec<Variable>| {
            Problem {
                vehicle,
                base,
                road: *road,
                variables,
                objective: Objective::Measure(measure),
                constraints: constraints.to_vec(),
            }
            .solve(options)
        };
        let jobs: Vec<(usize, Option<usize>)> = (0..levels.len())
            .flat_map(|l| {
                std::iter::once((l, None)).chain((0..layouts.len()).map(move |k| (l, Some(k))))
            })
            .collect();
        let answers: Vec<Result<Optimum, OptError>> = jobs
            .par_iter()
            .map(|&(l, k)| {
                let level = levels[l];
                match k {
                    // The reference: spring ∥ damper on the bare vehicle.
                    None => {
                        let base = ParallelIsd {
                            spring: level,
                            damper: damper.min,
                            inertance: 0.0,
                        }
                        .network();
                        let free = vec![Variable {
                            leaf: ParallelIsd::DAMPER,
                            min: damper.min,
                            max: damper.max,
                        }];
                        solve(*vehicle, base, free)
                    }
                    Some(k) => {
                        let layout = &layouts[k];
                        let mut base = layout.network.clone();
                        base.set_leaf(layout.static_spring, level);
                        let free = layout
                            .free
                            .iter()
                            .map(|&(leaf, i)| Variable {
                                leaf,
                                min: i.min,
                                max: i.max,
                            })
                            .collect();
                        solve(layout.vehicle, base, free)
                    }
                }
            })
            .collect();
        // In job order: per level, the reference, then every layout.
        let mut answers = answers.into_iter();
        levels
            .iter()
            .map(|&level| Level {
                static_stiffness: level,
                passive: answers.next().expect("one reference per level"),
                layouts: (0..layouts.len())
                    .map(|layout| LayoutResult {
                        layout,
                        static_stiffness: level,
                        optimum: answers.next().expect("one answer per layout"),
                    })
                    .collect(),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_static_spring_is_the_one_parallel_spring_that_carries_the_load() {
        let parallel = ParallelIsd {
            spring: 5e4,
            damper: 3e3,
            inertance: 50.0,
        }
        .network();
        assert_eq!(Layout::static_spring(&parallel), Some(0));
        // isd: spring ∥ (inerter — (spring ∥ damper)): the series branch blocks a constant force
        let isd = Network::Parallel(vec![
            Network::Damper(100.0),
            Network::Spring(5e4),
            Network::Series(vec![
                Network::Inerter(100.0),
                Network::Parallel(vec![Network::Spring(2e4), Network::Damper(3e3)]),
            ]),
        ]);
        assert_eq!(Layout::static_spring(&isd), Some(1));
        // a spring in series with the static spring: no single leaf sets it
        let series = Network::Parallel(vec![
            Network::Series(vec![Network::Spring(5e4), Network::Spring(1e5)]),
            Network::Damper(3e3),
        ]);
        assert_eq!(Layout::static_spring(&series), None);
        // two parallel springs
        let two = Network::Parallel(vec![
            Network::Spring(5e4),
            Network::Spring(1e4),
            Network::Damper(3e3),
        ]);
        assert_eq!(Layout::static_spring(&two), None);
    }
}
