//! Running Debian's `dieharder` on a stream (raw words on its standard input, generator 200)
//! and reading its verdicts.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use crate::hashes::CellHash;
use crate::streams::{Bits, Stream};

/// One dieharder verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verdict {
    /// The p-value is unremarkable.
    Passed,
    /// The p-value is borderline (dieharder's default: below 0.005 or above 0.995).
    Weak,
    /// The p-value is extreme (below 1e-6 or above 1 - 1e-6).
    Failed,
}

/// The verdict of one test (and one of its parameter settings).
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The test's name, with its `ntup` setting where it has several.
    pub test: String,
    /// Its p-value.
    pub p: f64,
    /// What dieharder concluded.
    pub verdict: Verdict,
}

/// Whether `dieharder` can be run.
#[must_use]
pub fn available() -> bool {
    Command::new("dieharder")
        .arg("-l")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Which dieharder tests to run.
#[derive(Clone, Copy, Debug)]
pub enum Tests<'a> {
    /// These, by their `-d` numbers.
    Some(&'a [u32]),
    /// The whole battery (`-a`): hours per stream.
    All,
}

/// Runs `tests` on `stream` under `hash` (its words' `bits`), feeding words until dieharder
/// has what it needs.
pub fn run(hash: CellHash, stream: Stream, bits: Bits, tests: Tests<'_>) -> std::io::Result<Vec<Outcome>> {
    let runs: Vec<Vec<String>> = match tests {
        Tests::Some(numbers) => numbers.iter().map(|n| vec!["-d".into(), n.to_string()]).collect(),
        Tests::All => vec![vec!["-a".into()]],
    };
    let mut outcomes = Vec::new();
    for which in runs {
        let mut child = Command::new("dieharder")
            .args(["-g", "200"])
            .args(&which)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()?;
        let mut stdin = child.stdin.take().expect("piped");
        // Feed from another thread until dieharder stops reading.
        let feeder = std::thread::spawn(move || {
            let mut from = 0u32;
            while stream.write(hash, (from, 1 << 20), bits, &mut stdin).is_ok() {
                from = from.wrapping_add(1 << 20);
            }
        });
        let stdout = child.stdout.take().expect("piped");
        for line in BufReader::new(stdout).lines() {
            if let Some(o) = parse(&line?) {
                outcomes.push(o);
            }
        }
        child.wait()?;
        let _ = feeder.join();
    }
    Ok(outcomes)
}

/// One result line: `name | ntup | tsamples | psamples | p-value | Assessment`.
fn parse(line: &str) -> Option<Outcome> {
    let cells: Vec<&str> = line.split('|').map(str::trim).collect();
    if cells.len() < 6 {
        return None;
    }
    let verdict = match cells[5] {
        "PASSED" => Verdict::Passed,
        "WEAK" => Verdict::Weak,
        "FAILED" => Verdict::Failed,
        _ => return None,
    };
    let p = cells[4].parse().ok()?;
    let test =
        if cells[1] == "0" { cells[0].to_string() } else { format!("{} (ntup {})", cells[0], cells[1]) };
    Some(Outcome { test, p, verdict })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn result_lines_are_read() {
        let o = parse("   diehard_birthdays|   0|       100|     100|0.59134046|  PASSED  ").unwrap();
        assert_eq!((o.test.as_str(), o.verdict), ("diehard_birthdays", Verdict::Passed));
        assert!((o.p - 0.591_340_46).abs() < 1e-9);
        let o = parse("     sts_serial|   3|    100000|     100|0.00000000|  FAILED  ").unwrap();
        assert_eq!((o.test.as_str(), o.verdict), ("sts_serial (ntup 3)", Verdict::Failed));
        assert!(parse("#=====#").is_none());
        assert!(parse("   test_name   |ntup| tsamples |psamples|  p-value |Assessment").is_none());
    }
}
