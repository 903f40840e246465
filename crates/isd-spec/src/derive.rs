//! Designs written back into a spec: copies of one of its designs with some
//! values changed (an optimum, the points of a Pareto front), appended to
//! its `designs`, so that every command takes them as they are.

use crate::{SpecError, parse};
use serde_json::{Map, Value};

/// A design derived from one of the spec's: the same design, renamed, with
/// some leaves' values changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// The name wanted (made unique with `-2`, `-3`, … when taken).
    pub name: String,
    /// New values by leaf (depth-first index into the design's network),
    /// in SI units.
    pub values: Vec<(usize, f64)>,
    /// A ball screw's `(leaf, pitch, flywheel mass)`: the inerter written as
    /// that pitch and flywheel (its radius and shape kept) instead of an
    /// inertance.
    pub screw: Option<(usize, f64, f64)>,
}

/// Keys of an inerter object that give its inertance.
const INERTANCE_KEYS: [&str; 6] = [
    "inertance",
    "pitch",
    "flywheel_mass",
    "flywheel_radius",
    "flywheel_shape",
    "flywheel_inertia",
];

/// The spec `text` (from `file`) with `derived` designs, copies of its design
/// `base`, appended to `designs`; the rest of the file is kept as it was
/// (key order included, re-indented). The result is validated before it is
/// returned. Also returns the names given.
pub fn derive(
    file: &str,
    text: &str,
    base: &str,
    derived: &[Derived],
) -> Result<(String, Vec<String>), SpecError> {
    let model = parse(file, text)?;
    let error = |location: String, message: String| SpecError {
        file: file.to_string(),
        location,
        message,
    };
    let (index, design) = model
        .designs
        .iter()
        .enumerate()
        .find(|(_, d)| d.name == base)
        .ok_or_else(|| error("designs:".into(), format!("has no design {base:?}")))?;
    let mut spec: Value = serde_json::from_str(text).expect("parsed above");
    let mut names: Vec<String> = model.designs.iter().map(|d| d.name.clone()).collect();
    let mut given = Vec::new();
    for d in derived {
        let mut copy = spec["designs"][index].clone();
        let name = free_name(&names, &d.name);
        copy["name"] = Value::from(name.clone());
        let at = |leaf: usize| format!("designs[{index}].{}", design.sources[leaf]);
        for &(leaf, v) in &d.values {
            let slot = place(&mut copy, &design.sources[leaf]);
            match slot {
                Value::Object(inerter) => {
                    if inerter.contains_key("flywheel_mass_on") {
                        return Err(error(
                            at(leaf),
                            "carries its flywheel's mass (flywheel_mass_on), which an inertance alone cannot say: \
                             bound the inerter by --pitch and --mass"
                                .into(),
                        ));
                    }
                    INERTANCE_KEYS.iter().for_each(|k| {
                        inerter.remove(*k);
                    });
                    inerter.insert("inertance".into(), Value::from(v));
                }
                // A parallel layout without an inerter gains one (unless it stays at 0).
                Value::Null if v == 0.0 => {}
                Value::Null => {
                    *slot = Value::from(Map::from_iter([("inertance".into(), Value::from(v))]))
                }
                number => *number = Value::from(v),
            }
        }
        if let Some((leaf, pitch, mass)) = d.screw {
            let Value::Object(inerter) = place(&mut copy, &design.sources[leaf]) else {
                return Err(error(
                    at(leaf),
                    "is not a ball screw with a flywheel radius".into(),
                ));
            };
            if !inerter.contains_key("flywheel_radius") {
                return Err(error(
                    at(leaf),
                    "has no flywheel_radius: it cannot be written as a flywheel mass".into(),
                ));
            }
            for k in ["inertance", "flywheel_inertia"] {
                inerter.remove(k);
            }
            inerter.insert("pitch".into(), Value::from(pitch));
            inerter.insert("flywheel_mass".into(), Value::from(mass));
        }
        spec["designs"].as_array_mut().expect("designs").push(copy);
        names.push(name.clone());
        given.push(name);
    }
    Ok((finish(file, &spec)?, given))
}

/// The spec `text` (from `file`) with new designs appended to `designs`,
/// each a name wanted (made unique as [`derive`] does) and the design's
/// other keys; the rest of the file is kept. The result is validated
/// before it is returned. Also returns the names given.
pub fn append(
    file: &str,
    text: &str,
    designs: Vec<(String, Map<String, Value>)>,
) -> Result<(String, Vec<String>), SpecError> {
    let model = parse(file, text)?;
    let mut spec: Value = serde_json::from_str(text).expect("parsed above");
    let mut names: Vec<String> = model.designs.iter().map(|d| d.name.clone()).collect();
    let mut given = Vec::new();
    for (wanted, keys) in designs {
        let name = free_name(&names, &wanted);
        let mut design = Map::from_iter([("name".to_string(), Value::from(name.clone()))]);
        design.extend(keys);
        spec["designs"]
            .as_array_mut()
            .expect("designs")
            .push(Value::Object(design));
        names.push(name.clone());
        given.push(name);
    }
    Ok((finish(file, &spec)?, given))
}

