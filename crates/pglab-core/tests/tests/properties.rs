//! Invariants over many random inputs (proptest).

use crate::util::*;
use pglab_core::policy::softmax_row;
use pglab_core::{Critic, Settings, Simulation, World};
use proptest::prelude::*;

fn finite_theta_row() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(prop_oneof![
        -1e6..1e6f64,
        -50.0..50.0f64,
        Just(1e6),
        Just(-1e6)
    ])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn softmax_is_a_distribution(row in finite_theta_row()) {
        let p = softmax_row(&row);
        prop_assert!(p.iter().all(|&x| (0.0..=1.0).contains(&x)));
        prop_assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // The largest preference gets the largest probability.
        let (amax, _) = row.iter().enumerate().fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
        prop_assert!(p.iter().all(|&x| x <= p[amax]));
    }

    #[test]
    fn visitation_is_nonnegative_and_values_bounded(seed in 0u64..1000, scale in 0.0..20.0f64) {
        let w = World::classic();
        let theta = random_theta(&w, seed, scale);
        let (_, eval) = solve(&w, &theta);
        prop_assert!(eval.d.iter().all(|&x| x >= 0.0 && x.is_finite()));
        // |V| <= 1 since the only rewards are +-1, once.
        prop_assert!(eval.v.iter().all(|&x| x.abs() <= 1.0 + 1e-12));
    }

    #[test]
    fn extreme_theta_stays_finite(seed in 0u64..500) {
        let w = World::classic();
        let theta: Vec<f64> = random_theta(&w, seed, 1.0).iter().map(|x| x.signum() * 1e6).collect();
        let (policy, eval) = solve(&w, &theta);
        prop_assert!(eval.j.is_finite());
        for critic in Critic::ALL {
            let est = pglab_core::estimators::estimate(
                critic,
                pglab_core::Exact { world: &w, policy: &policy, eval: &eval },
                pglab_core::SampleOptions { episodes: 2, horizon: 200, baseline: seed % 2 == 0 },
                &mut pglab_core::rng::generator(seed),
            );
            prop_assert!(est.g_hat.iter().all(|x| x.is_finite()), "{critic:?}");
        }
    }

    #[test]
    fn any_alpha_never_leaves_nan(alpha in prop_oneof![1e-12..1.0f64, 1.0..1e6f64, Just(1e6)], critic in 0usize..4, steps in 1u64..40) {
        let settings = Settings { critic: Critic::ALL[critic], baseline: true, alpha, episodes: 1, horizon: 200, seed: 3 };
        let mut sim = Simulation::new(World::classic(), settings).unwrap();
        for _ in 0..steps {
            let _ = sim.step();
            prop_assert!(sim.theta().iter().all(|t| t.is_finite()));
            prop_assert!(sim.ret().is_finite());
            if let Some(r) = sim.last_record() {
                prop_assert!(r.alignment.is_none_or(|c| (-1.0..=1.0).contains(&c)));
            }
        }
    }

    #[test]
    fn a_seed_fixes_a_run(seed in 0u64..1_000_000, baseline: bool) {
        let run = || {
            let settings = Settings { critic: Critic::Sampled, baseline, alpha: 5.0, episodes: 2, horizon: 200, seed };
            let mut s = Simulation::new(World::classic(), settings).unwrap();
            s.run(5).unwrap();
            (s.theta().to_vec(), s.ret())
        };
        prop_assert_eq!(run(), run());
    }
}
