//! Time the link reader on many distinct unknown keys (issue 28 item 2): `cargo run --release --example link_time`.
fn main() {
    const DIGITS: &[u8] = b"0123456789abcdefghijklmnopqrstuvwxyz";
    let b36 = |mut n: usize| {
        let mut s = Vec::new();
        loop {
            s.push(DIGITS[n % 36]);
            n /= 36;
            if n == 0 {
                break;
            }
        }
        s.reverse();
        String::from_utf8(s).unwrap_or_default()
    };
    for keys in [5_000, 40_000, 140_000] {
        let q = format!(
            "preset=reinforce&{}",
            (0..keys)
                .map(|i| format!("q{}", b36(i)))
                .collect::<Vec<_>>()
                .join("&")
        );
        let t = std::time::Instant::now();
        let read = pglab_core::Recipe::from_query(&q, &[], 1_000_000);
        let dt = t.elapsed();
        let bytes: usize = read.notices.iter().map(String::len).sum();
        println!(
            "{keys} keys ({} KB): {:.3} s, {} notices, {} KB of notices",
            q.len() / 1000,
            dt.as_secs_f64(),
            read.notices.len(),
            bytes / 1000
        );
    }
}