/// `wanted`, or `wanted-2`, `wanted-3`, … : the first not in `names`.
fn free_name(names: &[String], wanted: &str) -> String {
    (1..)
        .map(|k| {
            if k == 1 {
                wanted.to_string()
            } else {
                format!("{wanted}-{k}")
            }
        })
        .find(|n| !names.contains(n))
        .expect("a free name")
}

/// The spec as text, validated.
fn finish(file: &str, spec: &Value) -> Result<String, SpecError> {
    let out = serde_json::to_string_pretty(spec).expect("a spec serialises") + "\n";
    parse(file, &out)?;
    Ok(out)
}

/// The value at a source path (`network.parallel[1].series[0].damper`),
/// `Null` where an optional key is missing.
fn place<'v>(mut at: &'v mut Value, source: &str) -> &'v mut Value {
    for part in source.split('.') {
        at = match part.split_once('[') {
            Some((key, i)) => {
                &mut at[key][i.trim_end_matches(']').parse::<usize>().expect("an index")]
            }
            None => &mut at[part],
        };
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"{"name": "t",
      "vehicle": {"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000},
      "designs": [
        {"name": "passive", "spring": 50000, "damper": 3000},
        {"name": "screw", "spring": 50000, "damper": 3000,
         "inerter": {"pitch": 0.02, "flywheel_mass": 1, "flywheel_radius": 0.05, "parallel_damping": 20}},
        {"name": "net", "network": {"parallel": [{"spring": 40000}, {"series": [{"damper": 2000}, {"inerter": 60}]}]}}
      ]}"#;

    /// Changed values land where the spec wrote them, everything else is
    /// kept, names are made unique, and the result validates.
    #[test]
    fn derived_designs_keep_the_spec_and_change_only_their_values() {
        let (out, names) = derive(
            "t.json",
            TEXT,
            "passive",
            &[
                Derived {
                    name: "passive".into(),
                    values: vec![(1, 2500.0), (2, 30.0)],
                    screw: None,
                },
                Derived {
                    name: "passive".into(),
                    values: vec![(0, 60000.0)],
                    screw: None,
                },
            ],
        )
        .unwrap();
        assert_eq!(names, ["passive-2", "passive-3"]);
        let m = parse("t.json", &out).unwrap();
        let p = m
            .design("passive-2")
            .unwrap()
            .suspension
            .parallel()
            .unwrap();
        assert_eq!((p.spring, p.damper, p.inertance), (50000.0, 2500.0, 30.0));
        assert_eq!(
            m.design("passive-3")
                .unwrap()
                .suspension
                .parallel()
                .unwrap()
                .spring,
            60000.0
        );
        assert!(
            out.find("\"vehicle\"").unwrap() < out.find("\"designs\"").unwrap(),
            "key order kept"
        );
        // a ball screw keeps its radius and non-ideality; as an inertance, its geometry goes
        let (out, _) = derive(
            "t.json",
            TEXT,
            "screw",
            &[
                Derived {
                    name: "s".into(),
                    values: vec![],
                    screw: Some((2, 0.01, 0.5)),
                },
                Derived {
                    name: "b".into(),
                    values: vec![(2, 77.0)],
                    screw: None,
                },
            ],
        )
        .unwrap();
        let m = parse("t.json", &out).unwrap();
        let g = m.design("s").unwrap().geometry.unwrap();
        assert_eq!(g.pitch, 0.01);
        let elements = m.design("s").unwrap().network().unwrap().elements();
        assert_eq!(elements.len(), 4, "the parallel damping stays");
        assert!(m.design("b").unwrap().geometry.is_none());
        assert_eq!(
            m.design("b").unwrap().network().unwrap().elements()[2].1,
            77.0
        );
        // a network leaf
        let (out, _) = derive(
            "t.json",
            TEXT,
            "net",
            &[Derived {
                name: "n".into(),
                values: vec![(2, 90.0)],
                screw: None,
            }],
        )
        .unwrap();
        let n = parse("t.json", &out)
            .unwrap()
            .design("n")
            .unwrap()
            .network()
            .unwrap()
            .elements();
        assert_eq!(n[2].1, 90.0);
    }
}
