//! A radix-2 fast Fourier transform, enough for power spectra of square images.

use std::f64::consts::PI;

/// Transforms `re`, `im` in place (length a power of two); unnormalised, forward.
pub fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    assert!(n.is_power_of_two() && im.len() == n, "a power of two");
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let angle = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (angle * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len *= 2;
    }
}

/// The power spectrum `|F(k)|^2` of a real `n` x `n` image (row after row), same layout, with
/// frequency 0 at index 0.
#[must_use]
pub fn power_2d(image: &[f64], n: usize) -> Vec<f64> {
    let mut re = image.to_vec();
    let mut im = vec![0.0; n * n];
    for row in 0..n {
        fft(&mut re[row * n..(row + 1) * n], &mut im[row * n..(row + 1) * n]);
    }
    let (mut cr, mut ci) = (vec![0.0; n], vec![0.0; n]);
    for col in 0..n {
        for row in 0..n {
            cr[row] = re[row * n + col];
            ci[row] = im[row * n + col];
        }
        fft(&mut cr, &mut ci);
        for row in 0..n {
            re[row * n + col] = cr[row];
            im[row * n + col] = ci[row];
        }
    }
    re.iter().zip(&im).map(|(a, b)| a * a + b * b).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cosine_has_two_spikes() {
        let n = 64;
        let mut re: Vec<f64> = (0..n).map(|i| (2.0 * PI * 5.0 * i as f64 / n as f64).cos()).collect();
        let mut im = vec![0.0; n];
        fft(&mut re, &mut im);
        for (k, (a, b)) in re.iter().zip(&im).enumerate() {
            let magnitude = (a * a + b * b).sqrt();
            let want = if k == 5 || k == n - 5 { n as f64 / 2.0 } else { 0.0 };
            assert!((magnitude - want).abs() < 1e-9, "bin {k}: {magnitude}");
        }
    }

    #[test]
    fn parseval_holds_in_2d() {
        let n = 16;
        let image: Vec<f64> = (0..n * n).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
        let energy: f64 = image.iter().map(|v| v * v).sum();
        let spectrum: f64 = power_2d(&image, n).iter().sum::<f64>() / (n * n) as f64;
        assert!((energy - spectrum).abs() < 1e-6 * energy);
    }
}
