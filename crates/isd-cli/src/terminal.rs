//! Text for a terminal: what a command prints as text (not JSON or CSV data)
//! and its messages on stderr pass through [`isd_report::printable`] line by
//! line, so a design name with ESC sequences, a bidi override or a control
//! character can neither command the terminal nor reorder what it shows.

use std::io::{self, Write};

/// A writer that escapes each complete line as [`isd_report::printable`]
/// does (the new lines kept), holding a partial line until it is complete
/// or [`Printable::finish`] is called.
pub struct Printable<'w> {
    out: &'w mut dyn Write,
    line: Vec<u8>,
}

impl<'w> Printable<'w> {
    pub fn new(out: &'w mut dyn Write) -> Self {
        Self {
            out,
            line: Vec::new(),
        }
    }

    fn emit(&mut self, bytes: &[u8]) -> io::Result<()> {
        // The commands print UTF-8; anything else is shown as U+FFFD.
        let text = String::from_utf8_lossy(bytes);
        self.out.write_all(isd_report::printable(&text).as_bytes())
    }

    /// Writes what is left of a last line without its new line.
    pub fn finish(mut self) -> io::Result<()> {
        let rest = std::mem::take(&mut self.line);
        self.emit(&rest)?;
        self.out.flush()
    }
}

impl Write for Printable<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut rest = buf;
        while let Some(end) = rest.iter().position(|&b| b == b'\n') {
            let (line, after) = rest.split_at(end);
            if self.line.is_empty() {
                self.emit(line)?;
            } else {
                self.line.extend_from_slice(line);
                let whole = std::mem::take(&mut self.line);
                self.emit(&whole)?;
            }
            self.out.write_all(b"\n")?;
            rest = &after[1..];
        }
        self.line.extend_from_slice(rest);
        Ok(buf.len())
    }

    /// Passes on the complete lines written so far (a partial line waits:
    /// escaping it in two parts could split a character).
    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_escaped_whole_however_they_are_split() {
        let text = "design \u{1b}]0;owned\u{7}  1.0\nname \u{202e}txt.exe\nlast \u{9f}";
        for cut in 0..text.len() {
            let mut out = Vec::new();
            let mut p = Printable::new(&mut out);
            p.write_all(&text.as_bytes()[..cut]).unwrap();
            p.flush().unwrap();
            p.write_all(&text.as_bytes()[cut..]).unwrap();
            p.finish().unwrap();
            assert_eq!(
                String::from_utf8(out).unwrap(),
                "design \\u{1b}]0;owned\\u{7}  1.0\nname \\u{202e}txt.exe\nlast \\u{9f}"
            );
        }
    }
}
