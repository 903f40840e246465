//! Any command line (NUL-separated arguments) through clap and isd's own
//! checks, run on a real spec: never a panic, and oracles on what comes out
//! — every number in a JSON document is finite (unbounded values are null
//! with a warning), and every output file is complete or absent. Files go to
//! a scratch folder; sweeps, Pareto fronts and optimisations are kept small
//! so that each input runs in milliseconds.
#![no_main]
use clap::Parser;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

const SPECS: [&str; 2] = [
    concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/smith-wang-2004.json"),
    concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/paper-2022.json"),
];

/// Every number in `v` is finite (serde_json cannot hold NaN or inf, so a
/// document that parsed back says so), and a `null` value comes with a warning.
fn check_document(text: &str) {
    let doc: serde_json::Value = serde_json::from_str(text).expect("the output is one JSON document");
    fn has_null(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Null => true,
            serde_json::Value::Array(a) => a.iter().any(has_null),
            serde_json::Value::Object(o) => o.iter().any(|(k, v)| k != "frequency_hz" && has_null(v)),
            _ => false,
        }
    }
    if let (Some(designs), Some(warnings)) = (doc.get("designs"), doc.get("warnings")) {
        if has_null(designs) {
            assert!(!warnings.as_array().unwrap().is_empty(), "a null without a warning: {text}");
        }
    }
}

/// The value after `flag`, if any.
fn after<'a>(args: &[&'a str], flag: &str) -> Option<&'a str> {
    args.iter().position(|a| *a == flag).and_then(|i| args.get(i + 1).copied())
}

/// `N` of a `MIN:MAX:N` range, when it parses.
fn count(range: Option<&str>) -> usize {
    range.and_then(|r| r.rsplit(':').next()).and_then(|n| n.trim().parse().ok()).unwrap_or(0)
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let scratch = std::env::temp_dir().join(format!("isd-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let out_file = scratch.join("out.csv").display().to_string();
    let out_dir = scratch.join("report").display().to_string();
    let mut args: Vec<&str> = vec!["isd"];
    args.extend(text.split('\0').take(20).map(|a| match a {
        "SPEC" => SPECS[0],
        "SEED" => SPECS[1],
        "OUT" => &out_file,
        "DIR" => &out_dir,
        a => a,
    }));
    // Only the scratch folder is ever written.
    if let Some(out) = after(&args, "--out") {
        if out != out_file && out != out_dir {
            return;
        }
    }
    if args.get(1) == Some(&"init") && args.iter().skip(2).any(|a| !a.starts_with('-') && *a != out_file) {
        return;
    }
    let small = match args.get(1) {
        Some(&"sweep") => count(after(&args, "--pitch")).saturating_mul(count(after(&args, "--mass"))) <= 400,
        Some(&"pareto") => after(&args, "--points").and_then(|p| p.parse::<usize>().ok()).is_some_and(|p| p <= 3),
        Some(&"optimise") => {
            let bounded = ["--spring", "--damper", "--inertance", "--element", "--pitch", "--pitch-catalogue"];
            args.iter().filter(|a| bounded.contains(a)).count() <= 1
        }
        Some(&"bode") => count(after(&args, "--points").map(|p| format!("::{p}")).as_deref()) <= 2000,
        _ => true,
    };
    let Ok(cli) = isd_cli::Cli::try_parse_from(&args) else { return };
    if !small {
        return;
    }
    let mut printed = Vec::new();
    let result = isd_cli::run(cli, &mut printed);
    match (args.get(1), &result) {
        (_, Ok(())) if args.contains(&"--json") => check_document(std::str::from_utf8(&printed).expect("UTF-8")),
        (Some(&"sweep"), Ok(_)) => {
            // complete: a header and one row per grid point
            let rows = std::fs::read_to_string(&out_file).expect("the sweep's file exists").lines().count();
            let n = count(after(&args, "--pitch")) * count(after(&args, "--mass"));
            assert!(rows == n || rows == n + 1, "{rows} lines for {n} points");
        }
        (Some(&"sweep"), Err(_)) => assert!(!Path::new(&out_file).exists(), "a failed sweep leaves no file"),
        (Some(&"report"), Ok(_)) => {
            let json = std::fs::read_to_string(Path::new(&out_dir).join("report.json")).expect("report.json");
            serde_json::from_str::<serde_json::Value>(&json).expect("complete");
        }
        (Some(&"report"), Err(_)) => {
            let files = std::fs::read_dir(&out_dir).map(|d| d.count()).unwrap_or(0);
            assert_eq!(files, 0, "a failed report writes nothing");
        }
        _ => {}
    }
    // no temporary is ever left behind
    for dir in [scratch.as_path(), Path::new(&out_dir)] {
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries {
                let name = e.unwrap().file_name();
                assert!(!name.to_string_lossy().ends_with(".partial"), "left {name:?}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
});
