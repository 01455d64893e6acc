//! Statistics of sampled records: the standard deviation every record check and normalisation
//! in the workspace uses.

/// Population standard deviation of `x` about its mean, √(Σ(x − x̄)² / N), in two passes
/// (mean, then squared deviations summed in order). NaN when `x` is empty.
pub fn std_dev(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn std_dev_is_the_population_form_about_the_mean() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, population variance 4.
        assert_eq!(std_dev(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]), 2.0);
        assert_eq!(std_dev(&[3.5; 7]), 0.0);
        assert_eq!(std_dev(&[10.0, 12.0]), 1.0);
        assert!(std_dev(&[]).is_nan());
    }
}
