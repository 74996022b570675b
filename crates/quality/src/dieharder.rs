//! Running Debian's `dieharder` on a stream (raw words on its standard input, generator 200),
//! one test at a time, and keeping its verdicts in a [`Log`] so that the whole battery (hours
//! per stream) can be run in pieces.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write as _};
use std::path::PathBuf;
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

/// One dieharder run: a test by its `-d` number, and for the tests that take one, the tuple
/// size (`-n`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Run {
    /// The test's `-d` number.
    pub test: u32,
    /// Its `-n` setting, where the battery gives one.
    pub ntup: Option<u32>,
}

impl std::fmt::Display for Run {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.ntup {
            None => write!(f, "-d {}", self.test),
            Some(n) => write!(f, "-d {} -n {n}", self.test),
        }
    }
}

impl std::str::FromStr for Run {
    type Err = String;
    fn from_str(s: &str) -> Result<Run, String> {
        let bad = || format!("not a dieharder run: {s:?}");
        let words: Vec<&str> = s.split_whitespace().collect();
        let number = |w: &str| w.parse::<u32>().map_err(|_| bad());
        match words.as_slice() {
            ["-d", t] => Ok(Run { test: number(t)?, ntup: None }),
            ["-d", t, "-n", n] => Ok(Run { test: number(t)?, ntup: Some(number(n)?) }),
            _ => Err(bad()),
        }
    }
}

/// The runs of dieharder's whole battery, as `dieharder -a` makes them: every test
/// (`dieharder -l`) but 14 (`diehard_sums`, which dieharder itself marks "Do Not Use"), the
/// RGB bit distribution for tuples of 1 to 12 bits, the RGB minimum distance and permutation
/// tests for 2 to 5, and the lagged sums for lags 0 to 32.
#[must_use]
pub fn battery() -> Vec<Run> {
    let plain = |test| Run { test, ntup: None };
    let tuples = |test, n: std::ops::RangeInclusive<u32>| n.map(move |n| Run { test, ntup: Some(n) });
    let mut runs: Vec<Run> = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 100, 101, 102]
        .into_iter()
        .map(plain)
        .collect();
    runs.extend(tuples(200, 1..=12));
    runs.extend(tuples(201, 2..=5));
    runs.extend(tuples(202, 2..=5));
    // Lag 0 is rgb_lagged_sum's default: the run without `-n`.
    runs.push(plain(203));
    runs.extend(tuples(203, 1..=32));
    runs.extend([204, 205, 206, 207, 208, 209].map(plain));
    runs
}

/// The fast part of the battery (birthday spacings, ranks, bit streams, runs, the STS tests,
/// lagged sums without a lag and the DAB byte tests): about 1.5 minutes per hash and stream
/// here.
#[must_use]
pub fn quick() -> Vec<Run> {
    [0, 2, 3, 4, 8, 10, 13, 15, 100, 101, 102, 203, 205, 209].map(|test| Run { test, ntup: None }).to_vec()
}

/// Runs `run` on `stream` under `hash` (its words' `bits`), feeding words until dieharder has
/// what it needs, and returns dieharder's result lines.
pub fn run(hash: CellHash, stream: Stream, bits: Bits, run: Run) -> std::io::Result<Vec<String>> {
    let mut child = Command::new("dieharder")
        .args(["-g", "200"])
        .args(run.to_string().split_whitespace())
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
    let mut lines = Vec::new();
    for line in BufReader::new(stdout).lines() {
        let line = line?;
        if parse(&line).is_some() {
            lines.push(line);
        }
    }
    let status = child.wait()?;
    let _ = feeder.join();
    if lines.is_empty() {
        return Err(std::io::Error::other(format!("dieharder {run} gave no result ({status})")));
    }
    Ok(lines)
}

/// The results of one hash and stream, kept in a text file so that a long run can stop and
/// go on: each finished run is a line `-d N` (or `-d N -n T`) followed by dieharder's result
/// lines.
pub struct Log {
    path: PathBuf,
    done: BTreeMap<Run, Vec<Outcome>>,
}

