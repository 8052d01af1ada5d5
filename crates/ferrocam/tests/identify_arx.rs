//! ARX least squares and instrumental variables on data generated from a known discrete
//! system: the order-2 IV model of Bäckström (2014), eq. (4.10) as SPEC reads it,
//! y_{k+1} = 1.4453 y_k − 0.4596 y_{k−1} + 0.1915 u_k − 0.1770 u_{k−1}, driven by a zero-mean
//! PRBS held for 10 samples.

use ferrocam::identify::arx::{
    ArxEstimate, ArxModel, IoData, instrument, instrumental_variables, least_squares,
};
use ferrocam::identify::validate::validate;
use ferrocam::sim::{Prbs, SplitMix64};

const A: [f64; 2] = [1.4453, -0.4596];
const B: [f64; 2] = [0.1915, -0.1770];
const H: f64 = 1e-4;
const N: usize = 20_000;

fn truth() -> ArxModel {
    ArxModel::new(A.to_vec(), B.to_vec(), H).unwrap()
}

fn prbs_input(seed: u32) -> Vec<f64> {
    let mut p = Prbs::new(15, 10, seed).unwrap();
    (0..N).map(|_| p.next_sample()).collect()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Equation noise w_{k+1} ~ N(0, σ²) added inside the recursion (the ARX noise model).
fn white_equation_noise(seed: u64, sigma: f64) -> (Vec<f64>, Vec<f64>) {
    let u = prbs_input(seed as u32);
    let mut rng = SplitMix64::new(seed);
    let mut y = vec![0.0; N];
    for k in 1..N - 1 {
        y[k + 1] =
            A[0] * y[k] + A[1] * y[k - 1] + B[0] * u[k] + B[1] * u[k - 1] + sigma * rng.normal();
    }
    (u, y)
}

/// Output noise v through 1/(1 − 0.9 z⁻¹), scaled to `fraction` of the noise-free output's
/// RMS.
fn coloured_output_noise(seed: u64, fraction: f64) -> (Vec<f64>, Vec<f64>) {
    let u = prbs_input(seed as u32);
    let clean = truth().simulate(&u, &[]);
    let mut rng = SplitMix64::new(seed ^ 0xABCD);
    let mut v = vec![0.0; N];
    for k in 1..N {
        v[k] = 0.9 * v[k - 1] + rng.normal();
    }
    let gain = fraction * rms(&clean) / rms(&v);
    let y = clean.iter().zip(&v).map(|(c, n)| c + gain * n).collect();
    (u, y)
}

/// (θ̂ − θ)/SE per parameter.
fn bias_in_standard_errors(fit: &ArxEstimate) -> Vec<f64> {
    let truth: Vec<f64> = A.iter().chain(&B).copied().collect();
    fit.model
        .parameters()
        .iter()
        .zip(&truth)
        .zip(fit.standard_errors())
        .map(|((est, t), se)| (est - t) / se)
        .collect()
}

/// With white equation noise the LS estimate is unbiased and its covariance right: each
/// parameter within 3 standard errors (all four at once: ≈ 99 % for a correct estimator;
/// the seeds are fixed). Five seeds, so a wrong covariance (too small) would show.
#[test]
fn least_squares_is_unbiased_with_white_equation_noise() {
    let mut worst: f64 = 0.0;
    for seed in 1..=5 {
        let (u, y) = white_equation_noise(seed, 0.01);
        let fit = least_squares(&IoData::new(&u, &y).unwrap(), 2, H).unwrap();
        let z = bias_in_standard_errors(&fit);
        worst = z.iter().fold(worst, |w, v| w.max(v.abs()));
        assert!(z.iter().all(|v| v.abs() < 3.0), "seed {seed}: {z:?}");
        // σ̂ estimates the noise's σ = 0.01 (relative SE 1/√(2N) = 0.5 %).
        assert!(
            (fit.residual_sigma / 0.01 - 1.0).abs() < 0.03,
            "{}",
            fit.residual_sigma
        );
    }
    // Not too good either: a covariance 10× too large would keep every |z| < 0.5.
    assert!(worst > 0.5, "{worst}");
}

/// Coloured output noise (4 % of the output RMS through 1/(1 − 0.9 z⁻¹)) biases least
/// squares of order 2 by many standard errors; instrumental variables with the
/// instruments of eq. (2.32) (an order-30 LS model of a first data set simulated on a
/// second one's input) are not biased. On a third data set the cross-correlation test
/// rejects the LS model and accepts the IV one.
#[test]
fn instrumental_variables_remove_the_bias_of_coloured_noise() {
    let (u1, y1) = coloured_output_noise(11, 0.04);
    let (u2, y2) = coloured_output_noise(12, 0.04);
    let (u3, y3) = coloured_output_noise(13, 0.04);
    let est = IoData::new(&u1, &y1).unwrap();
    let second = IoData::new(&u2, &y2).unwrap();
    let check = IoData::new(&u3, &y3).unwrap();

    let ls = least_squares(&second, 2, H).unwrap();
    let ls_bias = bias_in_standard_errors(&ls);
    let high = least_squares(&est, 30, H).unwrap();
    let z = instrument(&high.model, &second).unwrap();
    let iv = instrumental_variables(&second, &z, 2, H).unwrap();
    let iv_bias = bias_in_standard_errors(&iv);
    println!(
        "LS order 2 bias [SE]: {ls_bias:.2?}, a = {:?}",
        ls.model.a()
    );
    println!(
        "IV order 2 bias [SE]: {iv_bias:.2?}, a = {:?}",
        iv.model.a()
    );
    // LS: the a-parameters are off by more than 5 standard errors.
    assert!(
        ls_bias[0].abs() > 5.0 && ls_bias[1].abs() > 5.0,
        "{ls_bias:?}"
    );
    // IV: every parameter within 3 standard errors.
    assert!(iv_bias.iter().all(|v| v.abs() < 3.0), "{iv_bias:?}");

    let v_ls = validate(&ls.model, &check).unwrap();
    let v_iv = validate(&iv.model, &check).unwrap();
    println!(
        "cross-correlation statistic: LS {:.1}, IV {:.1} (95 % threshold {:.1}); lags outside: LS {}, IV {}",
        v_ls.cross_statistic,
        v_iv.cross_statistic,
        v_iv.cross_threshold_95,
        v_ls.cross_outside_95(),
        v_iv.cross_outside_95()
    );
    assert!(
        v_ls.cross_rejected(),
        "LS accepted: {}",
        v_ls.cross_statistic
    );
    assert!(
        !v_iv.cross_rejected(),
        "IV rejected: {}",
        v_iv.cross_statistic
    );
    // The true model on the same data is accepted too, with the same coloured residuals.
    assert!(!validate(&truth(), &check).unwrap().cross_rejected());
}

/// Noise-free data of the order-2 system: LS of order 2 returns it to rounding, and the
/// step response and simulation are the model's own.
#[test]
fn exact_data_exact_model() {
    let u = prbs_input(3);
    let y = truth().simulate(&u, &[]);
    let fit = least_squares(&IoData::new(&u, &y).unwrap(), 2, H).unwrap();
    for (e, t) in fit.model.parameters().iter().zip(A.iter().chain(&B)) {
        assert!((e - t).abs() < 1e-10, "{e} vs {t}");
    }
    let step = truth().step_response(4);
    assert_eq!(step[0], 0.0);
    assert!((step[1] - B[0]).abs() < 1e-15);
    assert!((step[2] - (A[0] * B[0] + B[0] + B[1])).abs() < 1e-15);
    // Steady state: the DC gain (b1 + b2)/(1 − a1 − a2).
    let long = truth().step_response(5000);
    let dc = (B[0] + B[1]) / (1.0 - A[0] - A[1]);
    assert!((long[4999] - dc).abs() < 1e-9 * dc.abs());
    assert!((truth().transfer_function().dc_gain().unwrap() - dc).abs() < 1e-12 * dc.abs());
}
