//! The tool used as a hostile or careless user would (issue 12): every case
//! ends with a right result or a clear refusal — no panic, no user file
//! replaced, lost or corrupted, no wrong number with exit status 0.

use crate::util::*;
use std::path::Path;

const MIN: &str = r#"{"name":"m","vehicle":{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000},"designs":[{"name":"passive","spring":50000,"damper":3000}]}"#;

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// `MIN` with its single design replaced and extra top-level keys.
fn min_with(design: &str, extra: &str) -> String {
    format!(
        r#"{{"name":"m","vehicle":{{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000}},"designs":[{design}]{extra}}}"#
    )
}

fn sweep_args<'a>(spec: &'a str, pitch: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        spec,
        "--design",
        "ball-screw",
        "--pitch",
        pitch,
        "--mass",
        "0.5:2:5",
        "--out",
        out,
    ]
}

/// Files in `dir` whose names say they are temporaries.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".partial"))
        .collect()
}

#[cfg(unix)]
fn is_char_device(p: &str) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::metadata(p).unwrap().file_type().is_char_device()
}

#[test]
#[cfg(unix)]
fn a_device_as_output_is_written_into_never_replaced() {
    let seed = spec("paper-2022.json");
    let out = isd(&sweep_args(&seed, "0.01:0.04:5", "/dev/null"));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(is_char_device("/dev/null"), "/dev/null is still the device");
    let out = isd(&sweep_args(&seed, "0.01:0.04:5", "/dev/full"));
    assert_eq!(
        out.status.code(),
        Some(1),
        "a full device is an I/O failure"
    );
    assert!(stderr(&out).contains("/dev/full"), "{}", stderr(&out));
    assert!(is_char_device("/dev/full"));
}

/// A named pipe as output is written into, its reader gets the whole
/// file, and it is still a pipe. (Comparing it with the inputs used to open
/// it for reading, which waits for a writer: the command hung forever.)
#[test]
#[cfg(unix)]
fn a_named_pipe_as_output_is_written_into() {
    use std::io::Read;
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.csv");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(&fifo)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            text
        })
    };
    let seed = spec("paper-2022.json");
    let path = fifo.display().to_string();
    let out = isd(&sweep_args(&seed, "0.01:0.04:5", &path));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = reader.join().unwrap();
    assert!(text.starts_with("pitch,flywheel_mass,inertance,"), "{text}");
    assert_eq!(text.lines().count(), 1 + 5 * 5);
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
#[cfg(unix)]
fn an_output_that_is_an_input_is_refused_whatever_its_spelling() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(spec("paper-2022.json")).unwrap();
    let input = write(dir.path(), "spec.json", &text);
    std::os::unix::fs::symlink(&input, dir.path().join("link.json")).unwrap();
    std::fs::hard_link(&input, dir.path().join("hard.json")).unwrap();
    let dotted = dir.path().join(".").join("spec.json").display().to_string();
    for name in [
        dotted.clone(),
        dir.path().join("link.json").display().to_string(),
        dir.path().join("hard.json").display().to_string(),
    ] {
        let out = isd(&sweep_args(&input, "0.01:0.04:5", &name));
        assert_eq!(out.status.code(), Some(2), "{name}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(
            err.contains(&name) && err.contains(&input),
            "names both paths: {err}"
        );
    }
    // the report's folder holding the spec as report.json
    let report_dir = dir.path().join("r");
    std::fs::create_dir(&report_dir).unwrap();
    let as_json = write(&report_dir, "report.json", &text);
    let out = isd(&["report", &as_json, "--out", report_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(&as_json).unwrap(),
        text,
        "the spec is untouched"
    );
    assert!(
        !report_dir.join("report.md").exists(),
        "nothing written on refusal"
    );
    assert_eq!(std::fs::read_to_string(&input).unwrap(), text);
}

