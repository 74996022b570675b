//! Mismatch rates of the paper's 3^d search, and of the exact search, against the brute-force
//! oracle: 2D and 3D, jitter 1, 2/3 and 1/2, F1..F4. Prints a Markdown table.
//!
//! `cargo run --release -p worley-cellular --example exactness -- 1000000`

use worley_cellular::oracle::mismatches;
use worley_cellular::{Cellular, Noise, Search};

fn noise(dims: usize, jitter: f32, search: Search) -> Noise {
    Cellular::default().dims(dims).k(4).jitter(jitter).search(search).seed(7).build().expect("valid")
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    println!("{n} random samples per case (cells in [-1000, 1000]^d), seed 7, Euclidean\n");
    println!("| case | search | F1 | F2 | F3 | F4 |\n|---|---|---|---|---|---|");
    for dims in [2, 3] {
        for (jitter, name) in [(1.0, "1"), (2.0 / 3.0, "2/3"), (0.5, "1/2")] {
            for search in [Search::Paper, Search::Exact] {
                let w = if dims == 2 {
                    mismatches::<2>(&noise(dims, jitter, search), n, 1)
                } else {
                    mismatches::<3>(&noise(dims, jitter, search), n, 1)
                };
                let rates: Vec<String> = w
                    .iter()
                    .map(|&m| if m == 0 { "0".into() } else { format!("{:.2e}", m as f64 / n as f64) })
                    .collect();
                let s = if search == Search::Paper { "3^d" } else { "exact" };
                println!("| {dims}D, j = {name} | {s} | {} |", rates.join(" | "));
            }
        }
    }
}
