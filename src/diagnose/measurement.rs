//! The 1970s measurement chain of the drop-test rig, for synthetic data: oscillograph
//! galvanometers (second-order low-pass, 600 Hz load, 120 Hz displacement), calibration gains,
//! a channel delay, and correlated reading noise.

use rand::Rng;
use rand_distr::{Distribution, Normal};

/// Damping ratio of a fluid-damped oscillograph galvanometer (flat-response design value).
pub const GALVANOMETER_DAMPING: f64 = 0.64;
/// Natural frequencies of the two channels (Table 1), Hz.
pub const LOAD_CHANNEL_HZ: f64 = 600.0;
pub const DISPLACEMENT_CHANNEL_HZ: f64 = 120.0;

/// A galvanometer's response to `u` sampled every `dt`: `x'' + 2 z w x' + w^2 x = w^2 u`, unit
/// static gain, starting at rest at `u[0]`; integrated with RK4, the input linear in a step.
pub fn galvanometer(u: &[f64], dt: f64, hz: f64, zeta: f64) -> Vec<f64> {
    let Some(&first) = u.first() else {
        return Vec::new();
    };
    let mut g = Galvanometer::at_rest(first, dt, hz, zeta);
    let mut out = Vec::with_capacity(u.len());
    out.push(g.reading());
    out.extend(u[1..].iter().map(|&x| g.feed(x)));
    out
}

/// [`galvanometer`] one sample at a time, for a simulation that feeds it as it runs.
#[derive(Debug, Clone, Copy)]
pub struct Galvanometer {
    w: f64,
    zeta: f64,
    dt: f64,
    x: f64,
    v: f64,
    /// The last input, where the next step's linear input starts.
    u: f64,
}

impl Galvanometer {
    /// At rest, reading `u0`.
    pub fn at_rest(u0: f64, dt: f64, hz: f64, zeta: f64) -> Galvanometer {
        Galvanometer {
            w: 2.0 * std::f64::consts::PI * hz,
            zeta,
            dt,
            x: u0,
            v: 0.0,
            u: u0,
        }
    }

    pub fn reading(&self) -> f64 {
        self.x
    }

    /// One step of `dt`, the input going linearly from the last one to `u1`; the reading after it.
    #[inline]
    pub fn feed(&mut self, u1: f64) -> f64 {
        let (w, zeta, dt, u0) = (self.w, self.zeta, self.dt, self.u);
        let f = |x: f64, v: f64, input: f64| (v, w * w * (input - x) - 2.0 * zeta * w * v);
        let (x, v) = (self.x, self.v);
        let um = 0.5 * (u0 + u1);
        let (a1, b1) = f(x, v, u0);
        let (a2, b2) = f(x + 0.5 * dt * a1, v + 0.5 * dt * b1, um);
        let (a3, b3) = f(x + 0.5 * dt * a2, v + 0.5 * dt * b2, um);
        let (a4, b4) = f(x + dt * a3, v + dt * b3, u1);
        self.x = x + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        self.v = v + dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        self.u = u1;
        self.x
    }
}

/// `u` delayed by `delay` seconds (linear interpolation; the first value held before t = 0).
pub fn delayed(u: &[f64], dt: f64, delay: f64) -> Vec<f64> {
    (0..u.len())
        .map(|k| {
            let t = k as f64 * dt - delay;
            if t <= 0.0 {
                return u[0];
            }
            let i = (t / dt).floor() as usize;
            if i + 1 >= u.len() {
                return u[u.len() - 1];
            }
            let a = t / dt - i as f64;
            (1.0 - a) * u[i] + a * u[i + 1]
        })
        .collect()
}

/// Stationary AR(1) noise with standard deviation `sigma` and lag-one correlation `rho`.
pub fn ar1_noise<R: Rng>(n: usize, sigma: f64, rho: f64, rng: &mut R) -> Vec<f64> {
    let innovation = Normal::new(0.0, sigma * (1.0 - rho * rho).sqrt()).expect("finite sigma");
    let mut e = Normal::new(0.0, sigma).expect("finite sigma").sample(rng);
    (0..n)
        .map(|_| {
            let out = e;
            e = rho * e + innovation.sample(rng);
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn galvanometer_has_unit_static_gain_and_lags_a_ramp() {
        let dt = 1e-5;
        let step: Vec<f64> = (0..20000).map(|k| if k == 0 { 0.0 } else { 1.0 }).collect();
        let y = galvanometer(&step, dt, 600.0, 0.64);
        assert!((y[19999] - 1.0).abs() < 1e-9, "settles to the input");
        // A ramp is followed with the delay 2 zeta / w of a second-order system.
        let ramp: Vec<f64> = (0..20000).map(|k| k as f64 * dt).collect();
        let y = galvanometer(&ramp, dt, 600.0, 0.64);
        let lag = ramp[19999] - y[19999];
        let expected = 2.0 * 0.64 / (2.0 * std::f64::consts::PI * 600.0);
        assert!((lag - expected).abs() < 1e-3 * expected, "lag {lag} vs {expected}");
    }

    #[test]
    fn delay_and_noise_statistics() {
        let u: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let d = delayed(&u, 1.0, 2.5);
        assert_eq!(d[10], 7.5);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let e = ar1_noise(200_000, 2.0, 0.9, &mut rng);
        let n = e.len() as f64;
        let mean = e.iter().sum::<f64>() / n;
        let var = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        let lag1 = e.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / (n - 1.0) / var;
        assert!((var.sqrt() - 2.0).abs() < 0.05, "sd {}", var.sqrt());
        assert!((lag1 - 0.9).abs() < 0.01, "rho {lag1}");
    }
}
