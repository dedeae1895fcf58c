//! Invariants over many random inputs (proptest).

use crate::util::*;
use pglab_core::exact::critic::Basis;
use pglab_core::policy::softmax_row;
use pglab_core::settings::Schedule;
use pglab_core::{Critic, CriticBasis, FeatureSet, Recipe, Settings, Simulation, World, WorldSpec};
use proptest::prelude::*;

fn finite_theta_row() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(prop_oneof![
        -1e6..1e6f64,
        -50.0..50.0f64,
        Just(1e6),
        Just(-1e6)
    ])
}

fn feature_set() -> impl Strategy<Value = FeatureSet> {
    (0usize..4).prop_map(|i| FeatureSet::ALL[i])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn softmax_is_a_distribution(row in finite_theta_row()) {
        let p = softmax_row(&row);
        prop_assert!(p.iter().all(|&x| (0.0..=1.0).contains(&x)));
        prop_assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let (amax, _) = row.iter().enumerate().fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
        prop_assert!(p.iter().all(|&x| x <= p[amax]));
    }

    #[test]
    fn visitation_is_nonnegative_and_values_bounded(seed in 0u64..1000, scale in 0.0..20.0f64, set in feature_set()) {
        let at = At::random(&World::classic(), set, seed, scale);
        prop_assert!(at.eval.d.iter().all(|&x| x >= 0.0 && x.is_finite()));
        // |V| <= 1 since the only rewards are +-1, once.
        prop_assert!(at.eval.v.iter().all(|&x| x.abs() <= 1.0 + 1e-12));
    }

    #[test]
    fn extreme_theta_stays_finite(seed in 0u64..500, set in feature_set()) {
        let w = World::classic();
        let k = pglab_core::Features::new(set, &w).dim();
        let theta: Vec<f64> = random_vec(k, seed, 1.0).iter().map(|x| x.signum() * 1e6).collect();
        let at = At::new(&w, set, theta);
        prop_assert!(at.eval.j.is_finite());
        for critic in Critic::ALL {
            let est = pglab_core::estimators::estimate(
                critic,
                at.oracle(),
                Basis::Axes,
                pglab_core::SampleOptions { episodes: 2, horizon: 200, baseline: seed % 2 == 0 , discount_score: true},
                &mut pglab_core::rng::generator(seed),
            );
            prop_assert!(est.g_hat.iter().all(|x| x.is_finite()), "{critic:?}");
        }
    }

    #[test]
    fn any_alpha_never_leaves_nan(alpha in prop_oneof![0.1..1.0f64, 1.0..1e3f64, Just(0.1), Just(1e3)], critic in 0usize..6, set in feature_set(), corridor: bool, steps in 1u64..30) {
        let settings = Settings { critic: Critic::ALL[critic], alpha, episodes: 1, seed: 3, ..Settings::default() };
        let world = if corridor { World::corridor() } else { World::classic() };
        let mut sim = Simulation::new(world, set, settings).unwrap();
        for _ in 0..steps {
            let before = (sim.theta().to_vec(), sim.step_count());
            if sim.step().is_err() {
                // A refused step leaves the run as it was.
                prop_assert_eq!(&before.0, &sim.theta().to_vec());
                prop_assert_eq!(before.1, sim.step_count());
            }
            prop_assert!(sim.theta().iter().all(|t| t.is_finite()));
            prop_assert!(sim.ret().is_finite());
            if let Some(r) = sim.last_record() {
                prop_assert!(r.alignment.is_none_or(|c| (-1.0..=1.0).contains(&c)));
                prop_assert!(r.critic_error.is_none_or(|e| e.is_finite() && e >= 0.0));
            }
        }
    }

    #[test]
    fn recipes_round_trip_through_both_codecs(seed in 0u64..1_000_000, critic in 0usize..6, set in feature_set(), alpha in pglab_core::settings::MIN_ALPHA..pglab_core::settings::MAX_ALPHA, tau in 0.5..1e4f64, shrink: bool, steps in 0u64..50) {
        let mut r = Recipe::fresh(None);
        r.features = set;
        r.start = Settings { critic: Critic::ALL[critic], alpha, tau, seed, schedule: if shrink { Schedule::Shrinking } else { Schedule::Constant }, critic_features: CriticBasis::Set(FeatureSet::Coords), ..Settings::default() };
        r.steps = steps;
        if seed % 3 == 0 {
            r.world = WorldSpec::corridor();
        }
        let back = Recipe::from_json(&r.to_json()).unwrap();
        prop_assert_eq!(&back, &r);
        let link = Recipe::from_query(&r.to_query(), &[], u64::MAX);
        prop_assert!(link.notices.is_empty(), "{:?}", link.notices);
        prop_assert_eq!(link.recipe.unwrap(), r);
    }
}
