//! Laws of the basis functions, as property tests.

use proptest::prelude::*;
use worley_cellular::{Cellular, CellularError, Metric, Region, Search};

fn metric() -> impl Strategy<Value = Metric> {
    prop_oneof![
        Just(Metric::Euclidean),
        Just(Metric::SquaredEuclidean),
        Just(Metric::Manhattan),
        Just(Metric::Chebyshev),
        Just(Metric::Minkowski(3.0)),
    ]
}

fn point(dims: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1000.0f64..1000.0, dims)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn distances_are_sorted_and_match_the_deltas(dims in 1usize..=4, m in metric(), j in 0.0f32..=1.0, p in point(4)) {
        let noise = Cellular::default().dims(dims).k(4).metric(m).jitter(j).build().unwrap();
        let s = noise.sample(&p[..dims]).unwrap();
        for w in s.distances.windows(2) {
            prop_assert!(w[0] <= w[1], "{:?}", s.distances);
        }
        for (d, delta) in s.distances.iter().zip(&s.deltas) {
            let v: Vec<f64> = delta.iter().map(|&x| x as f64).collect();
            let want = m.norm_f64(&v);
            let want = if m == Metric::SquaredEuclidean { want * want } else { want };
            prop_assert!((*d as f64 - want).abs() <= 1e-5 * want.max(1.0), "{d} vs {want}");
        }
        // The nearest cell is the cell of the feature point: cell + 0.5 + jitter (u - 0.5).
        for (cell, delta) in s.cells.iter().zip(&s.deltas) {
            for a in 0..dims {
                let x = p[a] + delta[a] as f64 - cell[a] as f64;
                prop_assert!((0.5 - j as f64 / 2.0 - 1e-3..=0.5 + j as f64 / 2.0 + 1e-3).contains(&x), "axis {a}: {x}");
            }
        }
    }

    #[test]
    fn periodic_lattices_repeat_exactly(dims in 1usize..=3, p in point(3), period in prop::collection::vec(1u32..9, 3), shift in prop::collection::vec(-3i32..4, 3)) {
        let noise = Cellular::default().dims(dims).k(3).period(&period[..dims]).build().unwrap();
        let cell: Vec<i32> = p[..dims].iter().map(|x| x.floor() as i32).collect();
        let local: Vec<f32> = p[..dims].iter().map(|x| (x - x.floor()) as f32).collect();
        let moved: Vec<i32> = (0..dims).map(|a| cell[a] + shift[a] * period[a] as i32).collect();
        let a = noise.sample_split(&cell, &local);
        let b = noise.sample_split(&moved, &local);
        prop_assert_eq!(&a, &b);
        for cell in &a.cells {
            for (axis, &c) in cell.iter().enumerate() {
                prop_assert!((0..period[axis] as i32).contains(&c), "axis {axis}: {c}");
            }
        }
    }

    #[test]
    fn gradients_are_the_derivatives(dims in 2usize..=3, m in metric(), p in point(3)) {
        let noise = Cellular::default().dims(dims).k(2).metric(m).jitter(0.8).build().unwrap();
        let s = noise.sample(&p[..dims]).unwrap();
        // Away from cell borders (where F1 changes which point it measures) and kinks.
        let h = 1e-3;
        prop_assume!(s.distances[1] - s.distances[0] > 0.05);
        prop_assume!(s.deltas[0].iter().all(|d| d.abs() > 0.02));
        if m == Metric::Chebyshev {
            let mut a: Vec<f32> = s.deltas[0].iter().map(|d| d.abs()).collect();
            a.sort_by(f32::total_cmp);
            prop_assume!(a[dims - 1] - a[dims - 2] > 0.02);
        }
        for axis in 0..dims {
            let mut hi = p[..dims].to_vec();
            let mut lo = p[..dims].to_vec();
            hi[axis] += h;
            lo[axis] -= h;
            let fd = (noise.sample(&hi).unwrap().distances[0] as f64 - noise.sample(&lo).unwrap().distances[0] as f64) / (2.0 * h);
            let g = s.gradients[0][axis] as f64;
            prop_assert!((fd - g).abs() < 2e-2 * g.abs().max(1.0), "{m:?} axis {axis}: analytic {g}, finite difference {fd}");
        }
    }

    #[test]
    fn cellnoise_is_constant_over_a_cell(p in point(2), q in 0.0f64..1.0) {
        let noise = Cellular::default().k(1).build().unwrap();
        let a = noise.sample(&p).unwrap();
        let b = noise.sample(&[p[0] + q * 1e-3, p[1]]).unwrap();
        if a.ids[0] == b.ids[0] {
            prop_assert_eq!(a.cellnoise[0], b.cellnoise[0]);
            prop_assert_eq!(&a.cells[0], &b.cells[0]);
        }
        prop_assert!(a.cellnoise[0].iter().all(|v| (0.0..1.0).contains(v)));
    }
}

