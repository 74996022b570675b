//! `worley-quality [OUT] [--quick]`: regenerates every table and plot of the noise-quality
//! study into `OUT` (default `docs/quality`): `README.md` and its PNGs. `--quick` takes fewer
//! samples, for a look in seconds.
//!
//! `worley-quality [OUT] --dieharder [--all] [--jobs N]` runs dieharder instead, on every hash
//! and stream, into `OUT/dieharder.md`: its 14 fast tests (about half an hour here), or with
//! `--all` the whole battery (many hours; the 14 fast tests on every stream first). `N` runs go
//! at once (default: one per core; each dieharder run is single-threaded). Each finished test
//! is kept in `OUT/dieharder/`, so a stopped run goes on where it stopped, and the table is
//! rewritten after every test.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Context;
use worley_cellular::oracle::Rng;
use worley_cellular::{Cellular, Poisson, Region};
use worley_quality::avalanche::{Avalanche, LATTICE_INPUTS, LATTICE_OUTPUTS};
use worley_quality::dieharder::{self, Log, Run, Verdict};
use worley_quality::distribution::{Moments, grid_simulation, measured, poisson_theory};
use worley_quality::exactness::curve;
use worley_quality::hashes::CellHash;
use worley_quality::isotropy::{ANGLE_BINS, borders, spectrum};
use worley_quality::plot::{Axes, Series, SeriesLabelPosition, bias_maps, lines};
use worley_quality::process::Process;
use worley_quality::speed;
use worley_quality::streams::{Bits, Stream, chi_square, chi_square_quantile};

struct Sizes {
    words: u32,
    trials: u32,
    samples: usize,
    images: usize,
    exactness: usize,
}

fn main() -> anyhow::Result<()> {
    // SAFETY: first thing in `main`, before any other thread starts.
    unsafe { worley_gpu::set_runtime_dir_if_missing() };
    const USAGE: &str = "usage: worley-quality [OUT] [--quick] | worley-quality [OUT] --dieharder [--all] [--jobs N]  (OUT defaults to docs/quality)";
    let (mut quick, mut run_dieharder, mut all, mut jobs, mut out) =
        (false, false, false, None, PathBuf::from("docs/quality"));
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--quick" => quick = true,
            "--dieharder" => run_dieharder = true,
            "--all" => all = true,
            "--jobs" => match args.next().and_then(|n| n.parse::<usize>().ok()).filter(|&n| n > 0) {
                Some(n) => jobs = Some(n),
                None => {
                    eprintln!("worley-quality: --jobs takes a whole number of runs, 1 or more\n{USAGE}");
                    std::process::exit(2);
                }
            },
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            flag if flag.starts_with('-') => {
                eprintln!("worley-quality: unknown option {flag}\n{USAGE}");
                std::process::exit(2);
            }
            dir => out = PathBuf::from(dir),
        }
    }
    if (all || jobs.is_some()) && !run_dieharder || quick && run_dieharder {
        eprintln!("worley-quality: --all and --jobs go with --dieharder, --quick without it\n{USAGE}");
        std::process::exit(2);
    }
    std::fs::create_dir_all(&out).with_context(|| format!("cannot make {}", out.display()))?;
    if run_dieharder {
        let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        return dieharder_tables(&out, &if all { dieharder::battery() } else { dieharder::quick() }, jobs);
    }
    let sizes = if quick {
        Sizes { words: 1 << 22, trials: 4_000, samples: 100_000, images: 2, exactness: 20_000 }
    } else {
        Sizes { words: 1 << 24, trials: 40_000, samples: 1_000_000, images: 8, exactness: 200_000 }
    };
    let mut md = String::new();
    writeln!(
        md,
        "# Noise quality\n\nMade by `cargo run --release -p worley-quality{}` on {} threads; every table and \
         plot here comes from that run.\n",
        if quick { " -- --quick" } else { "" },
        rayon::current_num_threads()
    )?;
    hashes(&mut md, &out, &sizes)?;
    if out.join("dieharder.md").exists() {
        writeln!(md, "The dieharder battery on every hash and stream is in [dieharder.md](dieharder.md).\n")?;
    }
    isotropy(&mut md, &out, &sizes)?;
    distributions(&mut md, &sizes)?;
    cost(&mut md)?;
    exactness(&mut md, &out, &sizes)?;
    std::fs::write(out.join("README.md"), md)?;
    println!("wrote {}", out.join("README.md").display());
    Ok(())
}

fn step(what: &str) -> Instant {
    eprintln!("{what}...");
    Instant::now()
}

