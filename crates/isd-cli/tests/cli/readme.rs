//! Every `$ isd …` example in the README, run and compared with what the
//! README shows, so that the documentation cannot drift from the tool.
//!
//! A fenced block whose first line is `$ isd …` holds commands (a trailing
//! `\` continues one on the next line) each followed by its output: stdout,
//! then stderr. In the shown output a line `...` stands for any number of
//! lines, and `...` within a line for any text. Commands run in a scratch
//! folder holding `specs/` (the repository's) and the README's example
//! inputs (`crates/isd-cli/tests/fixtures/`), so files they write stay there.

use crate::util::*;

/// One example: where it is, the command's words, the output shown.
struct Example {
    line: usize,
    words: Vec<String>,
    shown: Vec<String>,
}

fn examples(readme: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let mut lines = readme.lines().enumerate().peekable();
    while let Some((_, l)) = lines.next() {
        if !l.starts_with("```") {
            continue;
        }
        let mut block: Vec<(usize, &str)> = Vec::new();
        for (n, l) in lines.by_ref() {
            if l.starts_with("```") {
                break;
            }
            block.push((n + 1, l));
        }
        if !block.first().is_some_and(|(_, l)| l.starts_with("$ isd ")) {
            continue;
        }
        let mut i = 0;
        while i < block.len() {
            let (line, first) = block[i];
            let mut command = first.trim_start_matches("$ ").to_string();
            while command.ends_with('\\') {
                command.pop();
                i += 1;
                command.push_str(block[i].1.trim());
            }
            i += 1;
            let mut shown = Vec::new();
            while i < block.len() && !block[i].1.starts_with("$ ") {
                shown.push(block[i].1.to_string());
                i += 1;
            }
            out.push(Example {
                line,
                words: shell_words(&command),
                shown,
            });
        }
    }
    out
}

/// The words of a command line: spaces separate, single quotes group.
fn shell_words(command: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut quoted = false;
    for c in command.chars() {
        match c {
            '\'' => quoted = !quoted,
            ' ' if !quoted => {
                if !word.is_empty() {
                    words.push(std::mem::take(&mut word));
                }
            }
            c => word.push(c),
        }
    }
    if !word.is_empty() {
        words.push(word);
    }
    words
}

/// `line` against a shown line whose `...` stand for any text.
fn line_matches(shown: &str, line: &str) -> bool {
    let parts: Vec<&str> = shown.split("...").collect();
    if parts.len() == 1 {
        return shown == line;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !line.starts_with(first) || !line[first.len()..].ends_with(last) {
        return false;
    }
    let mut rest = &line[first.len()..line.len() - last.len()];
    for p in &parts[1..parts.len() - 1] {
        match rest.find(p) {
            Some(k) => rest = &rest[k + p.len()..],
            None => return false,
        }
    }
    true
}

/// The whole output against the shown lines, `...` lines standing for any number.
fn output_matches(shown: &[String], actual: &[&str]) -> bool {
    match shown.split_first() {
        None => actual.is_empty(),
        Some((s, rest)) if s.trim() == "..." => {
            (0..=actual.len()).any(|k| output_matches(rest, &actual[k..]))
        }
        Some((s, rest)) => actual
            .split_first()
            .is_some_and(|(a, more)| line_matches(s, a) && output_matches(rest, more)),
    }
}

#[test]
fn every_readme_example_prints_what_the_readme_shows() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let examples = examples(&readme);
    assert!(examples.len() >= 20, "found {} examples", examples.len());
    run_examples("README", &examples);
}

/// Every `$ isd …` example of every page in `docs/`, as the README's.
#[test]
fn every_docs_example_prints_what_the_page_shows() {
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    assert!(!pages.is_empty());
    for page in pages {
        let text = std::fs::read_to_string(&page).unwrap();
        let name = page.file_name().unwrap().to_string_lossy().into_owned();
        run_examples(&format!("docs/{name}"), &examples(&text));
    }
}

/// Runs `examples` of the page `page`; fails listing every one that differs.
fn run_examples(page: &str, examples: &[Example]) {
    let scratch = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(root().join("specs"), scratch.path().join("specs")).unwrap();
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    for entry in std::fs::read_dir(&fixtures).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), scratch.path().join(entry.file_name())).unwrap();
    }
    let mut failures = Vec::new();
    for e in examples {
        let text = match e.words[0].as_str() {
            "isd" => {
                let out = Command::new(env!("CARGO_BIN_EXE_isd"))
                    .args(&e.words[1..])
                    .current_dir(scratch.path())
                    .output()
                    .unwrap();
                String::from_utf8_lossy(&out.stdout).into_owned()
                    + &String::from_utf8_lossy(&out.stderr)
            }
            // `head -N FILE`, to show the start of a file an example wrote
            "head" => {
                let n: usize = e.words[1].trim_start_matches('-').parse().unwrap();
                let file =
                    std::fs::read_to_string(scratch.path().join(&e.words[2])).unwrap_or_default();
                file.lines().take(n).map(|l| format!("{l}\n")).collect()
            }
            other => panic!(
                "{page} line {}: {other} is not a command the examples may use",
                e.line
            ),
        };
        let actual: Vec<&str> = text.lines().collect();
        if !output_matches(&e.shown, &actual) {
            failures.push(format!(
                "{page} line {}: `{}` printed:\n{}\n--- the page shows:\n{}\n",
                e.line,
                e.words.join(" "),
                text.trim_end(),
                e.shown.join("\n")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} examples differ:\n\n{}",
        failures.len(),
        examples.len(),
        failures.join("\n")
    );
}

#[test]
fn the_matcher_elides_only_where_told() {
    assert!(line_matches("a ... c", "a b c"));
    assert!(!line_matches("a ... c", "a b d"));
    assert!(line_matches("x...", "xyz"));
    let shown = ["first".to_string(), "...".to_string(), "last".to_string()];
    assert!(output_matches(&shown, &["first", "1", "2", "last"]));
    assert!(!output_matches(&shown, &["first", "1", "2"]));
    assert!(!output_matches(&["only".to_string()], &["only", "more"]));
    assert_eq!(shell_words("isd a 'b c' d"), ["isd", "a", "b c", "d"]);
}

/// The README's "Using the crates" block is the example program
/// `crates/isd-tf/examples/quarter_car.rs` (built by `cargo test`): its
/// `use` line and the body of `main` up to the printing, dedented.
#[test]
fn the_library_snippet_is_the_example_program() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section = &readme[readme.find("## Using the crates").unwrap()..];
    let start = section.find("```rust\n").unwrap() + "```rust\n".len();
    let shown = &section[start..start + section[start..].find("```").unwrap()];
    let example =
        std::fs::read_to_string(root().join("crates/isd-tf/examples/quarter_car.rs")).unwrap();
    let uses = &example[example.find("use isd_tf::").unwrap()..];
    let uses = &uses[..uses.find(";\n").unwrap() + 2];
    let body = &example[example.find("fn main() {\n").unwrap() + "fn main() {\n".len()..];
    let body = &body[..body.find("    println!(").unwrap()];
    let dedented: String = body
        .lines()
        .map(|l| format!("{}\n", l.strip_prefix("    ").unwrap_or(l)))
        .collect();
    assert_eq!(shown, format!("{uses}{dedented}"));
}
