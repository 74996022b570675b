//! Isotropy: does the texture look the same in every direction? Two measurements, each with
//! one number that is 0 (or 1) for an isotropic process:
//!
//! - the power spectrum of F1 images (Hann-windowed), averaged over rings of equal frequency
//!   (the radial spectrum) and over directions in the band of the cell frequency (the angular
//!   spectrum, whose coefficient of variation is the *spectral anisotropy*);
//! - the directions of cell borders: at points within a thin band of a border (F2 - F1 small),
//!   the gradient of F2 - F1 is normal to it; the *axis excess* is the share of normals within
//!   7.5 degrees of the lattice axes divided by the share an isotropic process gives (1/6).

use rayon::prelude::*;

use crate::fft::power_2d;
use crate::process::{Process, Sampler, at_random_points};

/// Bins of direction over 0 to 180 degrees.
pub const ANGLE_BINS: usize = 36;

/// The spectrum of a process's F1.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// (cycles per cell, power relative to the mean over the band), by ring.
    pub radial: Vec<(f64, f64)>,
    /// Power in each direction bin (relative to their mean) over the band of 0.5 to 2 cycles
    /// per cell.
    pub angular: Vec<f64>,
    /// Coefficient of variation of `angular`.
    pub anisotropy: f64,
}

/// The spectrum of F1 over `images` images of `n` x `n` pixels (a power of two), each
/// `cells` cells across.
pub fn spectrum(process: Process, n: usize, cells: f64, images: usize) -> anyhow::Result<Spectrum> {
    let sampler = Sampler::new(process, 5)?;
    let powers: Vec<Vec<f64>> = (0..images)
        .into_par_iter()
        .map(|i| {
            let origin = (1000.0 * i as f64, 377.0 * i as f64);
            let step = cells / n as f64;
            let mut image: Vec<f64> = (0..n * n)
                .map(|j| {
                    let (x, y) = ((j % n) as f64 + 0.5, (j / n) as f64 + 0.5);
                    f64::from(sampler.nearest(origin.0 + x * step, origin.1 + y * step).distance[0])
                })
                .collect();
            let mean = image.iter().sum::<f64>() / image.len() as f64;
            // A Hann window: without it the image's edges, which the transform sees as jumps
            // of a periodic image, put power along both frequency axes for any process.
            let hann =
                |i: usize| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64).cos();
            for (j, v) in image.iter_mut().enumerate() {
                *v = (*v - mean) * hann(j % n) * hann(j / n);
            }
            power_2d(&image, n)
        })
        .collect();
    let half = n / 2;
    let mut rings = vec![(0.0, 0usize); half + 1];
    let mut angles = vec![(0.0, 0usize); ANGLE_BINS];
    for power in &powers {
        for (j, p) in power.iter().enumerate() {
            let wrap = |k: usize| if k > half { k as f64 - n as f64 } else { k as f64 };
            let (kx, ky) = (wrap(j % n), wrap(j / n));
            let k = (kx * kx + ky * ky).sqrt();
            let ring = k.round() as usize;
            if ring == 0 || ring > half {
                continue;
            }
            rings[ring].0 += p;
            rings[ring].1 += 1;
            let f = k / cells;
            if (0.5..=2.0).contains(&f) {
                let bin = direction_bin(ky.atan2(kx));
                angles[bin].0 += p;
                angles[bin].1 += 1;
            }
        }
    }
    // Mean power per frequency in each direction: bins hold different numbers of frequencies.
    let per_bin: Vec<f64> = angles.iter().map(|(p, c)| p / (*c).max(1) as f64).collect();
    let mean_angle = per_bin.iter().sum::<f64>() / ANGLE_BINS as f64;
    let angular: Vec<f64> = per_bin.iter().map(|a| a / mean_angle).collect();
    let band: Vec<f64> = rings
        .iter()
        .enumerate()
        .filter(|(r, _)| (0.5..=2.0).contains(&(*r as f64 / cells)))
        .map(|(_, (p, c))| p / *c as f64)
        .collect();
    let band_mean = band.iter().sum::<f64>() / band.len() as f64;
    let radial = rings
        .iter()
        .enumerate()
        .skip(1)
        .map(|(r, (p, c))| (r as f64 / cells, p / (*c).max(1) as f64 / band_mean))
        .collect();
    Ok(Spectrum { radial, angular: angular.clone(), anisotropy: coefficient_of_variation(&angular) })
}

/// The directions of cell borders.
#[derive(Clone, Debug, PartialEq)]
pub struct Borders {
    /// Share of border normals in each direction bin, relative to the isotropic share.
    pub histogram: Vec<f64>,
    /// Normals within 7.5 degrees of an axis, relative to the isotropic share.
    pub axis_excess: f64,
    /// Border points found.
    pub points: usize,
}

/// Border directions from `samples` random points within `band` (in cells) of a border.
pub fn borders(process: Process, samples: usize, band: f32) -> anyhow::Result<Borders> {
    let sampler = Sampler::new(process, 9)?;
    let directions = at_random_points(samples, 0x5eed, 1000.0, |x, y| {
        let s = sampler.nearest(x, y);
        (s.distance[1] - s.distance[0] < band).then(|| {
            let (gx, gy) = (s.gradient[1][0] - s.gradient[0][0], s.gradient[1][1] - s.gradient[0][1]);
            direction_bin(f64::from(gy).atan2(f64::from(gx)))
        })
    });
    let mut bins = vec![0usize; ANGLE_BINS];
    for bin in directions.into_iter().flatten() {
        bins[bin] += 1;
    }
    let points: usize = bins.iter().sum();
    let share = points as f64 / ANGLE_BINS as f64;
    let histogram: Vec<f64> = bins.iter().map(|&b| b as f64 / share).collect();
    // Bins of 5 degrees: 0-5 and 175-180 around 0, 85-90 and 90-95 around 90, plus half of
    // their neighbours' widths makes 7.5 degrees each side.
    let near_axis = |i: usize| {
        let centre = (i as f64 + 0.5) * 180.0 / ANGLE_BINS as f64;
        let d = (centre % 90.0).min(90.0 - centre % 90.0);
        if d < 5.0 {
            1.0
        } else if d < 10.0 {
            0.5
        } else {
            0.0
        }
    };
    let axis: f64 = bins.iter().enumerate().map(|(i, &b)| b as f64 * near_axis(i)).sum();
    Ok(Borders { histogram, axis_excess: axis / points.max(1) as f64 * 6.0, points })
}

/// The direction bin of angle `theta` (radians), directions taken modulo 180 degrees.
fn direction_bin(theta: f64) -> usize {
    let theta = theta.rem_euclid(std::f64::consts::PI);
    ((theta / std::f64::consts::PI * ANGLE_BINS as f64) as usize).min(ANGLE_BINS - 1)
}

fn coefficient_of_variation(v: &[f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
    var.sqrt() / mean
}
