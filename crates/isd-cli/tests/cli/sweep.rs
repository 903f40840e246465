//! `isd sweep`: the pitch × mass grid into a file.

use crate::util::*;

#[test]
fn sweep_writes_the_grid_and_agrees_with_norms() {
    let dir = std::env::temp_dir().join(format!("isd-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("grid.csv");
    let (_, path) = with_spec("tf", GOOD);
    let out = isd(&[
        "sweep",
        &path,
        "--design",
        "b",
        "--pitch",
        "0.01:0.04:4",
        "--mass",
        "0.5:2:3",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "pitch,flywheel_mass,inertance,comfort,tyre_load,travel,comfort_iso2631"
    );
    assert_eq!(lines.len(), 1 + 4 * 3);
    // row (pitch 0.02, mass 1.25): the same numbers as `isd norms` of that design
    let row: Vec<f64> = lines[1 + 3 + 1]
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!((row[0], row[1]), (0.02, 1.25));
    let at_row = GOOD.replace("\"flywheel_mass\": 1.5", "\"flywheel_mass\": 1.25");
    let (out, _) = with_spec("norms", &at_row);
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let d = &doc["designs"][1];
    for (k, key) in [
        "inertance",
        "comfort",
        "tyre_load",
        "travel",
        "comfort_iso2631",
    ]
    .iter()
    .enumerate()
    {
        let want = d[key].as_f64().unwrap();
        assert!(
            (row[2 + k] - want).abs() <= 1e-9 * want,
            "{key}: {} vs {want}",
            row[2 + k]
        );
    }
    // JSON lines, with the seed's tyre damping: comfort is null and a warning says why
    let jsonl = dir.join("grid.jsonl");
    let out = isd(&[
        "sweep",
        &spec("paper-2022.json"),
        "--design",
        "ball-screw",
        "--pitch",
        "0.01:0.02:2",
        "--mass",
        "1:1:1",
        "--out",
        jsonl.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("comfort is unbounded at 2 of 2"));
    let rows: Vec<Value> = std::fs::read_to_string(&jsonl)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[0]["comfort"].is_null() && rows[0]["tyre_load"].as_f64().unwrap() > 0.0);
    assert!(rows[0]["comfort_iso2631"].as_f64().unwrap() > 0.0);
    assert!(!jsonl.with_extension("partial").exists());
}

/// `--measures` chooses the columns and their order; a measure listed twice
/// or unknown is refused.
#[test]
fn sweep_measures_choose_the_columns() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("g.csv");
    let run = |measures: &str| {
        isd(&[
            "sweep",
            &spec("paper-2022.json"),
            "--design",
            "ball-screw",
            "--pitch",
            "0.01:0.02:2",
            "--mass",
            "1:2:2",
            "--out",
            csv.to_str().unwrap(),
            "--measures",
            measures,
        ])
    };
    let out = run("comfort_iso2631,travel");
    assert!(out.status.success());
    // comfort is not asked for, so nothing is said about it
    assert!(!String::from_utf8_lossy(&out.stderr).contains("comfort is unbounded"));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("pitch,flywheel_mass,inertance,comfort_iso2631,travel")
    );
    assert!(
        text.lines()
            .skip(1)
            .all(|l| l.split(',').count() == 5 && !l.contains(",,"))
    );
    for bad in ["travel,travel", "comfort,speed"] {
        assert_eq!(run(bad).status.code(), Some(2), "{bad}");
    }
}

#[test]
fn sweep_rejects_bad_requests() {
    let p = spec("paper-2022.json");
    for (args, needle) in [
        (
            vec![
                "--design",
                "nope",
                "--pitch",
                "0.01:0.02:2",
                "--mass",
                "1:2:2",
            ],
            "no design",
        ),
        (
            vec![
                "--design",
                "isd",
                "--pitch",
                "0.01:0.02:2",
                "--mass",
                "1:2:2",
            ],
            "designs[1].inerter must give flywheel_mass",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.02:0.01:2",
                "--mass",
                "1:2:2",
            ],
            "MAX must not be below MIN",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.01:0.02",
                "--mass",
                "1:2:2",
            ],
            "MIN:MAX:N",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.01:0.02:2",
                "--mass",
                "-1:2:2",
            ],
            "positive",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.01:0.02:0",
                "--mass",
                "1:2:2",
            ],
            "at least 1",
        ),
    ] {
        let mut a = vec!["sweep", p.as_str()];
        a.extend(args.iter());
        a.extend(["--out", "/tmp/isd-never-written.csv"]);
        let out = isd(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{err:?} should contain {needle:?}");
    }
}

/// A file of many chunks (about 20 MB), handed to the disk as it is written
/// and replaced through its temporary, holds exactly the bytes the same
/// sweep writes straight into a pipe; replacing it again leaves no
/// temporary behind.
#[test]
fn a_large_file_is_written_whole() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("grid.csv");
    let p = spec("paper-2022.json");
    let args = |out: &str| {
        isd(&[
            "sweep",
            &p,
            "--design",
            "ball-screw",
            "--pitch",
            "0.005:0.04:450",
            "--mass",
            "0.1:3:450",
            "--measures",
            "tyre_load,travel",
            "--out",
            out,
        ])
    };
    for _ in 0..2 {
        let out = args(csv.to_str().unwrap());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let piped = args("/dev/stdout");
    assert!(piped.status.success());
    let file = std::fs::read(&csv).unwrap();
    assert!(file.len() > 16 << 20, "{} bytes", file.len());
    // (stdout also carries the closing "wrote N designs" line)
    assert!(piped.stdout.starts_with(&file));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["grid.csv"]);
}

/// A pitch so small that the inertance (2π/p)²·I_f overflows is said to be
/// beyond the floating-point range, not taken for an unstable design.
#[test]
fn an_overflowing_inertance_is_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid.csv");
    let run = isd(&[
        "sweep",
        &spec("paper-2022.json"),
        "--design",
        "ball-screw",
        "--pitch",
        "5e-324:1e-323:2",
        "--mass",
        "1:2:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("exceeds the floating-point range")
            && !stderr.contains("not asymptotically stable"),
        "{stderr}"
    );
}
