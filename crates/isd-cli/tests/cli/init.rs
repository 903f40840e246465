//! `isd init`: a starting spec for one's own car.

use crate::util::*;

#[test]
fn init_writes_a_valid_spec_and_never_replaces_a_file_unasked() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("my-car.json");
    let path = file.to_str().unwrap();
    let out = isd(&["init", path]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("isd report"));
    // the written spec is the example car, valid for every command
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        std::fs::read_to_string(spec("example-car.json")).unwrap()
    );
    assert!(
        json(&["norms", path, "--json"])["designs"]
            .as_array()
            .unwrap()
            .len()
            == 4
    );
    // an existing file is kept unless --force
    std::fs::write(&file, "mine").unwrap();
    let again = isd(&["init", path]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    assert!(isd(&["init", path, "--force"]).status.success());
    assert!(
        std::fs::read_to_string(&file)
            .unwrap()
            .contains("example-car")
    );
}