#[test]
fn far_from_the_origin_is_as_sharp_as_near_it() {
    let noise = Cellular::default().k(1).build().unwrap();
    // The same local offsets in a cell a million cells out: distinct, smoothly varying values.
    let near: Vec<f32> =
        (0..64).map(|i| noise.sample_split(&[5, 5], &[i as f32 / 64.0, 0.5]).distances[0]).collect();
    let far: Vec<f32> =
        (0..64).map(|i| noise.sample_split(&[1_000_005, 5], &[i as f32 / 64.0, 0.5]).distances[0]).collect();
    for v in [&near, &far] {
        let distinct = v.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(distinct > 60, "{v:?}");
    }
}

/// Renders `region` on a pool of `threads` threads.
fn render_on(threads: usize, noise: &worley_cellular::Noise, region: &Region) -> worley_cellular::Field {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| noise.render(region).unwrap())
}

/// Every sample of `field` has the per-point path's bits at [`Noise::region_point`].
fn assert_per_point(
    noise: &worley_cellular::Noise,
    region: &Region,
    field: &worley_cellular::Field,
    what: &str,
) {
    let k = noise.config().k;
    let total: usize = region.size.iter().map(|&s| s as usize).product();
    for i in 0..total {
        let mut rest = i;
        let index: Vec<u32> = region
            .size
            .iter()
            .map(|&s| {
                let v = rest % s as usize;
                rest /= s as usize;
                v as u32
            })
            .collect();
        let (cell, local) = noise.region_point(region, &index).unwrap();
        let s = noise.sample_split(&cell, &local);
        for j in 0..k {
            assert_eq!(
                (field.distances[i * k + j].to_bits(), field.ids[i * k + j]),
                (s.distances[j].to_bits(), s.ids[j]),
                "{what}: sample {index:?}, F{}",
                j + 1
            );
        }
    }
}

#[test]
fn renders_agree_with_the_per_point_path_and_across_thread_counts() {
    let metrics = [
        Metric::Euclidean,
        Metric::SquaredEuclidean,
        Metric::Manhattan,
        Metric::Chebyshev,
        Metric::Minkowski(3.0),
    ];
    // Spacings whose chunks of 16 samples stay in one cell (1/16 from a cell border), cross one
    // border, or span several: cells of 16 samples or more (16 the fewest where 3D F4 renders
    // from tables), of 8 (the fewest where 2D F2 to F4 and 3D F3 do), of 5.8, of exactly 4 (the
    // fewest where the other 2D and 3D shapes do), of 3.3, of 1.7 and of less than one (the
    // per-point path everywhere, as in 1D and 4D at every spacing). Every shape sees each of
    // them.
    let spacings = [1.0 / 16.0, 0.0371, 1.0 / 17.0, 1.0 / 8.0, 0.173, 0.25, 0.3, 0.6, 1.3];
    let mut rng = worley_cellular::oracle::Rng(5);
    for dims in 1..=4 {
        for k in 1..=4 {
            for case in 0..10 {
                let mut config = Cellular::default()
                    .dims(dims)
                    .k(k)
                    .jitter([0.0, 0.3, 0.75, 1.0][rng.bits() as usize % 4])
                    .seed(rng.bits() as u32)
                    .metric(metrics[rng.bits() as usize % metrics.len()])
                    .search(if rng.bits() % 2 == 0 { Search::Exact } else { Search::Paper });
                if case % 3 == 0 {
                    config = config.period(&[3, 4, 2, 5][..dims]);
                }
                let noise = config.build().unwrap();
                // Whole-cell origins (exact ties at jitter 0), and ones far from the origin.
                let origin: Vec<f64> = (0..dims)
                    .map(|_| match rng.bits() % 3 {
                        0 => (rng.cell() % 50) as f64,
                        1 => 1e6 + f64::from(rng.unit()),
                        _ => f64::from(rng.cell() % 1000) + f64::from(rng.unit()),
                    })
                    .collect();
                let region = Region {
                    origin,
                    size: [71, 3, 2, 2][..dims].to_vec(),
                    spacing: spacings[case % spacings.len()],
                };
                let one = render_on(1, &noise, &region);
                assert_eq!(one, render_on(2, &noise, &region), "{config:?} on 1 and 2 threads");
                // Into the buffers of another render (larger or smaller).
                let other =
                    Region { size: [case as u32 * 20 + 1, 3, 2, 2][..dims].to_vec(), ..region.clone() };
                let mut reused = noise.render(&other).unwrap();
                noise.render_into(&region, &mut reused).unwrap();
                assert_eq!(reused, one, "{config:?} into reused buffers");
                assert_per_point(&noise, &region, &one, &format!("{config:?}, {region:?}"));
            }
        }
    }
}

