//! Wall-clock medians of one exact evaluation (V, Q, A, d) on the benchmark worlds, as JSON
//! lines: `cargo run --release -p pglab-core --example bench_solve`. Each line has the world,
//! its live cells, the median milliseconds of `evaluate` (the dispatch), of the sparse and of
//! the banded solve, and of building the world with its symbolic analysis.
//! `-- --crossover` instead times both solvers on open fields of 6 x 6 to 24 x 24, with the
//! banded work n cols^2 that `Method::for_world` compares with its threshold.
//! `-- --orderings` times the factorisation and both solves in each fill-reducing order.
//! `-- --steps DIR` times one whole true-gradient step and writes each run's recipe to DIR
//! (`scripts/bench-solve-page.mjs` times the same steps in the page).
#![allow(missing_docs, clippy::unwrap_used)]

#[path = "bench_worlds/mod.rs"]
mod bench_worlds;

use std::hint::black_box;
use std::time::Instant;

use pglab_core::exact::sparse::{Numeric, Ordering, Symbolic};
use pglab_core::simulation::Simulation;
use pglab_core::{evaluate, evaluate_with, Method, Recipe, World};

/// Median milliseconds of `f` over at least 7 runs and about `budget` seconds.
fn median_ms(budget: f64, mut f: impl FnMut()) -> f64 {
    f(); // warm the caches and the solver's buffers
    let mut times = Vec::new();
    let start = Instant::now();
    while times.len() < 7 || (start.elapsed().as_secs_f64() < budget && times.len() < 20_000) {
        let t = Instant::now();
        f();
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    if std::env::args().any(|a| a == "--crossover") {
        for k in (6..=24).step_by(2) {
            let w = bench_worlds::open_field(k);
            let p = bench_worlds::policy(&w);
            let banded = median_ms(0.3, || {
                black_box(evaluate_with(&w, &p, Method::Banded).unwrap());
            });
            let sparse = median_ms(0.3, || {
                black_box(evaluate_with(&w, &p, Method::Sparse).unwrap());
            });
            let n = w.n_states();
            println!(
                "{{\"side\": {k}, \"band_work\": {}, \"banded_ms\": {banded:.5}, \"sparse_ms\": {sparse:.5}, \"chosen\": \"{:?}\"}}",
                n * k * k,
                Method::for_world(&w)
            );
        }
        return;
    }
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--steps") {
        // One true-gradient step of the whole run (estimate, update, exact solve) on every
        // world from 20 x 20, and the run's recipe written to DIR (for the page's benchmark,
        // which times the same step in Chromium).
        let dir = std::path::PathBuf::from(args.get(i + 1).expect("--steps DIR"));
        std::fs::create_dir_all(&dir).unwrap();
        for (name, w) in bench_worlds::worlds() {
            if w.rows() < 20 {
                continue;
            }
            let mut recipe = Recipe::fresh(None);
            recipe.world = w.spec().clone();
            let file = dir.join(format!("{}.json", name.replace(' ', "-")));
            std::fs::write(&file, recipe.to_json()).unwrap();
            let mut sim = Simulation::from_recipe(&recipe).unwrap();
            let ms = median_ms(1.0, || {
                black_box(sim.step().unwrap());
            });
            println!(
                "{{\"world\": \"{name}\", \"live\": {}, \"step_ms\": {ms:.4}, \"recipe\": \"{}\"}}",
                w.live_states().len(),
                file.display()
            );
        }
        return;
    }
    if std::env::args().any(|a| a == "--orderings") {
        // Both fill-reducing orders on every world: the factorisation and both solves.
        for (name, w) in bench_worlds::worlds() {
            let p = bench_worlds::policy(&w);
            let n = w.n_states();
            let (r, e) = (vec![0.5; n], vec![1.0; n]);
            let (mut v, mut d) = (vec![0.0; n], vec![0.0; n]);
            let mut line = format!(
                "{{\"world\": \"{name}\", \"chosen\": \"{:?}\"",
                Symbolic::new(&w).ordering()
            );
            for ordering in [Ordering::NestedDissection, Ordering::MinimumDegree] {
                let t = Instant::now();
                let sym = Symbolic::with_ordering(&w, ordering);
                let analyse = t.elapsed().as_secs_f64() * 1e3;
                let mut num = Numeric::new(&sym);
                let ms = median_ms(0.5, || {
                    num.factor(&sym, w.gamma(), &p).unwrap();
                    num.solve(&sym, &r, &mut v);
                    num.solve_transposed(&sym, &e, &mut d);
                });
                line += &format!(
                    ", \"{ordering:?}\": {{\"ms\": {ms:.4}, \"analyse_ms\": {analyse:.2}, \"fronts\": {}, \"entries\": {}, \"flops\": {:.0}}}",
                    sym.fronts(),
                    sym.factor_entries(),
                    sym.factor_flops()
                );
            }
            println!("{line}}}");
        }
        return;
    }
    for (name, w) in bench_worlds::worlds() {
        let p = bench_worlds::policy(&w);
        let auto = median_ms(1.0, || {
            black_box(evaluate(&w, &p).unwrap());
        });
        let sparse = median_ms(1.0, || {
            black_box(evaluate_with(&w, &p, Method::Sparse).unwrap());
        });
        let banded = median_ms(1.0, || {
            black_box(evaluate_with(&w, &p, Method::Banded).unwrap());
        });
        // A new world, its symbolic analysis and the numeric buffers.
        let spec = w.spec().clone();
        let setup = median_ms(0.5, || {
            let w = World::new(spec.clone()).unwrap();
            let sym = Symbolic::new(&w);
            black_box(Numeric::new(&sym));
        });
        let sym = Symbolic::new(&w);
        println!(
            "{{\"world\": \"{name}\", \"live\": {}, \"method\": \"{:?}\", \"evaluate_ms\": {auto:.5}, \"sparse_ms\": {sparse:.5}, \"banded_ms\": {banded:.5}, \"setup_ms\": {:.5}, \"factor_entries\": {}, \"gflops\": {:.2}, \"ordering\": \"{:?}\"}}",
            w.live_states().len(),
            Method::for_world(&w),
            setup,
            sym.factor_entries(),
            sym.factor_flops() / sparse / 1e6,
            sym.ordering()
        );
    }
}
