//! The estimator on the simulated two-mass reference axis (SPEC §4, paper §4.3–4.4, §5.1):
//! the slowed backward movement of cycle 2 with the injected torque, measured signals fed
//! sample by sample, the fitted Ĵ_l(θ) compared with the true J_l(θ).
//!
//! ε = RMS(Ĵ_l − J_l)/mean(J_l), evenly weighted over the stroke (2001 points). The bound a
//! degree-d polynomial can reach at all is the least-squares fit to the true J_l on the same
//! grid, ε_best(d), computed here independently (normal equations in the Legendre basis).

use ferrocam::estimate::{
    EstimatorConfig, FitConfig, InertiaEstimator, Measurement, RootSelection,
};
use ferrocam::freq::switching_inertia;
use ferrocam::load::{Load, PolynomialLoad, SliderCrank};
use ferrocam::reference;
use ferrocam::sim::{EstimationSettings, MeasurementConfig, Simulation, TwoMass};

const GRID: usize = 2000;

fn grid() -> impl Iterator<Item = f64> {
    (0..=GRID).map(|i| reference::STROKE * i as f64 / GRID as f64)
}

/// ε of `fit` against `truth` over the stroke.
fn epsilon(fit: &impl Load, truth: &impl Load) -> f64 {
    let (mut sq, mut sum) = (0.0, 0.0);
    for theta in grid() {
        let j = truth.inertia(theta).0;
        let e = fit.inertia(theta).0 - j;
        sq += e * e;
        sum += j;
    }
    let n = (GRID + 1) as f64;
    (sq / n).sqrt() / (sum / n)
}

/// The least-squares polynomial of degree `degree` to `truth` on the grid.
fn best_fit(truth: &impl Load, degree: usize) -> PolynomialLoad {
    let n = degree + 1;
    // Legendre P_0..P_d at φ and their power-series coefficients.
    let legendre = |phi: f64| {
        let mut p = vec![1.0, phi];
        for k in 1..degree {
            let k = k as f64;
            let next = ((2.0 * k + 1.0) * phi * p[k as usize] - k * p[k as usize - 1]) / (k + 1.0);
            p.push(next);
        }
        p.truncate(n);
        p
    };
    let mut a = vec![vec![0.0; n + 1]; n];
    for theta in grid() {
        let phi = 2.0 * theta / reference::STROKE - 1.0;
        let p = legendre(phi);
        let y = truth.inertia(theta).0;
        for i in 0..n {
            for j in 0..n {
                a[i][j] += p[i] * p[j];
            }
            a[i][n] += p[i] * y;
        }
    }
    gauss_jordan(&mut a);
    let c: Vec<f64> = (0..n).map(|i| a[i][n] / a[i][i]).collect();
    // Back to powers of φ: P_k as power series by the same recurrence.
    let mut series = vec![vec![0.0; n]; n];
    series[0][0] = 1.0;
    if n > 1 {
        series[1][1] = 1.0;
    }
    for k in 1..degree {
        let kf = k as f64;
        for i in 0..n {
            let shifted = if i > 0 { series[k][i - 1] } else { 0.0 };
            series[k + 1][i] = ((2.0 * kf + 1.0) * shifted - kf * series[k - 1][i]) / (kf + 1.0);
        }
    }
    let power: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|k| c[k] * series[k][i]).sum())
        .collect();
    PolynomialLoad::new(&power, reference::STROKE).unwrap()
}

#[allow(clippy::needless_range_loop)] // textbook Gauss–Jordan, indices read best
fn gauss_jordan(a: &mut [Vec<f64>]) {
    let n = a.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap();
        a.swap(col, piv);
        for row in 0..n {
            if row != col {
                let f = a[row][col] / a[col][col];
                for k in col..=n {
                    a[row][k] -= f * a[col][k];
                }
            }
        }
    }
}

/// What the discrete estimates did during a run.
#[derive(Debug, Default)]
struct Stats {
    /// Samples fitted from J_l2.
    upper_fitted: usize,
    /// Changes of x_sel.
    toggles: usize,
    /// Samples with x_th.
    in_band: usize,
    /// Fitted samples whose root is on the wrong side of J_ls for the true J_l there.
    wrong_side: usize,
}

/// Runs cycles 1–2 of the reference machine carrying `plant_load` with the estimation
/// movement at `frequency` [Hz] / `amplitude` [N·m], feeding `estimator`.
fn simulate<L: Load + Clone>(
    plant_load: L,
    frequency: f64,
    amplitude: f64,
    measurement: MeasurementConfig,
    estimator: &mut InertiaEstimator,
) -> Stats {
    let mut config = reference::simulation();
    config.estimation = Some(EstimationSettings {
        frequency,
        amplitude,
        ..reference::estimation()
    });
    config.measurement = measurement;
    let plant = TwoMass::new(&config.axis, plant_load.clone(), reference::STROKE).unwrap();
    let mut sim = Simulation::cheb5(config, plant, reference::load()).unwrap();
    let a = reference::axis();
    let omega = 2.0 * std::f64::consts::PI * frequency;
    let (jls, _) = switching_inertia(a.rotor_inertia, a.stiffness, a.damping, omega);
    let truth = plant_load;
    let mut stats = Stats::default();
    let mut upper = false;
    sim.run_cycles_with(2, |_, s| {
        let e = estimator.step(Measurement {
            position: s.theta_measured,
            speed: s.speed_measured,
            torque: s.torque_measured,
            estimating: s.flags.estimation,
        });
        if s.flags.estimation {
            stats.upper_fitted += usize::from(e.fitted && e.upper);
            stats.toggles += usize::from(e.upper != upper);
            stats.in_band += usize::from(e.threshold);
            stats.wrong_side +=
                usize::from(e.fitted && e.upper != (truth.inertia(e.position).0 > jls));
            upper = e.upper;
        }
    });
    stats
}