/// Rows rendered point by point that are longer than one task's segment (a 1D region's one row,
/// say) are cut into segments, a task each: every sample keeps the per-point path's bits, at
/// the segments' borders too, on one thread and two.
#[test]
fn long_rows_render_in_segments_with_the_per_point_paths_bits() {
    let cases: [(&[u32], f64); 4] =
        [(&[5000], 0.37), (&[4097], 1.0 / 64.0), (&[4500, 2], 0.6), (&[2100, 1, 2, 1], 0.7)];
    for (size, spacing) in cases {
        for k in 1..=4 {
            let dims = size.len();
            let noise = Cellular::default().dims(dims).k(k).seed(k as u32).build().unwrap();
            let region = Region { origin: vec![-3.2; dims], size: size.to_vec(), spacing };
            let one = render_on(1, &noise, &region);
            assert_eq!(one, render_on(2, &noise, &region), "{size:?}, k = {k}, on 1 and 2 threads");
            assert_per_point(&noise, &region, &one, &format!("{size:?}, k = {k}"));
        }
    }
}

#[test]
fn bad_settings_are_typed_errors_with_clear_messages() {
    let cases: Vec<(Cellular, &str)> = vec![
        (Cellular::default().dims(5), "dimensions must be 1, 2, 3 or 4, not 5"),
        (Cellular::default().k(0), "k (how many nearest points) must be 1 to 4, not 0"),
        (Cellular::default().jitter(f32::NAN), "jitter must be a number from 0 to 1, not NaN"),
        (Cellular::default().jitter(1.5), "jitter must be a number from 0 to 1, not 1.5"),
        (
            Cellular::default().metric(Metric::Minkowski(0.5)),
            "the Minkowski exponent must be a finite number of at least 1, not 0.5",
        ),
        (
            Cellular::default().period(&[4, 0]),
            "the period needs one value per dimension (2), each from 1 to 1048576 cells; got [4, 0]",
        ),
        (
            Cellular::default().period(&[4]),
            "the period needs one value per dimension (2), each from 1 to 1048576 cells; got [4]",
        ),
    ];
    for (c, msg) in cases {
        assert_eq!(c.build().unwrap_err().to_string(), msg);
    }
    let n = Cellular::default().build().unwrap();
    assert_eq!(n.sample(&[1.0]).unwrap_err(), CellularError::Arity { expected: 2, got: 1 });
    assert!(matches!(n.sample(&[f64::NAN, 0.0]), Err(CellularError::Coordinate(_))));
    assert!(matches!(n.sample(&[1e12, 0.0]), Err(CellularError::Coordinate(_))));
    assert!(matches!(n.render(&Region::image([0.0, 0.0], [0, 4], 1.0)), Err(CellularError::Size { .. })));
    assert!(matches!(n.render(&Region::image([0.0, 0.0], [4, 4], -1.0)), Err(CellularError::Spacing(_))));
    assert_eq!(Cellular::default().search(Search::Paper).build().unwrap().plan().exact_radius, 1);
}
