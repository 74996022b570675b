//! The exact search against the brute-force oracle, and the paper's search's misses.

use worley_cellular::oracle::{Rng, mismatches};
use worley_cellular::poisson::euclidean;
use worley_cellular::{Cellular, Metric, Noise, Poisson, Search};

fn noise(dims: usize, jitter: f32, search: Search) -> Noise {
    Cellular::default().dims(dims).k(4).jitter(jitter).search(search).seed(7).build().unwrap()
}

#[test]
fn exact_search_matches_the_oracle_everywhere() {
    for jitter in [1.0, 2.0 / 3.0, 0.5] {
        let two = mismatches::<2>(&noise(2, jitter, Search::Exact), 200_000, 1);
        assert_eq!(two, vec![0; 4], "2D, jitter {jitter}");
        let three = mismatches::<3>(&noise(3, jitter, Search::Exact), 20_000, 2);
        assert_eq!(three, vec![0; 4], "3D, jitter {jitter}");
    }
    let one = mismatches::<1>(&noise(1, 1.0, Search::Exact), 50_000, 3);
    assert_eq!(one, vec![0; 4], "1D");
    // Below full jitter, Minkowski's per-sample test is looser than the others' (see the
    // `exact` module); at jitter 1/2 a wider look is still needed for F4.
    for metric in [Metric::Manhattan, Metric::Chebyshev, Metric::Minkowski(3.0)] {
        for jitter in [1.0, 0.5] {
            let n = Cellular::default().k(4).metric(metric).jitter(jitter).build().unwrap();
            let plan = n.plan();
            assert!(plan.exact_radius > plan.base_radius, "{metric:?}, jitter {jitter}: {plan:?}");
            assert_eq!(mismatches::<2>(&n, 20_000, 4), vec![0; 4], "{metric:?}, jitter {jitter}");
        }
    }
}

#[test]
fn the_papers_search_misses_at_full_jitter() {
    // Literature and simulation: about 3e-2 of 2D samples get a wrong F4 at jitter 1.
    let wrong = mismatches::<2>(&noise(2, 1.0, Search::Paper), 20_000, 5);
    let rate = wrong[3] as f64 / 20_000.0;
    assert!((0.01..0.06).contains(&rate), "F4 mismatch rate {rate}");
    assert!(wrong[0] <= wrong[1] && wrong[1] <= wrong[2] && wrong[2] <= wrong[3], "{wrong:?}");
    // At jitter 1/2 the 3x3 block is provably enough in 2D for F1 and F2 (up to 2/3), not for
    // F3 and F4 (up to 0.325).
    let wrong = mismatches::<2>(&noise(2, 0.5, Search::Paper), 20_000, 6);
    assert_eq!(&wrong[..2], &[0, 0]);
}

#[test]
fn moving_points_stay_exact_and_loop_in_one_unit_of_time() {
    use std::num::Wrapping;
    use worley_cellular::oracle::{Rng, brute_in, lattice};
    use worley_cellular::{Motion, nearest};
    use worley_shade::Tuple;

    let noise = Cellular::default().k(4).seed(11).build().unwrap();
    let mut rng = Rng(9);
    let mut moved = 0;
    for _ in 0..20_000 {
        let cell: [i32; 2] = std::array::from_fn(|_| rng.cell());
        let local: [f32; 2] = std::array::from_fn(|_| rng.unit());
        let (time, amount) = (rng.unit() * 8.0 - 4.0, rng.unit());
        let motion = Motion::at(time, amount);
        let lat = lattice::<2>(&noise, Some(motion));
        let c = Tuple::from_fn(|i| Wrapping(cell[i] as u32));
        let got = nearest::<f32, 2, 9, 4>(noise.plan(), &lat, c, Tuple(local));
        let want = brute_in(&noise, &lat, cell, local);
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.distance, w.0, "moving points at {cell:?} + {local:?}, time {time}");
        }
        // One unit of time later every point is back (up to the rounding of the phase).
        let later = lattice::<2>(&noise, Some(Motion::at(time + 1.0, amount)));
        let back = nearest::<f32, 2, 9, 4>(noise.plan(), &later, c, Tuple(local));
        assert!((back[0].distance - got[0].distance).abs() < 1e-5);
        let still = brute_in(&noise, &lattice::<2>(&noise, None), cell, local);
        moved += usize::from(still[0].0 != want[0].0);
    }
    assert!(moved > 15_000, "points moved for {moved} of 20000 samples");
}

/// Every feature point of the cells within `reach` of `p`'s cell, nearest first.
fn poisson_brute<const D: usize>(process: &Poisson<D>, p: [f32; D], reach: i32) -> Vec<f32> {
    let cell: [i32; D] = std::array::from_fn(|a| p[a].floor() as i32);
    let side = 2 * reach + 1;
    let mut all = Vec::new();
    for i in 0..side.pow(D as u32) {
        let mut rest = i;
        let c: [i32; D] = std::array::from_fn(|a| {
            let o = rest % side - reach;
            rest /= side;
            cell[a] + o
        });
        process.points_in(c, |q, _| all.push(euclidean(p, q)));
    }
    all.sort_by(f32::total_cmp);
    all
}

#[test]
fn the_poisson_search_matches_the_oracle() {
    let mut rng = Rng(11);
    for density in [0.25, 1.0, 4.0] {
        let two = Poisson::<2>::new(density, 3).unwrap();
        let three = Poisson::<3>::new(density, 3).unwrap();
        for i in 0..20_000 {
            let p2 = [rng.cell() as f32 + rng.unit(), rng.cell() as f32 + rng.unit()];
            let want = poisson_brute(&two, p2, 7);
            let got: Vec<f32> = two.nearest(p2, 4).iter().map(|f| f.distance).collect();
            assert_eq!(got, want[..4], "2D, density {density}, {p2:?}");
            if i % 10 == 0 {
                let p3 = [rng.cell() as f32 + rng.unit(), rng.cell() as f32 + rng.unit(), rng.unit()];
                let want = poisson_brute(&three, p3, 4);
                let got: Vec<f32> = three.nearest(p3, 4).iter().map(|f| f.distance).collect();
                assert_eq!(got, want[..4], "3D, density {density}, {p3:?}");
            }
        }
    }
}