#[test]
#[cfg(unix)]
fn sweep_temporaries_are_unique_and_never_touch_a_users_files() {
    let dir = tempfile::tempdir().unwrap();
    let seed = spec("paper-2022.json");
    // the old temporary name, a user's file, and a planted link
    let users = write(dir.path(), "grid.partial", "mine\n");
    let victim = write(dir.path(), "victim.txt", "precious\n");
    std::os::unix::fs::symlink(&victim, dir.path().join("g.partial")).unwrap();
    for out in ["grid.csv", "g.jsonl", "g.csv"] {
        let path = dir.path().join(out).display().to_string();
        let run = isd(&sweep_args(&seed, "0.01:0.04:5", &path));
        assert!(run.status.success(), "{}", stderr(&run));
    }
    assert_eq!(std::fs::read_to_string(&users).unwrap(), "mine\n");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n");
    assert!(
        temporaries(dir.path())
            .iter()
            .all(|n| n == "grid.partial" || n == "g.partial")
    );
    // two sweeps at once into one file: the file is one complete run
    let path = dir.path().join("both.csv").display().to_string();
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_isd"))
            .args([
                "sweep",
                &seed,
                "--design",
                "ball-screw",
                "--pitch",
                "0.005:0.04:400",
                "--mass",
                "0.1:3:400",
                "--out",
                &path,
            ])
            .output()
            .unwrap()
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(spawn);
        let b = s.spawn(spawn);
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(a.status.success() && b.status.success());
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 400 * 400);
    assert!(
        lines[1..].iter().all(|l| l.split(',').count() == 7),
        "no torn row"
    );
    assert!(
        temporaries(dir.path())
            .iter()
            .all(|n| n == "grid.partial" || n == "g.partial")
    );
}

/// Starts a command writing `grid.csv` in a fresh folder (`args(out)`),
/// sends `signal` while the temporary is written and checks that nothing
/// is left.
#[cfg(unix)]
fn signalled_write_leaves_nothing(args: impl Fn(&str) -> Vec<String>, signal: &str, status: i32) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(args(out.to_str().unwrap()))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // wait until the temporary exists: the command is writing
    for _ in 0..200 {
        if !temporaries(dir.path()).is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let result = child.wait_with_output().unwrap();
    assert_eq!(result.status.code(), Some(status), "{}", stderr(&result));
    assert!(stderr(&result).contains("was not written"));
    assert!(!out.exists());
    assert!(
        temporaries(dir.path()).is_empty(),
        "{:?}",
        temporaries(dir.path())
    );
}

#[test]
#[cfg(unix)]
fn sigterm_and_sighup_clean_up_as_sigint_does() {
    let sweep = |out: &str| -> Vec<String> {
        let mut a: Vec<String> = ["sweep", &spec("paper-2022.json"), "--design", "ball-screw"]
            .map(String::from)
            .to_vec();
        a.extend(
            [
                "--pitch",
                "0.005:0.04:20000",
                "--mass",
                "0.1:3:20000",
                "--force",
                "--out",
                out,
            ]
            .map(String::from),
        );
        a
    };
    signalled_write_leaves_nothing(sweep, "-TERM", 143);
    signalled_write_leaves_nothing(sweep, "-HUP", 129);
    signalled_write_leaves_nothing(sweep, "-INT", 130);
    // a generated road being saved (10⁸ points): the write stops at once,
    // not after the road (a write whose error std would retry forever)
    let save_road = |out: &str| -> Vec<String> {
        [
            "simulate",
            &spec("example-car.json"),
            "--road",
            "iso8608:C",
            "--length",
            "5000000",
            "--save-road",
            out,
        ]
        .map(String::from)
        .to_vec()
    };
    signalled_write_leaves_nothing(save_road, "-TERM", 143);
}

