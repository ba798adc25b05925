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
            eprintln!("{} (see --help)", one_line(&e.to_string()));
            Err(ExitCode::from(2))
        }
    }
}

/// clap's message in one line: what it says before its usage block, with lists (such as the
/// missing required arguments) joined by commas.
fn one_line(text: &str) -> String {
    let mut parts = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty());
    let mut line = parts.next().unwrap_or("bad arguments").to_string();
    for (k, part) in parts.enumerate() {
        line.push_str(if k == 0 { " " } else { ", " });
        line.push_str(part);
    }
    line
}

/// A command-line program's whole `main`: parses `T`, then runs `run`; exit 0, or 1 with the
/// error printed (2 for a usage error, from [`parse`]).
pub fn main<T: clap::Parser>(run: impl FnOnce(&T) -> Result<(), String>) -> ExitCode {
    let cli = match parse::<T>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Parses `WIDTHxHEIGHT` into a checked size (`--size` of every example).
pub fn parse_size(s: &str) -> Result<frameless::Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{v}' is not a whole number"))
    };
    frameless::Size::new(parse(w)?, parse(h)?).map_err(|e| e.to_string())
}

/// The median of `times` in milliseconds (`times` not empty): the benchmarks' statistic.
pub fn median_ms(times: &[std::time::Duration]) -> f64 {
    let ms: Vec<f64> = times.iter().map(|t| t.as_secs_f64() * 1e3).collect();
    median(&ms)
}

/// The median of `values` (the upper one of an even count); the benchmarks quote medians, as
/// timings here are noisy.
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// `a / b` in words: "2.00x faster" when `b` took less time than `a`, "1.25x slower" when more.
pub fn speed_ratio(a_ms: f64, b_ms: f64) -> String {
    if b_ms <= a_ms {
        format!("{:.2}x faster", a_ms / b_ms)
    } else {
        format!("{:.2}x slower", b_ms / a_ms)
    }
}
