//! Command-line handling shared by the examples: parse flags, or explain a bad one in one line.

use std::process::ExitCode;

/// Parses the command line into `T`. `--help` and `--version` print and exit 0; a bad flag
/// prints its one-line reason and exits 2. Either way the caller returns the code.
pub fn parse<T: clap::Parser>() -> Result<T, ExitCode> {
    match T::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e) if !e.use_stderr() => {
            print!("{e}");
            Err(ExitCode::SUCCESS)
        }
        Err(e) => {
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("bad arguments");
            eprintln!("{} (see --help)", first.trim());
            Err(ExitCode::from(2))
        }
    }
}