fn hashes(md: &mut String, out: &Path, sizes: &Sizes) -> anyhow::Result<()> {
    let t = step("hashes: uniformity, avalanche, speed");
    let gpu = worley_gpu::Gpu::new().ok();
    writeln!(
        md,
        "## Hashes\n\nEach hash maps a cell `(x, y)` and a seed to 32 bits. Uniformity: chi-square of \
         the top 8 bits of {} words of each stream (255 degrees of freedom; a uniform source exceeds \
         {:.0} once in 30,000). Avalanche: the largest and mean |flip rate - 1/2| over the 96 x 32 \
         (input bit, output bit) pairs, and the largest from the low 20 bits of each input (what varies \
         between cells) to the top 24 output bits (what the lattice makes coordinates of), {} random \
         inputs (chance alone gives a largest of about {:.3}). Speed in millions of hashes per second{}.\n",
        sizes.words,
        chi_square_quantile(255, 4.0),
        sizes.trials,
        Avalanche::chance(sizes.trials),
        gpu.as_ref().map_or(String::new(), |g| format!("; GPU: {}", g.adapter().name)),
    )?;
    writeln!(
        md,
        "| hash | chi-square along x / y / diagonal / seeds | avalanche worst, all bits | worst where the \
         lattice draws | mean | scalar, 1 thread | lanes, all cores | GPU |\n|---|---|---|---|---|---|---|---|"
    )?;
    let mut maps = Vec::new();
    for hash in CellHash::ALL {
        let chi: Vec<String> =
            Stream::ALL.iter().map(|&s| format!("{:.0}", chi_square(hash, s, sizes.words, 8).0)).collect();
        let a = Avalanche::measure(hash, sizes.trials, 1);
        let s = speed::measure(hash, sizes.words, gpu.as_ref(), 2048)?;
        writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} | {:.4} | {:.0} | {:.0} | {} |",
            hash.name(),
            chi.join(" / "),
            a.worst(),
            a.worst_where(LATTICE_INPUTS, LATTICE_OUTPUTS),
            a.mean(),
            s.scalar / 1e6,
            s.lanes / 1e6,
            s.gpu.map_or("-".into(), |g| format!("{:.0}", g / 1e6)),
        )?;
        maps.push((hash.name().to_string(), a.bias));
    }
    bias_maps(&out.join("avalanche.png"), &maps)?;
    writeln!(
        md,
        "\n![Avalanche bias of each hash](avalanche.png)\n\n{}\n",
        include_str!("../docs/choice.md").trim()
    )?;
    eprintln!("  {:.1} s", t.elapsed().as_secs_f64());
    Ok(())
}

/// The hash and bits of every dieharder run: pcg3d's top 24 bits (the part the lattice uses),
/// then every hash's whole words.
fn dieharder_pairs() -> impl Iterator<Item = (CellHash, Bits)> {
    [(CellHash::Pcg3d, Bits::Top24)].into_iter().chain(CellHash::ALL.iter().map(|&h| (h, Bits::Whole)))
}

