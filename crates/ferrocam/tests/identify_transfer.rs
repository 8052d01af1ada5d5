//! Zero-order-hold c2d and d2c: the order-2 IV model of Bäckström (2014), eq. (4.10)–(4.11)
//! as SPEC reads them, the round trip c2d∘d2c, and independent checks (the discrete step
//! response against the continuous one sampled, poles mapped by e^{ph}).

use ferrocam::identify::IdentifyError;
use ferrocam::identify::arx::ArxModel;
use ferrocam::identify::transfer::{ContinuousTf, DiscreteTf, roots};
use ferrocam::numerics::Complex;
use proptest::prelude::*;

const H: f64 = 1e-4;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// SPEC §8: the order-2 IV model H(z) = (0.1915 z − 0.1770)/(z² − 1.4453 z + 0.4596) at
/// h = 0.1 ms is the ZOH sampling of (2646 s + 2.089·10⁶)/(s² + 7774 s + 2.061·10⁶), poles
/// −274.8 and −7499 s⁻¹ (the figures as printed there, to their last digit: ± half a unit
/// of it).
#[test]
fn d2c_of_the_thesis_model() {
    let model = ArxModel::new(vec![1.4453, -0.4596], vec![0.1915, -0.1770], H).unwrap();
    let g = model.transfer_function().d2c().unwrap();
    let (num, den) = (g.numerator(), g.denominator());
    assert_eq!(den.len(), 3);
    assert!(close(num[0], 2646.0, 0.5), "{num:?}");
    assert!(close(num[1], 2.089e6, 0.0005e6), "{num:?}");
    assert!(close(den[1], 7774.0, 0.5), "{den:?}");
    assert!(close(den[2], 2.061e6, 0.0005e6), "{den:?}");
    let poles = g.poles().unwrap();
    assert!(
        close(poles[0].re, -7499.0, 0.5) && poles[0].im == 0.0,
        "{poles:?}"
    );
    assert!(
        close(poles[1].re, -274.8, 0.05) && poles[1].im == 0.0,
        "{poles:?}"
    );
    // The zero and the DC gain, which zero-order hold keeps: G(0) = H(1).
    let zeros = g.zeros().unwrap();
    assert!(close(zeros[0].re, -2.089e6 / 2646.0, 1.0), "{zeros:?}");
    let dc = model.transfer_function().dc_gain().unwrap();
    assert!((g.dc_gain().unwrap() / dc - 1.0).abs() < 1e-12);
}

/// SPEC §8: c2d of the thesis's eq. (4.11), (2752 s + 2.100·10⁶)/(s² + 7667 s + 2.099·10⁶),
/// at 0.1 ms is (0.1998 z − 0.1851)/(z² − 1.4499 z + 0.4645).
#[test]
fn c2d_of_the_thesis_continuous_model() {
    let g = ContinuousTf::new(vec![2752.0, 2.100e6], vec![1.0, 7667.0, 2.099e6]).unwrap();
    let h = g.c2d(H).unwrap();
    let (num, den) = (h.numerator(), h.denominator());
    assert!(
        close(num[0], 0.1998, 0.00005) && close(num[1], -0.1851, 0.00005),
        "{num:?}"
    );
    assert!(
        close(den[1], -1.4499, 0.00005) && close(den[2], 0.4645, 0.00005),
        "{den:?}"
    );
}

/// Independent check of c2d: the discrete step response equals the continuous one at the
/// sampling instants (zero-order hold is exact for a step). The continuous step response of
/// a system with simple real poles is G(0) + Σ r_i e^{p_i t}/p_i.
#[test]
fn c2d_samples_the_step_response_exactly() {
    // G(s) = (3 s + 2000)/((s + 100)(s + 1500)): residues at −100 and −1500.
    let g = ContinuousTf::new(vec![3.0, 2000.0], vec![1.0, 1600.0, 150_000.0]).unwrap();
    let h = g.c2d(H).unwrap();
    let model = ArxModel::new(
        h.denominator()[1..].iter().map(|a| -a).collect(),
        h.numerator().to_vec(),
        H,
    )
    .unwrap();
    let step = model.step_response(200);
    let (p1, p2) = (-100.0, -1500.0);
    let r1 = (3.0 * p1 + 2000.0) / (p1 - p2);
    let r2 = (3.0 * p2 + 2000.0) / (p2 - p1);
    for (k, y) in step.iter().enumerate() {
        let t = k as f64 * H;
        let exact = 2000.0 / 150_000.0 + r1 * (p1 * t).exp() / p1 + r2 * (p2 * t).exp() / p2;
        assert!((y - exact).abs() < 1e-13, "k = {k}: {y} vs {exact}");
    }
}

