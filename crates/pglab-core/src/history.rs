//! A bounded record of a run's return curve: however many steps, at most about `cap` points
//! on an even grid plus a logarithmic one, and exact counts of the steps taken and of those
//! that went downhill.
//!
//! When the even grid is full, every other point of it is dropped and the stride doubles, so
//! the curve keeps its shape (first point, evenly spaced points, and always the latest step).
//! Why a second, logarithmic grid: on a log-scale step axis the early climb (often all of it:
//! 0.99 J* at step 143) would otherwise be one or two points of a stride-512 grid after
//! 500,000 steps. The log grid keeps every step below `2^LOG_BITS` and `2^LOG_BITS` points per
//! octave after it, which a stride never removes.

/// Points per octave kept by the logarithmic grid (and every step below it).
const LOG_BITS: u32 = 5;

/// One point of the return curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Step index k.
    pub step: u64,
    /// J(theta_k).
    pub ret: f64,
    /// cos(g_hat_k, g*_k), when defined.
    pub alignment: Option<f64>,
}

/// Downsampling history of points.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    cap: usize,
    stride: u64,
    points: Vec<Point>,
    /// How many of `points` lie on the even grid (the cap counts only those).
    even: usize,
    latest: Option<Point>,
    /// Steps recorded since the last clear.
    steps: u64,
    /// Of those, steps whose alignment was below 0 (the estimate pointed downhill).
    downhill: u64,
}

/// True when step `k` is on the logarithmic grid: below 2^LOG_BITS, or a multiple of
/// 2^(floor(log2 k) - LOG_BITS).
fn on_log_grid(k: u64) -> bool {
    if k < 1 << LOG_BITS {
        return true;
    }
    let octave = 63 - k.leading_zeros();
    k.trailing_zeros() >= octave - LOG_BITS
}

impl History {
    /// A history that keeps at most `cap` (>= 2) points on its even grid.
    pub fn new(cap: usize) -> Self {
        History {
            cap: cap.max(2),
            stride: 1,
            points: Vec::new(),
            even: 0,
            latest: None,
            steps: 0,
            downhill: 0,
        }
    }

    /// Record step `p.step` (steps must arrive in increasing order).
    pub fn push(&mut self, p: Point) {
        self.latest = Some(p);
        self.steps += 1;
        if p.alignment.is_some_and(|a| a < 0.0) {
            self.downhill += 1;
        }
        let even = p.step % self.stride == 0;
        if !even && !on_log_grid(p.step) {
            return;
        }
        self.points.push(p);
        if !even {
            return;
        }
        self.even += 1;
        if self.even >= self.cap {
            self.stride *= 2;
            let stride = self.stride;
            self.points
                .retain(|q| q.step % stride == 0 || on_log_grid(q.step));
            self.even = self.points.iter().filter(|q| q.step % stride == 0).count();
        }
    }

    /// The kept points, with the latest step appended when the stride skipped it.
    pub fn points(&self) -> Vec<Point> {
        let mut out = self.points.clone();
        if let Some(l) = self.latest {
            if out.last().map(|q| q.step) != Some(l.step) {
                out.push(l);
            }
        }
        out
    }

    /// Steps recorded since the start or the last clear (every one, not only those kept).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Of those, how many had an alignment below 0: the estimate pointed downhill.
    pub fn downhill(&self) -> u64 {
        self.downhill
    }

    /// The latest point recorded, kept or not.
    pub fn latest(&self) -> Option<Point> {
        self.latest
    }

    /// Cut the record back to its first `steps` steps (a run taken back to an earlier step).
    /// The counts and the latest point are the caller's, from when the run was there: the
    /// thinned-out points cannot be recounted. The kept points stay on the current stride,
    /// so the curve may be coarser than a fresh run's of as many steps, never different.
    pub fn truncate(&mut self, steps: u64, downhill: u64, latest: Option<Point>) {
        self.points.retain(|q| q.step < steps);
        let stride = self.stride;
        self.even = self.points.iter().filter(|q| q.step % stride == 0).count();
        self.steps = steps;
        self.downhill = downhill;
        self.latest = latest.filter(|p| p.step < steps);
    }

    /// Forget everything.
    pub fn clear(&mut self) {
        *self = History::new(self.cap);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(k: u64) -> Point {
        Point {
            step: k,
            ret: k as f64,
            alignment: Some(if k % 3 == 0 { -0.5 } else { 0.5 }),
        }
    }

    #[test]
    fn stays_bounded_and_keeps_ends() {
        let mut h = History::new(64);
        for k in 0..100_000u64 {
            h.push(point(k));
        }
        let p = h.points();
        let even = p.iter().filter(|q| q.step % h.stride == 0).count();
        assert!(even <= 65, "{even}");
        assert!(even >= 32);
        assert_eq!(p[0].step, 0);
        assert_eq!(p.last().unwrap().step, 99_999);
        assert!(p.windows(2).all(|w| w[0].step < w[1].step));
    }

    #[test]
    fn keeps_the_early_climb_for_a_log_axis() {
        let mut h = History::new(1024);
        for k in 0..500_000u64 {
            h.push(point(k));
        }
        let p = h.points();
        // Every step below 32 and at least 32 points in every octave after it.
        assert!((0..32).all(|k| p.iter().any(|q| q.step == k)));
        for octave in 5..18u32 {
            let (lo, hi) = (1u64 << octave, 1u64 << (octave + 1));
            let n = p.iter().filter(|q| (lo..hi).contains(&q.step)).count();
            assert!(n >= 32, "octave {octave}: {n}");
        }
        assert!(p.len() < 1024 + 600, "{}", p.len());
    }

    #[test]
    fn counts_every_step_and_every_downhill_one() {
        let mut h = History::new(16);
        for k in 0..1000u64 {
            h.push(point(k));
        }
        assert_eq!(h.steps(), 1000);
        assert_eq!(
            h.downhill(),
            (0..1000u64).filter(|k| k % 3 == 0).count() as u64
        );
        h.clear();
        assert_eq!((h.steps(), h.downhill(), h.points().len()), (0, 0, 0));
    }
}