fn estimator(frequency: f64, degree: usize) -> InertiaEstimator {
    let axis = reference::axis();
    let cycle = reference::cycle();
    let omega = 2.0 * std::f64::consts::PI * frequency;
    // SPEC §4: J_l,max = 0.008867 kg·m².
    let selection = RootSelection::for_inertia_range(&axis, omega, 0.008867);
    // Eq. (26): N_BA = 10 t_BA / t_s.
    let movement_samples = 10.0 * cycle.t_ba / axis.sample_time;
    InertiaEstimator::new(&EstimatorConfig {
        axis,
        frequency,
        stroke: reference::STROKE,
        selection,
        fit: FitConfig::for_movement(degree, movement_samples),
    })
    .unwrap()
}

/// ε, ε_best, samples used and the run's statistics.
fn estimate(
    frequency: f64,
    amplitude: f64,
    degree: usize,
    measurement: MeasurementConfig,
) -> (f64, f64, usize, Stats) {
    let mut est = estimator(frequency, degree);
    let stats = simulate(
        reference::load(),
        frequency,
        amplitude,
        measurement,
        &mut est,
    );
    let fit = est.last_load().expect("x_est fell within cycle 2");
    let used = est.last_fit().unwrap().samples_used();
    let truth = reference::load();
    let eps = epsilon(&fit, &truth);
    let best = epsilon(&best_fit(&truth, degree), &truth);
    println!(
        "f = {frequency} Hz, A = {amplitude} N·m, degree {degree}, noise {}: ε = {eps:.4} (best degree-{degree} fit {best:.4}), {used} samples, {stats:?}",
        measurement != MeasurementConfig::IDEAL
    );
    (eps, best, used, stats)
}

/// Degree 5, 80 Hz, A = 5 N·m, N = 50, no noise: ε ≤ 0.028 (paper: ≈ 0.03 on its machine;
/// best degree-5 fit 0.0206, RLS-with-forgetting floor ≈ 0.025).
#[test]
fn degree_5_at_80_hz() {
    let (eps, best, used, stats) = estimate(80.0, 5.0, 5, MeasurementConfig::IDEAL);
    // The brief's 0.0206 came from another grid; 5e-4 covers the difference.
    assert!((best - 0.0206).abs() < 5e-4, "best degree-5 fit {best}");
    assert!(eps >= best, "cannot beat the least-squares fit");
    assert!(eps <= 0.028, "ε = {eps}");
    assert!(used > 2000, "{used} samples");
    // At 80 Hz the stroke stays below J_ls (SPEC §4): J_l1 throughout, no band.
    assert_eq!(
        (stats.upper_fitted, stats.toggles, stats.in_band),
        (0, 0, 0)
    );
}

/// With the noise preset (2^20-count encoder, speed by differences, σ = 0.1 N·m on the
/// torque): ε ≤ 0.035.
#[test]
fn degree_5_at_80_hz_with_noise() {
    let (eps, _, _, _) = estimate(80.0, 5.0, 5, MeasurementConfig::REALISTIC);
    assert!(eps <= 0.035, "ε = {eps}");
}

/// Degree 7 without noise: ε ≤ 0.01.
#[test]
fn degree_7_at_80_hz() {
    let (eps, best, _, _) = estimate(80.0, 5.0, 7, MeasurementConfig::IDEAL);
    assert!(eps >= best);
    assert!(eps <= 0.01, "ε = {eps}");
}

/// 160 Hz, A = 2.5 N·m, N = 25: the stroke crosses J_ls = 0.004185 kg·m² twice and the
/// switching scheme is needed; degree 5 without noise: ε ≤ 0.03.
#[test]
fn degree_5_at_160_hz_with_switching() {
    let (eps, _, used, stats) = estimate(160.0, 2.5, 5, MeasurementConfig::IDEAL);
    assert!(eps <= 0.03, "ε = {eps}");
    // SPEC §4: about half the stroke needs J_l2 (fewer samples: the slowed movement spends
    // most of them near the dead centres, where J_l < J_ls); x_sel goes up and back down,
    // and every fitted sample took the root on the true side of J_ls.
    assert_eq!(stats.toggles, 2, "{stats:?}");
    assert!(stats.upper_fitted > used / 5, "{stats:?} of {used}");
    assert!(stats.in_band > 0);
    assert_eq!(stats.wrong_side, 0, "{stats:?}");
}

/// Paper §5.2: the sledge mass grows by 20 % between two estimation movements. The fit of
/// the first movement after the change matches the new mechanism as well as the first fit
/// matched the old one, because the fit's samples were cleared at the falling edge of x_est.
#[test]
fn payload_change_is_captured_by_the_next_movement() {
    let mut heavy_geometry = reference::geometry();
    heavy_geometry.sledge_mass *= 1.2;
    let heavy = SliderCrank::new(heavy_geometry, [0.0, 0.0]).unwrap();
    let light = reference::load();
    let mut est = estimator(80.0, 5);
    simulate(light, 80.0, 5.0, MeasurementConfig::IDEAL, &mut est);
    let before = est.last_load().unwrap();
    simulate(heavy, 80.0, 5.0, MeasurementConfig::IDEAL, &mut est);
    let after = est.last_load().unwrap();
    let (e_before, e_after) = (epsilon(&before, &light), epsilon(&after, &heavy));
    let stale = epsilon(&before, &heavy);
    println!(
        "payload change: ε before {e_before:.4}, after {e_after:.4}, old fit on new load {stale:.4}"
    );
    assert!(e_after <= 0.028, "ε after the change {e_after}");
    assert!(
        stale > 3.0 * e_after,
        "the change is not visible: {stale} vs {e_after}"
    );
}