/// Poles that have no continuous equivalent, and repeated ones, are refused by name.
#[test]
fn d2c_refuses_what_it_cannot_map() {
    let at_origin = DiscreteTf::new(vec![1.0], vec![1.0, -0.5, 0.0], H).unwrap();
    assert!(matches!(
        at_origin.d2c(),
        Err(IdentifyError::NoContinuousPole {
            reason: "at the origin",
            ..
        })
    ));
    let negative = DiscreteTf::new(vec![1.0], vec![1.0, 0.3], H).unwrap();
    let err = negative.d2c().unwrap_err();
    assert!(err.to_string().contains("negative real axis"), "{err}");
    let repeated = DiscreteTf::new(vec![1.0], vec![1.0, -1.6, 0.64], H).unwrap();
    assert!(matches!(
        repeated.d2c(),
        Err(IdentifyError::RepeatedPole { .. })
    ));
    assert!(DiscreteTf::new(vec![1.0, 2.0, 3.0], vec![1.0, 0.5], H).is_err());
    assert!(DiscreteTf::new(vec![1.0], vec![0.0, 0.0], H).is_err());
}

/// Roots of a polynomial with known roots, including a complex pair and a high degree.
#[test]
fn roots_of_known_polynomials() {
    // (x − 1)(x + 2)(x² + 2x + 5): roots 1, −2, −1 ± 2j.
    let r = roots(&[1.0, 3.0, 5.0, 1.0, -10.0]).unwrap();
    let want = [
        Complex::new(-2.0, 0.0),
        Complex::new(-1.0, -2.0),
        Complex::new(-1.0, 2.0),
        Complex::new(1.0, 0.0),
    ];
    for (a, b) in r.iter().zip(&want) {
        assert!((*a - *b).abs() < 1e-13, "{r:?}");
    }
    // Π_{k=1}^{30} (x − 0.9 e^{jπk/31}) … a degree-30 polynomial with roots on a circle:
    // the roots of x³⁰ − 0.9³⁰·… are known in closed form for x^30 = c: radius c^(1/30).
    let mut p = vec![0.0; 31];
    p[0] = 1.0;
    p[30] = -0.5;
    let r = roots(&p).unwrap();
    assert_eq!(r.len(), 30);
    for z in &r {
        assert!((z.abs() - 0.5f64.powf(1.0 / 30.0)).abs() < 1e-12, "{z:?}");
    }
}

/// Discrete systems with random stable poles in the right half of the unit disc — three
/// real ones, or a real one and a complex pair — at least 0.1 apart, and random numerators.
/// (Partial fractions lose accuracy as rounding / (pole distance)²: three real poles 0.036
/// apart come back within 3e-9.)
fn stable_system() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (
        0.05f64..0.999,
        0.05f64..0.999,
        0.05f64..0.999,
        0.05f64..2.5,
        prop::collection::vec(-2.0f64..2.0, 3),
        any::<bool>(),
    )
        .prop_map(|(a, b, c, angle, num, complex)| {
            let poles = if complex {
                // a real, and c e^{±j angle} (radius c).
                vec![
                    Complex::new(a, 0.0),
                    Complex::new(c * angle.cos(), c * angle.sin()),
                    Complex::new(c * angle.cos(), -c * angle.sin()),
                ]
            } else {
                vec![
                    Complex::new(a, 0.0),
                    Complex::new(b, 0.0),
                    Complex::new(c, 0.0),
                ]
            };
            (num, poles)
        })
        .prop_filter("poles at least 0.1 apart", |(_, p)| {
            (0..3).all(|i| (i + 1..3).all(|j| (p[i] - p[j]).abs() >= 0.1))
        })
        .prop_map(|(num, p)| {
            // (z − p0)(z − p1)(z − p2), real by construction.
            let s1 = p[0] + p[1] + p[2];
            let s2 = p[0] * p[1] + p[0] * p[2] + p[1] * p[2];
            let s3 = p[0] * p[1] * p[2];
            (num, vec![1.0, -s1.re, s2.re, -s3.re])
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn c2d_of_d2c_is_the_identity((num, den) in stable_system()) {
        let h = DiscreteTf::new(num, den, H).unwrap();
        let g = h.d2c().unwrap();
        let back = g.c2d(H).unwrap();
        // Numerators aligned by power (a zero leading coefficient comes back as rounding).
        let n = h.numerator();
        let pad = |v: &[f64]| {
            let mut p = vec![0.0; 3 - v.len()];
            p.extend_from_slice(v);
            p
        };
        for (a, b) in pad(back.numerator()).iter().zip(pad(n)) {
            prop_assert!((a - b).abs() < 1e-9, "{:?} vs {:?}, den {:?}", back.numerator(), n, h.denominator());
        }
        for (a, b) in back.denominator().iter().zip(h.denominator()) {
            prop_assert!((a - b).abs() < 1e-9, "{:?} vs {:?}", back.denominator(), h.denominator());
        }
        // Each continuous pole maps onto a discrete one: e^{ph} = z.
        let zs = h.poles().unwrap();
        for p in g.poles().unwrap() {
            let z = p.scale(H).exp();
            prop_assert!(zs.iter().any(|w| (*w - z).abs() < 1e-9));
        }
    }
}
