//! Write the benchmark worlds' systems for a peer solver: `cargo run --release -p pglab-core
//! --example dump_system -- DIR` writes `DIR/NAME.json` per world with M = I - gamma P_pi over
//! the live cells as triplets (`i`, `j`, `x`, duplicates summed), r_pi, e_start, and the V
//! and d of pglab's own solve (all in the order of `World::live_states`), so
//! `scripts/bench-sparse.py` times SciPy on the identical system and checks its answer.
#![allow(missing_docs, clippy::unwrap_used)]

#[path = "bench_worlds/mod.rs"]
mod bench_worlds;

use pglab_core::{evaluate, N_ACTIONS};

fn list<T: std::fmt::Display>(xs: impl IntoIterator<Item = T>) -> String {
    let items: Vec<String> = xs.into_iter().map(|x| x.to_string()).collect();
    format!("[{}]", items.join(","))
}

/// f64 as JSON: Rust's shortest round-trip form.
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn main() {
    let dir = std::env::args().nth(1).expect("usage: dump_system DIR");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, w) in bench_worlds::worlds() {
        let p = bench_worlds::policy(&w);
        let live = w.live_states();
        let mut at = vec![usize::MAX; w.n_states()];
        for (k, &s) in live.iter().enumerate() {
            at[s] = k;
        }
        let (mut ii, mut jj, mut xx) = (Vec::new(), Vec::new(), Vec::new());
        let mut r = vec![0.0; live.len()];
        for (k, &s) in live.iter().enumerate() {
            ii.push(k);
            jj.push(k);
            xx.push(1.0);
            for a in 0..N_ACTIONS {
                r[k] += p.prob(s, a) * w.reward(s, a);
                let t = w.next(s, a);
                if w.is_live(t) {
                    ii.push(k);
                    jj.push(at[t]);
                    xx.push(-w.gamma() * p.prob(s, a));
                }
            }
        }
        let mut e = vec![0.0; live.len()];
        e[at[w.start_index()]] = 1.0;
        let eval = evaluate(&w, &p).unwrap();
        let json = format!(
            "{{\"world\":\"{name}\",\"n\":{},\"i\":{},\"j\":{},\"x\":{},\"r\":{},\"e\":{},\"v\":{},\"d\":{}}}",
            live.len(),
            list(ii),
            list(jj),
            list(xx.into_iter().map(num)),
            list(r.into_iter().map(num)),
            list(e.into_iter().map(num)),
            list(live.iter().map(|&s| num(eval.v[s]))),
            list(live.iter().map(|&s| num(eval.d[s]))),
        );
        let file = format!("{dir}/{}.json", name.replace(' ', "-"));
        std::fs::write(&file, json).unwrap();
        println!("{file}");
    }
}