/// Runs the dieharder `runs` on every hash and stream not yet logged, `jobs` at a time, and
/// rewrites the table after each.
fn dieharder_tables(out: &Path, runs: &[Run], jobs: usize) -> anyhow::Result<()> {
    anyhow::ensure!(dieharder::available(), "dieharder is not installed (apt-get install dieharder)");
    let t = step("dieharder (slow; stop it at any time, a rerun goes on where it stopped)");
    let dir = out.join("dieharder");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot make {}", dir.display()))?;
    let mut logs = Vec::new();
    for (hash, bits) in dieharder_pairs() {
        for stream in Stream::ALL {
            let file = format!(
                "{}-{}-{}.txt",
                hash.name(),
                match bits {
                    Bits::Whole => "whole",
                    Bits::Top24 => "top24",
                },
                stream.name().replace(' ', "-")
            );
            logs.push((hash, bits, stream, Log::open(dir.join(file))?));
        }
    }
    // The fast tests on every stream first, so the table covers every stream early.
    let quick = dieharder::quick();
    let (fast, slow): (Vec<Run>, Vec<Run>) = runs.iter().copied().partition(|r| quick.contains(r));
    let todo: Vec<(usize, Run)> = [fast, slow]
        .iter()
        .flat_map(|group| (0..logs.len()).flat_map(move |i| group.iter().map(move |&n| (i, n))))
        .filter(|&(i, n)| !logs[i].3.has(n))
        .collect();
    let keys: Vec<(CellHash, Bits, Stream)> = logs.iter().map(|(h, b, s, _)| (*h, *b, *s)).collect();
    let logs = Mutex::new(logs);
    let next = AtomicUsize::new(0);
    // Each worker takes the next run to do; after a failure, the others stop after their own.
    let work = || -> anyhow::Result<()> {
        while let Some(&(i, n)) = todo.get(next.fetch_add(1, Ordering::Relaxed)) {
            let (hash, bits, stream) = keys[i];
            let started = Instant::now();
            let done = dieharder::run(hash, stream, bits, n).map_err(anyhow::Error::from).and_then(|lines| {
                let mut logs = logs.lock().map_err(|_| anyhow::anyhow!("a dieharder worker failed"))?;
                logs[i].3.record(n, &lines)?;
                eprintln!(
                    "  {} {bits:?} {}: {n} in {:.0} s",
                    hash.name(),
                    stream.name(),
                    started.elapsed().as_secs_f64()
                );
                write_dieharder_table(out, &logs_view(&logs))
            });
            if done.is_err() {
                next.store(todo.len(), Ordering::Relaxed);
                return done;
            }
        }
        Ok(())
    };
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..jobs.min(todo.len()).max(1)).map(|_| s.spawn(work)).collect();
        workers.into_iter().try_for_each(|w| {
            w.join().unwrap_or_else(|_| Err(anyhow::anyhow!("a dieharder worker panicked")))
        })
    })?;
    let logs = logs.into_inner().map_err(|_| anyhow::anyhow!("a dieharder worker failed"))?;
    write_dieharder_table(out, &logs_view(&logs))?;
    eprintln!("  {:.0} s", t.elapsed().as_secs_f64());
    Ok(())
}

type Entry<'a> = (CellHash, Bits, Stream, &'a Log);

fn logs_view(logs: &[(CellHash, Bits, Stream, Log)]) -> Vec<Entry<'_>> {
    logs.iter().map(|(h, b, s, l)| (*h, *b, *s, l)).collect()
}