#[test]
#[cfg(unix)]
fn a_report_never_writes_through_a_planted_link_and_names_each_figure_once() {
    let dir = tempfile::tempdir().unwrap();
    let victim = write(dir.path(), "victim.txt", "precious\n");
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("report.md")).unwrap();
    let long = "x".repeat(247);
    let names = [
        "passive",
        "a/b",
        "a-b",
        "a b",
        "A-B",
        long.as_str(),
        "tab|le <script>alert(1)</script>\nnext",
    ];
    let designs: Vec<String> = names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let name = serde_json::to_string(n).unwrap();
            if i == 0 {
                format!(r#"{{"name":{name},"spring":50000,"damper":3000}}"#)
            } else {
                format!(r#"{{"name":{name},"spring":50000,"damper":3000,"inerter":{{"inertance":{}}}}}"#, 10 * i)
            }
        })
        .collect();
    let text = min_with(&designs.join(","), "");
    let spec_path = write(dir.path(), "names.json", &text);
    // the planted link is refused (exit 2), neither written through nor replaced
    let run = isd(&["report", &spec_path, "--out", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("report.md is a symbolic link"),
        "{}",
        stderr(&run)
    );
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n");
    assert!(
        std::fs::symlink_metadata(out.join("report.md"))
            .unwrap()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        1,
        "nothing else written"
    );
    std::fs::remove_file(out.join("report.md")).unwrap();
    let run = isd(&["report", &spec_path, "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let written = String::from_utf8_lossy(&run.stdout);
    let files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        written.starts_with(&format!("wrote {} files", files.len())),
        "{written} vs {files:?}"
    );
    // 3 figures (bode, spectra, step) for each of the 6 designs against the
    // reference and 2 of every design, each with the CSV of its data,
    // report.md and .json
    assert_eq!(files.len(), 2 * (3 * 6 + 2) + 2, "{files:?}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    for plot in doc["plots"].as_array().unwrap() {
        for key in ["file", "data"] {
            let file = plot[key].as_str().unwrap();
            assert!(out.join(file).is_file(), "{file} exists");
            assert!(md.contains(&format!("]({file})")), "report.md links {file}");
        }
    }
    // markdown: no raw tag, no broken table
    assert!(!md.contains("<script>"));
    for line in md.lines().filter(|l| l.starts_with("| tab")) {
        let cells = line.replace("\\|", "").matches('|').count();
        let header = md
            .lines()
            .find(|h| h.starts_with("| design |") && h.matches('|').count() == cells);
        assert!(header.is_some(), "row keeps its columns: {line}");
    }
}

#[test]
fn stdout_write_failures_exit_1_and_a_closed_pipe_is_quiet() {
    let full = std::fs::File::create("/dev/full").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(["tf", &spec("paper-2022.json"), "--json"])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("stdout"), "{}", stderr(&out));
    let mut child = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args([
            "bode",
            &spec("paper-2022.json"),
            "--csv",
            "--points",
            "200000",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let result = child.wait_with_output().unwrap();
    assert_eq!(result.status.code(), Some(0));
    assert!(!stderr(&result).contains("error"), "{}", stderr(&result));
}

#[test]
fn a_spec_is_exactly_one_json_object_with_named_fields() {
    let dir = tempfile::tempdir().unwrap();
    for (text, needle) in [
        (format!("{MIN} garbage"), "line 1 column"),
        (format!("{MIN}{MIN}"), "line 1 column"),
        (
            r#"["m",[250,35,150000,0],[["p",50000,3000,null,null]]]"#.to_string(),
            "JSON object",
        ),
        (
            MIN.replace(
                r#"{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000}"#,
                "[250,35,150000,0]",
            ),
            "vehicle",
        ),
        (
            MIN.replace(
                r#"{"name":"passive","spring":50000,"damper":3000}"#,
                r#"["passive",50000,3000]"#,
            ),
            "designs[0]",
        ),
    ] {
        let path = write(dir.path(), "bad.json", &text);
        let out = isd(&["norms", &path]);
        assert_eq!(out.status.code(), Some(2), "{text}: {}", stderr(&out));
        assert!(
            stderr(&out).contains(needle) && stderr(&out).contains(&path),
            "{}",
            stderr(&out)
        );
    }
    let with_schema = MIN.replacen(
        '{',
        r#"{"$schema":"https://example.invalid/isd.schema.json","#,
        1,
    );
    let path = write(dir.path(), "schema.json", &with_schema);
    assert!(
        isd(&["norms", &path]).status.success(),
        "editors' $schema key is accepted"
    );
}

/// `isd step --json` on `text`: the document, or `None` with the reason.
fn step_doc(text: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "s.json", text);
    let out = isd(&["step", &path, "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text_out = isd(&["step", &path]);
    let shown = String::from_utf8_lossy(&text_out.stdout);
    assert!(
        !shown.contains("inf") && !shown.contains("NaN") && !shown.contains("-1.0000"),
        "{shown}"
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

const PEAKS: [&str; 4] = [
    "peak_sprung_displacement",
    "peak_sprung_acceleration",
    "peak_unsprung_displacement",
    "peak_unsprung_acceleration",
];

#[test]
fn step_peaks_are_right_or_withheld_with_the_reason() {
    let passive = r#"{"name":"p","spring":50000,"damper":3000}"#;
    // a vanishing spring: never a placeholder
    let doc = step_doc(&min_with(
        r#"{"name":"p","spring":1e-200,"damper":3000}"#,
        "",
    ));
    for k in PEAKS {
        let v = &doc["designs"][0][k];
        assert!(v.is_null() || v.as_f64().unwrap() >= 0.0, "{k}: {v}");
        if v.is_null() {
            assert!(
                !doc["warnings"].as_array().unwrap().is_empty(),
                "a null says why"
            );
        }
    }
    // continuous in the rise time down to 0 (displacements; no tyre damping, so accelerations too)
    let ideal = step_doc(&min_with(passive, ""));
    for rise in ["1e-20", "1e-300", "5e-324"] {
        let ramp = step_doc(&min_with(
            passive,
            &format!(r#","step":{{"rise_time":{rise}}}"#),
        ));
        for k in PEAKS {
            let (a, b) = (
                ramp["designs"][0][k].as_f64().unwrap(),
                ideal["designs"][0][k].as_f64().unwrap(),
            );
            assert!((a - b).abs() <= 1e-9 * b, "{rise} {k}: {a} vs {b}");
        }
    }
    // huge heights scale exactly, or are withheld for overflow
    let huge = step_doc(&min_with(passive, r#","step":{"height":1e300}"#));
    let ratio = huge["designs"][0]["peak_sprung_displacement"]
        .as_f64()
        .unwrap()
        / ideal["designs"][0]["peak_sprung_displacement"]
            .as_f64()
            .unwrap();
    assert!((ratio / (1e300 / 0.11) - 1.0).abs() < 1e-12);
    let over = step_doc(&min_with(passive, r#","step":{"height":1e308}"#));
    assert!(over["designs"][0]["peak_unsprung_acceleration"].is_null());
    assert!(
        over["warnings"][0]
            .as_str()
            .unwrap()
            .contains("floating-point range")
    );
}

#[test]
fn measures_beyond_the_range_say_so_and_bands_may_reach_infinity() {
    let dir = tempfile::tempdir().unwrap();
    let sw = spec("smith-wang-2004.json");
    let wide = json(&["norms", &sw, "--json", "--band", "0.5:2.9e307"]);
    let finite = json(&["norms", &sw, "--json", "--band", "0.5:1e9"]);
    for (a, b) in wide["designs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(finite["designs"].as_array().unwrap())
    {
        for k in ["tyre_load", "travel"] {
            let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
            assert!(x > 0.0 && (x - y).abs() <= 1e-6 * y, "{k}: {x} vs {y}");
        }
    }
    let road = write(
        dir.path(),
        "road.json",
        &min_with(
            r#"{"name":"p","spring":50000,"damper":3000}"#,
            r#","road":{"speed":1e308,"roughness":1e308}"#,
        ),
    );
    let doc = json(&["norms", &road, "--json"]);
    assert!(doc["designs"][0]["comfort"].is_null());
    assert!(
        doc["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("floating-point range"))
    );
    let spring = write(
        dir.path(),
        "spring.json",
        &min_with(r#"{"name":"p","spring":1e308,"damper":3000}"#, ""),
    );
    let doc = json(&["norms", &spring, "--json"]);
    let warnings = doc["warnings"].to_string();
    assert!(
        warnings.contains("floating-point range")
            && !warnings.contains("not asymptotically stable"),
        "{warnings}"
    );
    // an inertance of 1e300 kg: Routh's test cannot decide, and says so
    let heavy = write(
        dir.path(),
        "heavy.json",
        &min_with(
            r#"{"name":"p","spring":50000,"damper":3000,"inerter":{"inertance":1e300}}"#,
            "",
        ),
    );
    let warnings = json(&["norms", &heavy, "--json"])["warnings"].to_string();
    assert!(
        warnings.contains("not computed") && !warnings.contains("not asymptotically stable"),
        "{warnings}"
    );
    // order above the H2 solver's limit: not computed, not "unbounded"
    let branches: Vec<String> = (0..14)
        .map(|i| {
            format!(
                r#"{{"series":[{{"spring":{}}},{{"damper":{}}}]}}"#,
                1e4 + 1e3 * i as f64,
                500 + 100 * i
            )
        })
        .collect();
    let high = write(
        dir.path(),
        "high.json",
        &min_with(
            &format!(
                r#"{{"name":"n","network":{{"parallel":[{{"spring":30000}},{}]}}}}"#,
                branches.join(",")
            ),
            "",
        ),
    );
    let doc = json(&["norms", &high, "--json"]);
    let warnings = doc["warnings"].to_string();
    assert!(
        warnings.contains("not computed") && !warnings.contains("comfort is unbounded"),
        "{warnings}"
    );
}

/// `bode` streams: 1001 designs × 10⁶ frequencies (about 150 GB of CSV)
/// start at once and hold about one block of rows in memory, however much
/// has been written (it held every response and was refused above 4·10⁶).
#[test]
fn bode_memory_stays_bounded_whatever_the_grid() {
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let designs: Vec<String> = (0..1001)
        .map(|i| format!(r#"{{"name":"d{i}","spring":50000,"damper":3000}}"#))
        .collect();
    let many = write(dir.path(), "many.json", &min_with(&designs.join(","), ""));
    let mut child = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(["bode", &many, "--csv", "--points", "1000000"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut buf = vec![0u8; 1 << 20];
    let (mut read, mut rows) = (0usize, 0usize);
    while read < 300 << 20 {
        let n = stdout.read(&mut buf).unwrap();
        assert!(n > 0, "bode stopped after {read} bytes");
        rows += buf[..n].iter().filter(|&&b| b == b'\n').count();
        read += n;
    }
    let status = std::fs::read_to_string(format!("/proc/{}/status", child.id())).unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    let peak_kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap();
    // 300 MB written (over a million rows of six outputs): memory is the
    // spec, the transfer functions and two blocks of rows
    assert!(rows > 1_000_000, "{rows} rows");
    assert!(
        peak_kb < 100_000,
        "peak memory {peak_kb} kB after {read} bytes"
    );
}

#[test]
fn resources_are_bounded_before_anything_is_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let seed = spec("paper-2022.json");
    let out = dir.path().join("g.csv").display().to_string();
    for pitch in ["0.01:0.04:4294967296", "0.01:0.04:18446744073709551615"] {
        let run = isd(&sweep_args(&seed, pitch, &out));
        assert_eq!(run.status.code(), Some(2), "{pitch}: {}", stderr(&run));
    }
    let run = isd(&[
        "sweep",
        &seed,
        "--design",
        "ball-screw",
        "--pitch",
        "0.01:0.04:1000000",
        "--mass",
        "0.5:2:1000000",
        "--out",
        &out,
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(stderr(&run).contains("--force"), "{}", stderr(&run));
    assert!(!Path::new(&out).exists());
    let run = isd(&[
        "pareto",
        &seed,
        "--design",
        "passive",
        "--inertance",
        "0:500",
        "--objectives",
        "comfort_iso2631,tyre_load",
        "--points",
        "100000",
    ]);
    assert_eq!(run.status.code(), Some(2));
    // 10⁵ designs validate in O(n), and a message lists a bounded number of them
    let designs: Vec<String> = (0..100_000)
        .map(|i| format!(r#"{{"name":"d{i}","spring":50000,"damper":3000}}"#))
        .collect();
    let big = write(dir.path(), "big.json", &min_with(&designs.join(","), ""));
    let run = isd(&[
        "optimise",
        &big,
        "--design",
        "missing",
        "--inertance",
        "0:100",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr(&run).len() < 1000 && stderr(&run).contains("99988 more"),
        "{}",
        stderr(&run)
    );
    // a network far beyond any layout is refused by its path, not built
    let branches: Vec<String> = (0..20_000)
        .map(|_| r#"{"series":[{"spring":1000},{"damper":100}]}"#.to_string())
        .collect();
    let huge = write(
        dir.path(),
        "huge.json",
        &min_with(
            &format!(
                r#"{{"name":"n","network":{{"parallel":[{{"spring":30000}},{}]}}}}"#,
                branches.join(",")
            ),
            "",
        ),
    );
    let run = isd(&["tf", &huge]);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr(&run).contains("designs[0].network") && stderr(&run).contains("at most"),
        "{}",
        stderr(&run)
    );
}

#[test]
fn requests_that_used_to_panic_end_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let min = write(dir.path(), "min.json", MIN);
    // measures of different H2 denominators in one problem
    let with_limit = |constraint: &str| {
        isd(&[
            "optimise",
            &min,
            "--design",
            "passive",
            "--objective",
            "tyre_load",
            "--inertance",
            "0:250",
            "--constraint",
            constraint,
        ])
    };
    let run = with_limit("comfort_iso2631<=2");
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(String::from_utf8_lossy(&run.stdout).contains("certified"));
    let impossible = with_limit("comfort_iso2631<=0.5");
    assert_eq!(impossible.status.code(), Some(2), "{}", stderr(&impossible));
    assert!(!stderr(&impossible).contains("panicked"));
    assert!(stderr(&impossible).contains("no design within the bounds meets the constraints"));
}

#[test]
#[cfg(unix)]
fn endless_or_binary_spec_files_are_refused_with_bounded_memory() {
    let out = isd(&["norms", "/dev/zero"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("/dev/zero") && stderr(&out).contains("MiB"),
        "{}",
        stderr(&out)
    );
    let dir = tempfile::tempdir().unwrap();
    let binary = dir.path().join("b.json");
    std::fs::write(&binary, [0x7b, 0xff, 0xfe, 0x7d]).unwrap();
    let out = isd(&["norms", binary.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("UTF-8"), "{}", stderr(&out));
}

/// A small tmpfs, mounted for the test where the machine lets it (root in a
/// sandbox that permits mounts, as here and in CI); unmounted on drop.
struct SmallDisk(tempfile::TempDir);

impl SmallDisk {
    fn mount(size: &str) -> Option<Self> {
        let dir = tempfile::tempdir().ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ok.then_some(SmallDisk(dir))
    }

    /// Fills the disk until `left` KiB remain.
    fn fill(&self, left: u64) {
        let out = Command::new("df")
            .args(["--output=avail", "-k"])
            .arg(self.0.path())
            .output()
            .unwrap();
        let avail: u64 = String::from_utf8_lossy(&out.stdout)
            .lines()
            .last()
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        let bytes = vec![0u8; (avail.saturating_sub(left) * 1024) as usize];
        let n = std::fs::read_dir(self.0.path()).map_or(0, |d| d.count());
        let _ = std::fs::write(self.0.path().join(format!("filler-{n}")), bytes);
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.0.path()).status();
    }
}

#[test]
fn a_full_disk_leaves_the_previous_files_as_they_were() {
    let Some(disk) = SmallDisk::mount("5m") else {
        eprintln!("skipped: this machine does not let the test mount a tmpfs");
        return;
    };
    let dir = disk.0.path();
    let report = dir.join("r");
    let first = isd(&[
        "report",
        &spec("example-car.json"),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert!(first.status.success(), "{}", stderr(&first));
    let before: Vec<(std::path::PathBuf, Vec<u8>)> = std::fs::read_dir(&report)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    let grid = dir.join("grid.csv");
    std::fs::write(&grid, "previous\n").unwrap();
    disk.fill(300);
    // a larger report does not fit: nothing of it is written, the old one stays
    let second = isd(&[
        "report",
        &spec("paper-2022.json"),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert_eq!(second.status.code(), Some(1), "{}", stderr(&second));
    assert!(
        stderr(&second).contains("No space left"),
        "{}",
        stderr(&second)
    );
    for (p, bytes) in &before {
        assert_eq!(
            &std::fs::read(p).unwrap(),
            bytes,
            "{} is as it was",
            p.display()
        );
    }
    assert_eq!(std::fs::read_dir(&report).unwrap().count(), before.len());
    assert!(temporaries(&report).is_empty());
    // a sweep that does not fit leaves the previous file
    let run = isd(&sweep_args(
        &spec("paper-2022.json"),
        "0.005:0.04:2000",
        grid.to_str().unwrap(),
    )
    .into_iter()
    .chain(["--force"])
    .collect::<Vec<_>>());
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert_eq!(std::fs::read_to_string(&grid).unwrap(), "previous\n");
    assert!(temporaries(dir).is_empty(), "{:?}", temporaries(dir));
    // and a document to stdout on the full disk fails loudly
    disk.fill(0);
    let file = std::fs::File::create(dir.join("tf.json")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(["tf", &spec("paper-2022.json"), "--json"])
        .stdout(file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
}

/// A FIFO output with no reader, or a reader that stops reading, never holds
/// the command: SIGTERM, SIGINT and SIGHUP end it at once (they used to be
/// caught and ignored while open() waited), and the FIFO stays a FIFO.
#[test]
#[cfg(unix)]
fn a_fifo_nobody_reads_never_holds_a_command() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.csv");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let seed = spec("paper-2022.json");
    let path = fifo.display().to_string();
    let commands: [Vec<&str>; 2] = [
        sweep_args(&seed, "0.01:0.04:5", &path),
        vec![
            "optimise",
            &seed,
            "--design",
            "isd",
            "--objective",
            "tyre_load",
            "--inertance",
            "1:100",
            "--save-spec",
            &path,
        ],
    ];
    for (args, (signal, status)) in commands
        .iter()
        .flat_map(|a| [("-TERM", 143), ("-INT", 130), ("-HUP", 129)].map(|s| (a, s)))
    {
        let mut child = Command::new(env!("CARGO_BIN_EXE_isd"))
            .args(args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // long enough to be blocked in open(), whatever the machine
        std::thread::sleep(std::time::Duration::from_millis(700));
        let sent = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let start = std::time::Instant::now();
        let ended = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if start.elapsed() > std::time::Duration::from_secs(10) {
                child.kill().unwrap();
                break None;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        use std::os::unix::process::ExitStatusExt;
        let ended = ended.unwrap_or_else(|| panic!("{args:?} ignored {signal}"));
        // killed by the signal's default action, as the shell reports 128 + it
        assert_eq!(
            ended.signal().map(|s| 128 + s),
            Some(status),
            "{args:?}: {ended:?}"
        );
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
}

/// Outputs named in ways that cannot be what the user meant are refused with
/// exit 2 and what to do, never a file created or "File exists": a file path
/// ending in `/`, a report folder that is a file or a dangling link, a FIFO
/// inside a report folder (which would be replaced by a regular file).
#[test]
#[cfg(unix)]
fn outputs_that_cannot_be_meant_are_refused_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let seed = spec("paper-2022.json");
    let at = |name: &str| dir.path().join(name).display().to_string();
    let slash = format!("{}/", at("newdir"));
    let run = isd(&sweep_args(&seed, "0.01:0.04:5", &slash));
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("ends in / but is no folder"),
        "{}",
        stderr(&run)
    );
    assert!(!dir.path().join("newdir").exists());
    let file = write(dir.path(), "afile", "mine\n");
    std::os::unix::fs::symlink(at("nowhere"), at("dangling")).unwrap();
    std::fs::create_dir(at("folder")).unwrap();
    assert!(
        Command::new("mkfifo")
            .arg(at("folder/report.md"))
            .status()
            .unwrap()
            .success()
    );
    for (out, says) in [
        (file.clone(), "is a file, not a folder"),
        (format!("{file}/"), "is a file, not a folder"),
        (at("dangling"), "symbolic link to a missing folder"),
        (at("folder"), "report.md is a FIFO"),
    ] {
        let run = isd(&["report", &seed, "--out", &out]);
        assert_eq!(run.status.code(), Some(2), "{out}: {}", stderr(&run));
        assert!(stderr(&run).contains(says), "{out}: {}", stderr(&run));
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine\n");
    assert!(
        std::fs::symlink_metadata(at("dangling"))
            .unwrap()
            .is_symlink()
    );
    assert_eq!(std::fs::read_dir(at("folder")).unwrap().count(), 1);
}

/// A temporary left by a killed run (unlocked, older than the command) is
/// removed when the same target is written next, and said; one a live
/// writer holds, or a user's file that only looks like one, is left alone.
#[test]
#[cfg(unix)]
fn stale_temporaries_of_a_killed_run_are_removed_and_said() {
    let dir = tempfile::tempdir().unwrap();
    let seed = spec("paper-2022.json");
    let stale = write(dir.path(), ".grid.csv.Ab3dEf.partial", "left\n");
    let alike = write(dir.path(), ".grid.csv.longer-name.partial", "mine\n");
    // six characters, but not what tempfile names: a user's
    let odd = write(dir.path(), ".grid.csv.ab-d_f.partial", "mine\n");
    let held = write(dir.path(), ".grid.csv.Zz9yXw.partial", "live\n");
    let lock = std::fs::File::open(&held).unwrap();
    hold_lock(&lock);
    std::thread::sleep(std::time::Duration::from_millis(20));
    let run = isd(&sweep_args(
        &seed,
        "0.01:0.04:5",
        &dir.path().join("grid.csv").display().to_string(),
    ));
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(!Path::new(&stale).exists());
    assert!(
        stderr(&run).contains(".grid.csv.Ab3dEf.partial, a temporary an earlier run left"),
        "{}",
        stderr(&run)
    );
    assert_eq!(std::fs::read_to_string(&alike).unwrap(), "mine\n");
    assert_eq!(std::fs::read_to_string(&odd).unwrap(), "mine\n");
    assert_eq!(std::fs::read_to_string(&held).unwrap(), "live\n");
    drop(lock);
}

/// An exclusive advisory lock on `file`, as a live writer holds on its temporary.
#[cfg(unix)]
fn hold_lock(file: &std::fs::File) {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a descriptor this test owns.
    assert_eq!(
        unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) },
        0
    );
}

/// Reports of two specs written into one folder at the same time, twenty
/// times (without the folder's lock, about one in three mixed): the folder
/// ends as one run's whole output (report.md, report.json and every figure
/// they name from the same spec), byte for byte as that spec's report alone.
#[test]
#[cfg(unix)]
fn concurrent_reports_into_one_folder_never_mix() {
    let dir = tempfile::tempdir().unwrap();
    // two specs alike but for their damping: the same work, the same file
    // names (76 of them), so the two runs' renames overlap
    let specs = [3000, 3100].map(|c| {
        let designs: Vec<String> = (1..=12)
            .map(|i| {
                format!(
                    r#"{{"name":"d{i}","spring":50000,"damper":{c},"inerter":{{"inertance":{}}}}}"#,
                    5 * i
                )
            })
            .collect();
        write(
            dir.path(),
            &format!("spec{c}.json"),
            &min_with(&designs.join(","), ""),
        )
    });
    let alone: Vec<_> = specs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let out = dir.path().join(format!("alone{i}"));
            let run = isd(&["report", s, "--out", out.to_str().unwrap()]);
            assert!(run.status.success(), "{}", stderr(&run));
            out
        })
        .collect();
    let shared = dir.path().join("shared");
    for _ in 0..20 {
        let runs: Vec<_> = specs
            .iter()
            .map(|s| {
                Command::new(env!("CARGO_BIN_EXE_isd"))
                    .args(["report", s, "--out", shared.to_str().unwrap()])
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::null())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for mut r in runs {
            assert!(r.wait().unwrap().success());
        }
        let md = std::fs::read(shared.join("report.md")).unwrap();
        let whose = alone
            .iter()
            .find(|a| std::fs::read(a.join("report.md")).unwrap() == md)
            .expect("report.md is one spec's");
        for entry in std::fs::read_dir(whose).unwrap() {
            let name = entry.unwrap().file_name();
            let same = std::fs::read(shared.join(&name)).unwrap()
                == std::fs::read(whose.join(&name)).unwrap();
            assert!(same, "{name:?} is from the run report.md is from");
        }
    }
}

/// Design names with ESC sequences (a terminal's title), a bidi override,
/// new lines, tabs and C1 controls reach no terminal raw: text output and
/// messages show them as escapes (`\u{1b}`) and every table row stays one
/// line; report.md shows bidi overrides as escapes too; JSON keeps the names
/// exactly as the spec spells them.
#[test]
fn control_and_bidi_characters_in_names_never_reach_a_terminal_raw() {
    let dir = tempfile::tempdir().unwrap();
    let names = [
        "evil\u{1b}]0;pwned\u{7}",
        "rev\u{202e}txt.exe",
        "new\nline",
        "tab\tbed\u{9b}",
        "ok",
    ];
    let designs: Vec<String> = names
        .iter()
        .map(|n| {
            format!(
                r#"{{"name":{},"spring":50000,"damper":3000}}"#,
                serde_json::to_string(n).unwrap()
            )
        })
        .collect();
    let path = write(dir.path(), "names.json", &min_with(&designs.join(","), ""));
    let raw = |text: &str| {
        text.chars()
            .any(|c| (c.is_control() && c != '\n') || ('\u{202a}'..='\u{202e}').contains(&c))
    };
    for command in [
        &["norms"][..],
        &["step"],
        &["tf"],
        &["bode", "--points", "3"],
        &["psd", "--points", "3"],
        &["layouts", "--objective", "tyre_load"],
        &["simulate", "--road", "bump:height=0.05,length=0.5"],
        &["optimise", "--design", "new\nline", "--damper", "1000:5000"],
    ] {
        let mut args = vec![command[0], path.as_str()];
        args.extend_from_slice(&command[1..]);
        let run = isd(&args);
        assert!(run.status.success(), "{command:?}: {}", stderr(&run));
        let (out, err) = (String::from_utf8_lossy(&run.stdout), stderr(&run));
        assert!(!raw(&out) && !raw(&err), "{command:?}: {out:?} {err:?}");
        if ["norms", "step", "simulate", "bode", "psd"].contains(&command[0]) {
            for n in [
                "evil\\u{1b}]0;pwned\\u{7}",
                "rev\\u{202e}txt.exe",
                "new\\u{a}line",
                "tab\\u{9}bed\\u{9b}",
            ] {
                assert!(
                    out.lines().any(|l| l.starts_with(n)),
                    "{command:?}: {n} on its own row\n{out}"
                );
            }
        }
    }
    let doc = json(&["norms", &path, "--json"]);
    let shown: Vec<&str> = doc["designs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert_eq!(shown, names, "JSON keeps the names");
    // isd's own messages, and the argument parser's, which echo arguments
    for args in [
        &[
            "optimise",
            &path,
            "--design",
            "no\u{1b}[2J",
            "--damper",
            "1:2",
        ][..],
        &["optimise", &path, "--objective", "X\u{202e}\u{7}Y"],
        &["no\u{1b}]0;t\u{7}such-command"],
    ] {
        let refused = isd(args);
        assert_eq!(refused.status.code(), Some(2), "{args:?}");
        assert!(!raw(&stderr(&refused)), "{:?}", stderr(&refused));
    }
    let out = dir.path().join("report");
    let run = isd(&["report", &path, "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(!raw(&String::from_utf8_lossy(&run.stdout)));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        !raw(&md.replace('\n', "")),
        "report.md has no raw control or bidi character"
    );
    assert!(md.contains("rev\\u{202e}txt.exe"));
}
