//! Shared fixtures: the binary, the committed specs, temporary specs.

pub use serde_json::Value;
pub use std::path::PathBuf;
pub use std::process::{Command, Output};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn spec(name: &str) -> String {
    root().join("specs").join(name).display().to_string()
}

pub fn isd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(args)
        .output()
        .expect("isd runs")
}

/// `isd args` with `input` written to its standard input (a pipe, read
/// once), stdout and stderr captured.
pub fn isd_fed(args: &[&str], input: &[u8]) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("isd runs");
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().expect("isd ends")
}

pub fn json(args: &[&str]) -> Value {
    let out = isd(args);
    assert!(
        out.status.success(),
        "isd {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON document")
}

/// Writes `text` to a temporary spec file and runs `isd <command> FILE --json`.
pub fn with_spec(command: &str, text: &str) -> (Output, String) {
    let dir = std::env::temp_dir().join(format!("isd-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let path = dir.join(format!("spec-{k}.json"));
    std::fs::write(&path, text).unwrap();
    let p = path.display().to_string();
    (isd(&[command, &p, "--json"]), p)
}

pub const GOOD: &str = r#"{"name": "t",
  "vehicle": {"sprung_mass": 118.0, "unsprung_mass": 30.0, "tyre_stiffness": 200000.0},
  "designs": [
    {"name": "passive", "spring": 100000.0, "damper": 1000.0},
    {"name": "b", "spring": 100000.0, "damper": 1000.0, "inerter": {"pitch": 0.02, "flywheel_mass": 1.5, "flywheel_radius": 0.059}}]}"#;

pub fn expect_error(text: &str, needles: &[&str]) {
    for command in ["norms", "step", "bode", "tf"] {
        let (out, path) = with_spec(command, text);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{command}: exit status for {text}: {err}"
        );
        assert!(out.stdout.is_empty(), "nothing on stdout on error");
        assert!(err.contains(&path), "message names the file: {err}");
        for n in needles {
            assert!(err.contains(n), "message {err:?} should contain {n:?}");
        }
    }
}
