//! A bounded record of a run's return curve: however many steps, at most `cap` points.
//!
//! When full, every other point is dropped and the stride doubles, so the curve keeps its
//! shape (first point, evenly spaced points, and always the latest step).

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
    latest: Option<Point>,
}

impl History {
    /// A history that keeps at most `cap` (>= 2) points.
    pub fn new(cap: usize) -> Self {
        History {
            cap: cap.max(2),
            stride: 1,
            points: Vec::new(),
            latest: None,
        }
    }

    /// Record step `p.step` (steps must arrive in increasing order).
    pub fn push(&mut self, p: Point) {
        self.latest = Some(p);
        if p.step % self.stride != 0 {
            return;
        }
        self.points.push(p);
        if self.points.len() >= self.cap {
            self.stride *= 2;
            let stride = self.stride;
            self.points.retain(|q| q.step % stride == 0);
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

    /// Forget everything.
    pub fn clear(&mut self) {
        self.stride = 1;
        self.points.clear();
        self.latest = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stays_bounded_and_keeps_ends() {
        let mut h = History::new(64);
        for k in 0..100_000u64 {
            h.push(Point {
                step: k,
                ret: k as f64,
                alignment: None,
            });
        }
        let p = h.points();
        assert!(p.len() <= 65, "{}", p.len());
        assert!(p.len() >= 32);
        assert_eq!(p[0].step, 0);
        assert_eq!(p.last().unwrap().step, 99_999);
        assert!(p.windows(2).all(|w| w[0].step < w[1].step));
    }
}
