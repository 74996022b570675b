//! The key facts of the quality study, cheap enough for CI: the default hash is uniform and
//! avalanches (and the tests can tell a weak hash), the Poisson process and the jittered grid
//! have the distributions theory and an independent simulation give, and the grid's
//! anisotropy at low jitter shows where the Poisson process has none.

use worley_quality::avalanche::{Avalanche, LATTICE_INPUTS, LATTICE_OUTPUTS};
use worley_quality::distribution::{Moments, grid_simulation, measured, poisson_theory};
use worley_quality::hashes::CellHash;
use worley_quality::isotropy::borders;
use worley_quality::process::Process;
use worley_quality::streams::{Stream, chi_square, chi_square_quantile};

#[test]
fn the_default_hash_is_uniform_along_every_stream() {
    // 4 sigma: a uniform source fails one stream in about 30,000 runs.
    let bound = chi_square_quantile(255, 4.0);
    for stream in Stream::ALL {
        let (chi, dof) = chi_square(CellHash::Pcg3d, stream, 1 << 20, 8);
        assert_eq!(dof, 255);
        assert!(chi < bound, "pcg3d {}: chi-square {chi:.0} above {bound:.0}", stream.name());
    }
    // The test has teeth: the 289-value permutation polynomial is far from uniform in 8 bits.
    let (chi, _) = chi_square(CellHash::Perm289, Stream::AlongX, 1 << 20, 8);
    assert!(chi > 10.0 * bound, "perm289: {chi:.0}");
}

#[test]
fn the_default_hash_avalanches_where_the_lattice_draws() {
    let a = Avalanche::measure(CellHash::Pcg3d, 20_000, 2);
    // From the low 20 bits of x, y and the seed to the top 24 output bits, every flip moves
    // every output bit about half the time: within 0.05 (chance alone gives about 0.018).
    let lattice = a.worst_where(LATTICE_INPUTS, LATTICE_OUTPUTS);
    assert!(lattice < 0.05, "worst bias where the lattice draws: {lattice}");
    // Outside that, pcg3d is weak: a flip of a high input bit never reaches the lowest output
    // bits (its multiplications carry upwards only). The test sees it, and sees xxHash32 clean.
    assert!(a.worst() > 0.4, "pcg3d's worst bias over every bit: {}", a.worst());
    let xx = Avalanche::measure(CellHash::XxHash32, 20_000, 2);
    assert!(xx.worst() < 0.05, "xxhash32's worst bias {}", xx.worst());
}

/// Means within 5 standard errors (of both, combined), variances within 3%.
fn assert_agree(got: &Moments, want: &Moments, what: &str) {
    for k in 0..2 {
        let error = got.error[k].hypot(want.error[k]);
        let f = k + 1;
        assert!(
            (got.mean[k] - want.mean[k]).abs() < 5.0 * error,
            "{what}: E[F{f}] {} vs {}",
            got.mean[k],
            want.mean[k]
        );
        let ratio = got.variance[k] / want.variance[k];
        assert!((ratio - 1.0).abs() < 0.03, "{what}: Var F{f} {} vs {}", got.variance[k], want.variance[k]);
    }
}

#[test]
fn poisson_distances_follow_the_theory() {
    for density in [1.0f32, 2.0] {
        let m = measured(Process::Poisson(density), 200_000, 5).unwrap();
        assert_agree(&m, &poisson_theory(f64::from(density)), &format!("Poisson, density {density}"));
    }
}

#[test]
fn grid_distances_match_an_independent_simulation() {
    for jitter in [1.0f32, 0.5] {
        let hashed = measured(Process::Grid(jitter), 200_000, 5).unwrap();
        let simulated = grid_simulation(f64::from(jitter), 200_000, 5);
        assert_agree(&hashed, &simulated, &format!("grid, jitter {jitter}"));
    }
}

#[test]
fn low_jitter_borders_follow_the_axes_and_poisson_borders_do_not() {
    let grid = borders(Process::Grid(0.25), 200_000, 0.05).unwrap();
    let poisson = borders(Process::Poisson(1.0), 200_000, 0.05).unwrap();
    assert!(grid.axis_excess > 2.0, "grid at jitter 0.25: {}", grid.axis_excess);
    assert!((poisson.axis_excess - 1.0).abs() < 0.1, "Poisson: {}", poisson.axis_excess);
    assert!(poisson.points > 10_000);
}
