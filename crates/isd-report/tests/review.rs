//! The design-review report of the seed paper: its files and links.

use std::path::PathBuf;

fn seed() -> isd_spec::Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../specs/paper-2022.json");
    isd_spec::load(&path).expect("the seed spec loads")
}

#[test]
fn every_figure_in_the_markdown_is_a_file_of_the_report() {
    let r = isd_report::report(&seed());
    let md = &r.files.iter().find(|f| f.0 == "report.md").unwrap().1;
    for p in &r.doc.plots {
        assert!(
            md.contains(&format!("]({})", p.file)),
            "{} not referenced",
            p.file
        );
        let svg = &r.files.iter().find(|f| f.0 == p.file).unwrap().1;
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    }
    // A bode, a spectra and a step figure per non-reference design, the
    // bode and step of every design, and the two sweeps.
    assert_eq!(r.doc.plots.len(), 3 * (r.doc.designs.len() - 1) + 2 + 2);
}