fn write_dieharder_table(out: &Path, runs: &[Entry<'_>]) -> anyhow::Result<()> {
    let mut md = String::from(
        "# dieharder on the cell hashes\n\nEach hash's words along each stream (see the README), read by \
         `dieharder -g 200 -d N` (raw words on standard input), one test to a run; made by `cargo run \
         --release -p worley-quality -- --dieharder --all` (the raw results are in `dieharder/`). P = \
         passed, W = weak (p below 0.005 or above 0.995: expected about once in a hundred), F = failed \
         (p below 1e-6 or above 1 - 1e-6). Runs: of the 79 that make dieharder's whole battery as `-a` \
         runs it (its 30 tests but `diehard_sums`, which dieharder marks \"Do Not Use\"; the RGB tests \
         at each of their tuple sizes and lags), how many have run on that stream; a run can give \
         several results.\n\n",
    );
    writeln!(
        md,
        "| hash | stream | runs | passed | weak | failed | failed tests |\n|---|---|---|---|---|---|---|"
    )?;
    for (hash, bits, stream, log) in runs {
        let count = |v: Verdict| log.outcomes().filter(|o| o.verdict == v).count();
        let mut failed: Vec<&str> =
            log.outcomes().filter(|o| o.verdict == Verdict::Failed).map(|o| o.test.as_str()).collect();
        failed.dedup();
        let name = match bits {
            Bits::Whole => hash.name().to_string(),
            Bits::Top24 => format!("{} (top 24 bits)", hash.name()),
        };
        let (p, w, f) = (count(Verdict::Passed), count(Verdict::Weak), count(Verdict::Failed));
        let list = match f {
            0 => "-".to_string(),
            _ if p + w == 0 => "all".to_string(),
            _ => failed.join(", "),
        };
        writeln!(md, "| {name} | {} | {} | {p} | {w} | {f} | {list} |", stream.name(), log.runs().count())?;
    }
    let path = out.join("dieharder.md");
    let tmp = out.join("dieharder.md.tmp");
    std::fs::write(&tmp, md)?;
    std::fs::rename(&tmp, &path)?;
    Ok(())
}

const PROCESSES: [Process; 5] =
    [Process::Grid(0.25), Process::Grid(0.5), Process::Grid(0.75), Process::Grid(1.0), Process::Poisson(1.0)];

fn isotropy(md: &mut String, out: &Path, sizes: &Sizes) -> anyhow::Result<()> {
    let t = step("isotropy");
    let (mut radial, mut angular, mut normals): (Vec<Series>, Vec<Series>, Vec<Series>) = Default::default();
    writeln!(
        md,
        "## Isotropy\n\nThe jittered grid against Worley's Poisson process of the same density. Spectral \
         anisotropy: the coefficient of variation of F1's power over directions, at 0.5 to 2 cycles per \
         cell ({} images of 256^2 pixels, 32 cells across). Axis excess: the share of cell-border normals \
         within 7.5 degrees of the lattice axes, over the share an isotropic process gives ({} random \
         points, those within 0.05 cells of a border). Both are about 0 and 1 for an isotropic process.\n",
        sizes.images, sizes.samples
    )?;
    writeln!(md, "| process | spectral anisotropy | axis excess | border points |\n|---|---|---|---|")?;
    for p in PROCESSES {
        let s = spectrum(p, 256, 32.0, sizes.images)?;
        let b = borders(p, sizes.samples, 0.05)?;
        writeln!(md, "| {} | {:.3} | {:.2} | {} |", p.name(), s.anisotropy, b.axis_excess, b.points)?;
        radial.push((p.name(), s.radial.into_iter().filter(|(f, _)| *f <= 4.0).collect()));
        let degrees = |v: &[f64]| -> Vec<(f64, f64)> {
            v.iter().enumerate().map(|(i, &y)| ((i as f64 + 0.5) * 180.0 / ANGLE_BINS as f64, y)).collect()
        };
        angular.push((p.name(), degrees(&s.angular)));
        normals.push((p.name(), degrees(&b.histogram)));
    }
    let axes = |x_label, y_label, x, y, log_y| Axes {
        x_label,
        y_label,
        x,
        y,
        log_y,
        legend: SeriesLabelPosition::UpperRight,
    };
    let power = axes("cycles per cell", "power / mean power at 0.5-2 cycles", 0.0..4.0, 0.001..20.0, true);
    lines(&out.join("spectrum.png"), "Radial power spectrum of F1", power, &radial)?;
    let by_direction = axes("direction (degrees)", "power / mean", 0.0..180.0, 0.0..3.0, false);
    lines(&out.join("angular.png"), "F1 power by direction, 0.5-2 cycles per cell", by_direction, &angular)?;
    let normal = axes("border normal (degrees)", "share / isotropic share", 0.0..180.0, 0.0..6.0, false);
    lines(&out.join("borders.png"), "Directions of cell borders", normal, &normals)?;
    writeln!(
        md,
        "\n![Radial spectrum](spectrum.png)\n\n![Power by direction](angular.png)\n\n![Border directions](borders.png)\n"
    )?;
    eprintln!("  {:.1} s", t.elapsed().as_secs_f64());
    Ok(())
}

fn distributions(md: &mut String, sizes: &Sizes) -> anyhow::Result<()> {
    let t = step("distributions");
    writeln!(
        md,
        "## Distributions of F1 and F2\n\n{} random points over a 4000-cell square. The Poisson process \
         against theory (E[F1] = 1/(2 sqrt(density)), E[F2] = 3/(4 sqrt(density))); the grid against \
         an independent simulation of the same point process (SplitMix64 jitter, brute-force search). \
         Means with their standard errors.\n",
        sizes.samples
    )?;
    writeln!(md, "| process | E[F1] | Var F1 | E[F2] | Var F2 |\n|---|---|---|---|---|")?;
    let row = |md: &mut String, name: &str, m: &Moments| {
        writeln!(
            md,
            "| {name} | {:.4} ± {:.4} | {:.4} | {:.4} ± {:.4} | {:.4} |",
            m.mean[0], m.error[0], m.variance[0], m.mean[1], m.error[1], m.variance[1]
        )
    };
    row(md, "Poisson, 1 per cell (hashed)", &measured(Process::Poisson(1.0), sizes.samples, 3)?)?;
    row(md, "Poisson, 1 per cell (theory)", &poisson_theory(1.0))?;
    for j in [1.0f32, 0.5] {
        row(md, &format!("grid, jitter {j} (hashed)"), &measured(Process::Grid(j), sizes.samples, 3)?)?;
        row(md, &format!("grid, jitter {j} (simulated)"), &grid_simulation(f64::from(j), sizes.samples, 3))?;
    }
    writeln!(md)?;
    eprintln!("  {:.1} s", t.elapsed().as_secs_f64());
    Ok(())
}

/// Nanoseconds per sample of `f` over `n` random points (one thread).
fn per_sample(n: usize, mut f: impl FnMut(f64, f64) -> f32) -> f64 {
    let mut rng = Rng(17);
    let points: Vec<(f64, f64)> =
        (0..n).map(|_| (f64::from(rng.unit()) * 4000.0, f64::from(rng.unit()) * 4000.0)).collect();
    let t = Instant::now();
    let mut acc = 0.0;
    for &(x, y) in &points {
        acc += f(x, y);
    }
    std::hint::black_box(acc);
    t.elapsed().as_secs_f64() * 1e9 / n as f64
}

fn cost(md: &mut String) -> anyhow::Result<()> {
    let t = step("cost");
    writeln!(
        md,
        "## Cost of the Poisson process\n\nNanoseconds per 2D sample: the jittered grid (jitter 1, exact \
         search) in scalar code on one thread and in SIMD lanes over a 1024^2 region on all cores (wall \
         time), against the Poisson process (exact ring search), scalar on one thread, the only way it \
         runs.\n\n| k | grid, scalar | grid, lanes | Poisson, 1 per cell | Poisson, 4 per cell | \
         Poisson (1 per cell) / grid scalar | / grid lanes |\n|---|---|---|---|---|---|---|"
    )?;
    for k in [1usize, 2, 4] {
        let grid = Cellular::default().k(k).jitter(1.0).build()?;
        let g = per_sample(200_000, |x, y| grid.sample(&[x, y]).expect("in range").distances[k - 1]);
        let region = Region::image([0.0, 0.0], [1024, 1024], 1.0 / 16.0);
        let start = Instant::now();
        std::hint::black_box(grid.render(&region)?);
        let lanes = start.elapsed().as_secs_f64() * 1e9 / (1024.0 * 1024.0);
        let p1 = Poisson::<2>::new(1.0, 1)?;
        let p4 = Poisson::<2>::new(4.0, 1)?;
        let a = per_sample(200_000, |x, y| p1.nearest([x as f32, y as f32], k)[k - 1].distance);
        let b = per_sample(200_000, |x, y| p4.nearest([x as f32, y as f32], k)[k - 1].distance);
        writeln!(md, "| {k} | {g:.0} | {lanes:.1} | {a:.0} | {b:.0} | {:.1} | {:.0} |", a / g, a / lanes)?;
    }
    writeln!(
        md,
        "\nIn scalar code the Poisson process costs about what the grid does (the ring search visits few \
         cells at this density, and both allocate their results); against the grid's SIMD lanes it is \
         dozens of times slower, and it has no GPU path: its search is data-dependent, the grid's is a \
         fixed, provable cell set.\n"
    )?;
    eprintln!("  {:.1} s", t.elapsed().as_secs_f64());
    Ok(())
}

fn exactness(md: &mut String, out: &Path, sizes: &Sizes) -> anyhow::Result<()> {
    let t = step("exactness");
    let jitters = [0.5f32, 0.6, 0.7, 0.8, 0.9, 1.0];
    let mut series = Vec::new();
    writeln!(
        md,
        "## Exactness of the paper's 3^d search\n\nShare of samples whose F_k from the 3^d search differs \
         from the brute-force oracle ({} random samples per point; the exact search, the default, has \
         none: `docs/exactness.md`).\n\n| case | {} |\n|---|{}",
        sizes.exactness,
        jitters.map(|j| format!("jitter {j}")).join(" | "),
        "---|".repeat(jitters.len())
    )?;
    for dims in [2, 3] {
        let c = curve(dims, &jitters, sizes.exactness)?;
        for k in 0..4 {
            let rates: Vec<String> = c
                .points
                .iter()
                .map(|(_, r)| if r[k] == 0.0 { "0".into() } else { format!("{:.1e}", r[k]) })
                .collect();
            writeln!(md, "| {dims}D F{} | {} |", k + 1, rates.join(" | "))?;
            // A rate of zero has no place on a log scale: it is drawn at the floor of the plot.
            let floor = 0.5 / sizes.exactness as f64;
            let points = c.points.iter().map(|(j, r)| (f64::from(*j), r[k].max(floor))).collect();
            series.push((format!("{dims}D F{}", k + 1), points));
        }
    }
    let axes = Axes {
        x_label: "jitter",
        y_label: "share of samples wrong",
        x: 0.5..1.0,
        y: 1e-6..1.0,
        log_y: true,
        legend: SeriesLabelPosition::UpperLeft,
    };
    lines(&out.join("exactness.png"), "The 3^d search against the oracle", axes, &series)?;
    writeln!(md, "\n![Mismatch rate against jitter](exactness.png)\n")?;
    eprintln!("  {:.1} s", t.elapsed().as_secs_f64());
    Ok(())
}
