//! Any command line (NUL-separated arguments): clap's parsing and isd's own
//! argument checks never panic. The cheap commands run on the seed spec.
#![no_main]
use clap::Parser;
use libfuzzer_sys::fuzz_target;

const SPEC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../specs/smith-wang-2004.json");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut args: Vec<&str> = vec!["isd"];
    args.extend(text.split('\0').take(16).map(|a| if a == "SPEC" { SPEC } else { a }));
    let Ok(cli) = isd_cli::Cli::try_parse_from(&args) else { return };
    // Commands that write files or run optimisations are parsed only.
    if matches!(args.get(1), Some(&("norms" | "step" | "tf" | "bode" | "schema"))) {
        let _ = isd_cli::run(cli);
    }
});