impl Log {
    /// The log at `path`, with whatever it already holds (none if it does not exist).
    pub fn open(path: PathBuf) -> std::io::Result<Log> {
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(e) => return Err(e),
        };
        let mut done = BTreeMap::new();
        let mut current = None;
        for line in text.lines() {
            if line.starts_with("-d ") {
                let n: Run =
                    line.parse().map_err(|e| std::io::Error::other(format!("{}: {e}", path.display())))?;
                done.insert(n, Vec::new());
                current = Some(n);
            } else if let (Some(n), Some(o)) = (current, parse(line)) {
                done.get_mut(&n).expect("inserted").push(o);
            }
        }
        Ok(Log { path, done })
    }

    /// Whether run `n` has finished.
    #[must_use]
    pub fn has(&self, n: Run) -> bool {
        self.done.contains_key(&n)
    }

    /// Records run `n`'s result lines, appending them to the file.
    pub fn record(&mut self, n: Run, lines: &[String]) -> std::io::Result<()> {
        let mut f = std::fs::OpenOptions::new().create(true).append(true).open(&self.path)?;
        writeln!(f, "{n}")?;
        for l in lines {
            writeln!(f, "{}", l.trim())?;
        }
        self.done.insert(n, lines.iter().filter_map(|l| parse(l)).collect());
        Ok(())
    }

    /// The runs finished, in order.
    pub fn runs(&self) -> impl Iterator<Item = Run> + '_ {
        self.done.keys().copied()
    }

    /// Every verdict recorded, in test order.
    pub fn outcomes(&self) -> impl Iterator<Item = &Outcome> {
        self.done.values().flatten()
    }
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

    #[test]
    fn a_log_keeps_finished_tests_across_runs() {
        let dir = std::env::temp_dir().join(format!("worley-dieharder-log-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.txt");
        let _ = std::fs::remove_file(&path);
        let mut log = Log::open(path.clone()).unwrap();
        let (rank, serial, sums) =
            (Run { test: 3, ntup: None }, Run { test: 102, ntup: None }, Run { test: 203, ntup: Some(7) });
        assert!(!log.has(rank));
        let lines = ["   diehard_rank_6x8|   0|    100000|     100|0.00000010|  FAILED  ".to_string()];
        log.record(rank, &lines).unwrap();
        let two = [
            "     sts_serial|   1|    100000|     100|0.50000000|  PASSED  ".to_string(),
            "     sts_serial|   2|    100000|     100|0.99800000|   WEAK   ".to_string(),
        ];
        log.record(serial, &two).unwrap();
        log.record(sums, &["  rgb_lagged_sum|   7|   1000000|     100|0.30000000|  PASSED".to_string()])
            .unwrap();
        let again = Log::open(path.clone()).unwrap();
        assert!(again.has(rank) && again.has(serial) && again.has(sums));
        assert!(!again.has(Run { test: 203, ntup: Some(8) }));
        assert_eq!(again.runs().collect::<Vec<_>>(), [rank, serial, sums]);
        let verdicts: Vec<Verdict> = again.outcomes().map(|o| o.verdict).collect();
        assert_eq!(verdicts, [Verdict::Failed, Verdict::Passed, Verdict::Weak, Verdict::Passed]);
        std::fs::write(&path, "-d x\n").unwrap();
        assert!(Log::open(path).is_err());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn the_battery_is_what_dieharder_a_runs() {
        let runs = battery();
        assert_eq!(runs.len(), 79);
        assert!(!runs.iter().any(|r| r.test == 14), "diehard_sums is left out");
        assert_eq!(runs.iter().filter(|r| r.test == 203).count(), 33);
        assert!(quick().iter().all(|r| runs.contains(r)));
        for r in &runs {
            assert_eq!(r.to_string().parse::<Run>().unwrap(), *r);
        }
        assert!("-d".parse::<Run>().is_err() && "-d 2 -n".parse::<Run>().is_err());
    }
}
