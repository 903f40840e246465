//! End-to-end tests of the `isd` binary, one file per command (ripgrep's
//! layout: this file is only the index; shared fixtures are in `util`).

mod bode;
mod hostile;
mod init;
mod large;
mod layouts;
mod limit;
mod network;
mod norms;
mod optimise;
mod pareto;
mod psd;
mod readme;
mod report;
mod simulate;
mod spec;
mod step;
mod sweep;
mod tf;
mod util;
