//! Playback of the runs: a time cursor that plays at a chosen speed and may loop.

/// Playback speeds offered, ×0.25 … ×8.
pub const SPEEDS: [f64; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];

#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    /// Playback time, s.
    pub t: f64,
    pub playing: bool,
    /// Simulated seconds per wall second.
    pub speed: f64,
    pub looping: bool,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            t: 0.0,
            playing: false,
            speed: 1.0,
            looping: true,
        }
    }
}

impl Playback {
    /// Moves the cursor on by `dt` wall seconds within `[0, duration]`.
    /// At the end it wraps when looping, else it stops there.
    pub fn advance(&mut self, dt: f64, duration: f64) {
        if !self.playing || duration <= 0.0 {
            return;
        }
        self.t += dt * self.speed;
        if self.t > duration {
            if self.looping {
                self.t %= duration;
            } else {
                self.t = duration;
                self.playing = false;
            }
        }
    }

    /// Starts playing; from the start again if the cursor sits at the end.
    pub fn toggle(&mut self, duration: f64) {
        self.playing = !self.playing;
        if self.playing && self.t >= duration {
            self.t = 0.0;
        }
    }
}

/// Index of the last sample at or before `t` in samples sorted by time.
pub fn index_at(times: impl Fn(usize) -> f64, len: usize, t: f64) -> usize {
    if len == 0 {
        return 0;
    }
    // Binary search for the first sample after t.
    let (mut lo, mut hi) = (0usize, len);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if times(mid) <= t {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo.saturating_sub(1).min(len - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loops_or_stops() {
        let mut p = Playback {
            playing: true,
            speed: 2.0,
            ..Default::default()
        };
        p.advance(3.0, 5.0);
        assert!((p.t - 1.0).abs() < 1e-12);
        p.looping = false;
        p.advance(3.0, 5.0);
        assert_eq!((p.t, p.playing), (5.0, false));
    }

    #[test]
    fn index() {
        let ts = [0.0, 0.5, 1.0, 1.5];
        let f = |i: usize| ts[i];
        assert_eq!(index_at(f, 4, -1.0), 0);
        assert_eq!(index_at(f, 4, 0.7), 1);
        assert_eq!(index_at(f, 4, 1.0), 2);
        assert_eq!(index_at(f, 4, 9.0), 3);
    }
}
