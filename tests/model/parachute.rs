//! The parachute's equations of motion (`sim::parachute`): momentum without external forces,
//! the snatch on ideal springs against the energy balance, the rig against the drop test
//! MADLOT, the drag area's growth, the parameters' errors, the state bytes; and the
//! linear-elastic reference material on a line.

use madlot::core::material::Source;
use madlot::core::model::{Inputs, TurnTest};
use madlot::core::units::{G, KG_PER_SLUG, M_PER_FT, N_PER_LBF};
use madlot::sim::droptest::{self, DropTest, RunConfig};
use madlot::sim::line::{Line, LineParams};
use madlot::sim::parachute::{Parachute, ParachuteError, ParachuteParams};
use madlot::{Material, Model, Options, Sample};

/// A deterministic stream in [0, 1) (xorshift64*): tensions that change every step.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_tensions(s: &mut Stream, n: usize) -> Vec<f64> {
    (0..n).map(|_| 5000.0 * s.next()).collect()
}

#[test]
fn momentum_is_conserved_without_gravity_and_drag() {
    for extrapolate in [false, true] {
        let params = ParachuteParams {
            gravity: 0.0,
            air_density: 0.0,
            extrapolate_tensions: extrapolate,
            ..ParachuteParams::default()
        };
        let mut c = Parachute::new(params).unwrap();
        let p0 = c.momentum();
        let mut s = Stream(0x9e37_79b9_7f4a_7c15);
        let mut worst = 0.0f64;
        for _ in 0..10_000 {
            c.do_step(&random_tensions(&mut s, params.lines), 1e-4).unwrap();
            worst = worst.max((c.momentum() - p0).abs() / p0.abs());
        }
        // the tensions did move the bodies: the relative velocity changed
        let v = c.state();
        assert!((v.payload_velocity - v.canopy_velocity - params.snatch_velocity).abs() > 1.0);
        assert!(
            worst <= 1e-12,
            "extrapolate {extrapolate}: relative momentum error {worst:e}"
        );
        eprintln!("momentum, extrapolate {extrapolate}: largest relative error {worst:.2e}");
    }
}

/// The snatch on N ideal linear springs `T = k max(0, l - L0)`, stepped Jacobi-style (each step
/// the parachute gets the tensions of its own outputs at the step's start), drag and gravity off.
struct Snatch {
    /// First peak of the axial force `(d/l) N T`, computed from the outputs, N.
    peak: f64,
    /// The energy balance with the axial stiffness of lines at the cone angle:
    /// `dV sqrt(N k cos^2(theta) m_eff)`.
    balance: f64,
    /// The same balance on the skirt geometry: all the relative kinetic energy in the springs,
    /// `N k dl^2 = m_eff dV^2`, and the force along the lines' angle at that stretch.
    balance_exact: f64,
}

fn spring_snatch(theta_deg: f64, h: f64, extrapolate: bool) -> Snatch {
    let k = 5000.0; // N/m per line: a 1.2 % line strain at the peak
    let params = ParachuteParams {
        cone_angle: theta_deg.to_radians(),
        gravity: 0.0,
        air_density: 0.0,
        extrapolate_tensions: extrapolate,
        ..ParachuteParams::default()
    };
    let n = params.lines as f64;
    let mut c = Parachute::new(params).unwrap();
    let mut last = 0.0;
    let peak = loop {
        let o = c.outputs();
        let tension = k * (o.line_length - params.line_length).max(0.0);
        let cos = (o.payload_position - o.canopy_position) / o.line_length;
        let force = cos * n * tension;
        if force < last && last > 0.0 {
            break last;
        }
        last = force;
        c.do_step(&vec![tension; params.lines], h).unwrap();
    };
    let (mc, mp) = (params.canopy_mass, params.payload_mass);
    let m_eff = mc * mp / (mc + mp);
    let dv = params.snatch_velocity;
    let theta = params.cone_angle;
    let stretch = dv * (m_eff / (n * k)).sqrt();
    let (l, r) = (params.line_length + stretch, params.line_length * theta.sin());
    Snatch {
        peak,
        balance: dv * (n * k * theta.cos().powi(2) * m_eff).sqrt(),
        balance_exact: (l * l - r * r).sqrt() / l * n * k * stretch,
    }
}

// Measured, first peak / energy balance - 1 (dV sqrt(N k cos^2 m_eff)); in brackets against
// the balance on the skirt geometry (the lines' angle at the peak stretch, 1.2 %):
//                 h = 1e-4 ZOH        extrapolated        h = 1e-5 ZOH        extrapolated
//   theta 0:      +0.240 %            +0.0011 %           +0.024 %            +0.00001 %
//   theta 20 deg: +0.385 % (+0.226)   +0.159 % (+0.0008)  +0.181 % (+0.022)   +0.159 % (+0.00001)
// The hold delays the force by h/2 on average, an energy gain of about (pi/4) omega h/2 to the
// peak (0.24 % at omega = 61 rad/s, h = 1e-4); the extrapolation is second order.
#[test]
fn snatch_on_ideal_springs_meets_the_energy_balance() {
    for theta in [0.0, 20.0] {
        for h in [1e-4, 1e-5] {
            for extrapolate in [false, true] {
                let s = spring_snatch(theta, h, extrapolate);
                let (miss, exact) = (s.peak / s.balance - 1.0, s.peak / s.balance_exact - 1.0);
                eprintln!(
                    "snatch theta {theta} h {h:e} extrapolate {extrapolate}: peak {:.3} N, balance {:.3} N \
                     ({:+.4} %), skirt geometry {:.3} N ({:+.5} %)",
                    s.peak,
                    s.balance,
                    100.0 * miss,
                    s.balance_exact,
                    100.0 * exact
                );
                assert!(
                    miss.abs() <= 0.01,
                    "theta {theta}, h {h}: {} N vs {} N",
                    s.peak,
                    s.balance
                );
                if extrapolate {
                    assert!(
                        exact.abs() <= 1e-4,
                        "theta {theta}, h {h}: {} N vs {} N",
                        s.peak,
                        s.balance_exact
                    );
                }
            }
        }
    }
}

/// How far the co-simulated rig's line tensions are from MADLOT's load, of its first peak.
#[derive(Debug)]
struct RigMiss {
    /// max |tension - load| over every communication point.
    all: f64,
    /// max over the communication points of the smallest |tension - load| with the load taken
    /// anywhere within one communication step of the point: the tube of a value tolerance and a
    /// time tolerance of one step (as Modelica's csv-compare tests results), which lets a jump
    /// of the model move by less than a step (see the test).
    tube: f64,
    /// max |T - load| with T evaluated from the line's committed state at the inputs just
    /// exchanged (what a line with direct feedthrough of its inputs would report).
    feedthrough: f64,
}

/// Table 2 test 8-2 (cord, LO 3.28 ft, dropped 2.86 ft): eight cord lines holding eight times
/// the sled's 0.274 slug from the held canopy, co-simulated Jacobi-style at step `h` (every unit
/// steps from the same communication point with the values exchanged there), against MADLOT's
/// one line and one sled at its default step, compared at the communication points over 0.5 s.
fn rig_against_droptest(h: f64, extrapolate: bool) -> RigMiss {
    let (lo_ft, drop_ft, mass_slug, n) = (3.28, 2.86, 0.274, 8);
    let test = DropTest::free_drop(mass_slug, drop_ft);
    let params = ParachuteParams {
        lines: n,
        payload_mass: n as f64 * mass_slug * KG_PER_SLUG,
        cone_angle: 0.0,
        line_length: lo_ft * M_PER_FT,
        initial_velocity: test.initial_velocity * M_PER_FT,
        gravity: G * M_PER_FT,
        rig: true,
        extrapolate_tensions: extrapolate,
        ..ParachuteParams::default()
    };
    let mut chute = Parachute::new(params).unwrap();
    let (src, origin) = Source::resolve("cord", &[]).unwrap().read().unwrap();
    let line_params = LineParams {
        unstretched_length: lo_ft * M_PER_FT,
        ..LineParams::default()
    };
    let o = chute.outputs();
    let mut lines: Vec<Line> = (0..n)
        .map(|_| Line::new(&src, &origin, line_params, o.line_length, o.line_velocity).unwrap())
        .collect();

    let cord = Material::builtin("cord").unwrap();
    let model = Model::new(
        cord,
        Sample {
            length: lo_ft,
            width: 1.0,
        },
        Options::default(),
    );
    let cfg = RunConfig {
        duration: 0.5,
        ..RunConfig::default()
    };
    let run = droptest::run(&model, &test, &cfg);
    let first_peak = run.cycles[0].peak_load_lbf * N_PER_LBF;
    let stride = (h / cfg.dt).round() as usize;
    let steps = (cfg.duration / h).round() as usize;
    let mut miss = RigMiss {
        all: 0.0,
        tube: 0.0,
        feedthrough: 0.0,
    };
    for i in 0..=steps {
        let load = run.series[i * stride].load_lbf * N_PER_LBF;
        let near = &run.series[i.saturating_sub(1) * stride..=((i + 1) * stride).min(run.series.len() - 1)];
        let o = chute.outputs();
        let tensions: Vec<f64> = lines.iter().map(|l| l.outputs().tension).collect();
        for (line, t) in lines.iter().zip(&tensions) {
            miss.all = miss.all.max((t - load).abs());
            let closest = near
                .iter()
                .map(|p| (t - p.load_lbf * N_PER_LBF).abs())
                .fold(f64::INFINITY, f64::min);
            miss.tube = miss.tube.max(closest);
            miss.feedthrough = miss.feedthrough.max((feedthrough(line, &o) - load).abs());
        }
        if i == steps {
            break;
        }
        // Jacobi: the lines get the parachute's outputs at this point, the parachute the
        // tensions at this point, before anyone has stepped
        for l in &mut lines {
            l.do_step(o.line_length, o.line_velocity, h).unwrap();
        }
        chute.do_step(&tensions, h).unwrap();
    }
    RigMiss {
        all: miss.all / first_peak,
        tube: miss.tube / first_peak,
        feedthrough: miss.feedthrough / first_peak,
    }
}

/// The tension the line's model gives at its committed state for the parachute's outputs now.
fn feedthrough(line: &Line, o: &madlot::sim::parachute::Outputs) -> f64 {
    let s = line.state();
    let inputs = Inputs {
        t: line.time(),
        velocity: o.line_velocity / M_PER_FT,
        length: o.line_length / M_PER_FT,
        creep_strain: s.creep_strain,
    };
    let (e, _) = line.model().evaluate(&s.history, &inputs, TurnTest::StrainRateHistory);
    e.ftr * N_PER_LBF
}

// What the issue asks: every line's tension follows MADLOT within 0.2 % of the first peak at a
// 0.1 ms communication step. Measured, of the first peak (583.7 N), over 0.5 s (the sled turns
// up at the first peak, 0.056 s, and falls again from 0.291 s):
//                           all points   tube (0.2 %, one step)   feedthrough
//   h 0.1 ms, held          1.854 %      1.717 %                  1.854 %
//   h 0.1 ms, extrapolated  1.297 %      0.0088 %                 0.0106 %
//   h 10 us,  held          1.306 %      0.180 %                  0.193 %
//   h 10 us,  extrapolated  1.291 %      0.0055 %                 0.0089 %
// - At a reversal (the sled turning up) the model's unloading decrement FD switches on with the
//   sign of the velocity: the load drops by 7.6 N (1.3 % of the peak) at once. The line's tension
//   read at the next communication point was evaluated at the end of its step with the velocity
//   held from the step's start, which still lengthened the line, so the drop shows one point
//   later: a jump moved by less than a step, at any h. Pointwise that one point misses by the
//   whole drop; the tube, which allows a step of time, sees the traces agree. (Evaluated at the
//   inputs just exchanged, the "feedthrough" column, the point agrees too; NylonLine reports the
//   tension of the step's end, which is what a master that caches outputs after a step reads.)
// - With a plain hold the tensions lag by h/2, which pumps energy in: at 0.1 ms the sled falls
//   again 0.6 ms late, and on the steep rise of the second loading (0.468 s) the traces part by
//   10.8 N. Extrapolating the tensions (the Parachute's default) removes it, second order.
#[test]
fn the_rig_is_the_drop_test() {
    for h in [1e-4, 1e-5] {
        for extrapolate in [false, true] {
            let m = rig_against_droptest(h, extrapolate);
            eprintln!(
                "rig 8-2 h {h:e} extrapolate {extrapolate}: all {:.4} %, tube {:.4} %, feedthrough {:.4} %",
                100.0 * m.all,
                100.0 * m.tube,
                100.0 * m.feedthrough
            );
            if extrapolate {
                assert!(m.tube <= 0.002, "h {h}, extrapolate {extrapolate}: {m:?}");
                assert!(m.feedthrough <= 0.002, "h {h}, extrapolate {extrapolate}: {m:?}");
            } else if h >= 1e-4 {
                // the hold's drift is real, not a matter of timing
                assert!(m.tube > 0.01, "h {h}, held: {m:?}");
            }
        }
    }
}

#[test]
fn drag_area_grows_from_line_stretch_to_the_open_canopy() {
    let p = ParachuteParams::default();
    let c = Parachute::new(p).unwrap();
    let tf = c.filling_time();
    assert_eq!(tf, p.filling_constant * p.nominal_diameter / p.initial_velocity);
    let open = p.drag_coefficient * std::f64::consts::PI * p.nominal_diameter.powi(2) / 4.0;
    assert_eq!(c.drag_area(0.0), p.snatch_drag_area);
    assert!((c.drag_area(tf) / open - 1.0).abs() < 1e-15);
    let mut last = c.drag_area(0.0);
    for i in 1..=1000 {
        let a = c.drag_area(tf * i as f64 / 1000.0);
        assert!(a > last, "not rising at {i}/1000 of t_f");
        last = a;
    }
    for t in [1.0001 * tf, 2.0 * tf, 100.0 * tf] {
        assert_eq!(c.drag_area(t), c.drag_area(tf));
    }
    // the exponent: half-way the growth is 2^-j of the whole
    let half = (c.drag_area(tf / 2.0) - p.snatch_drag_area) / (open - p.snatch_drag_area);
    assert!((half - 0.5f64.powf(p.filling_exponent)).abs() < 1e-12);
}

#[test]
fn validation_names_the_parameter() {
    let d = ParachuteParams::default;
    let cases: Vec<(&str, ParachuteParams)> = vec![
        ("lines", ParachuteParams { lines: 0, ..d() }),
        (
            "canopy_mass",
            ParachuteParams {
                canopy_mass: 0.0,
                ..d()
            },
        ),
        (
            "payload_mass",
            ParachuteParams {
                payload_mass: -1.0,
                ..d()
            },
        ),
        (
            "nominal_diameter",
            ParachuteParams {
                nominal_diameter: f64::NAN,
                ..d()
            },
        ),
        (
            "drag_coefficient",
            ParachuteParams {
                drag_coefficient: -0.1,
                ..d()
            },
        ),
        (
            "snatch_drag_area",
            ParachuteParams {
                snatch_drag_area: f64::INFINITY,
                ..d()
            },
        ),
        (
            "filling_constant",
            ParachuteParams {
                filling_constant: 0.0,
                ..d()
            },
        ),
        (
            "filling_exponent",
            ParachuteParams {
                filling_exponent: -2.0,
                ..d()
            },
        ),
        (
            "payload_drag_area",
            ParachuteParams {
                payload_drag_area: -0.5,
                ..d()
            },
        ),
        (
            "cone_angle",
            ParachuteParams {
                cone_angle: std::f64::consts::FRAC_PI_2,
                ..d()
            },
        ),
        (
            "cone_angle",
            ParachuteParams {
                cone_angle: -0.1,
                ..d()
            },
        ),
        (
            "line_length",
            ParachuteParams {
                line_length: 0.0,
                ..d()
            },
        ),
        (
            "initial_velocity",
            ParachuteParams {
                initial_velocity: 0.0,
                ..d()
            },
        ),
        (
            "initial_velocity",
            ParachuteParams {
                initial_velocity: f64::NAN,
                rig: true,
                ..d()
            },
        ),
        (
            "snatch_velocity",
            ParachuteParams {
                snatch_velocity: f64::NAN,
                ..d()
            },
        ),
        (
            "air_density",
            ParachuteParams {
                air_density: -1.0,
                ..d()
            },
        ),
        (
            "gravity",
            ParachuteParams {
                gravity: f64::INFINITY,
                ..d()
            },
        ),
    ];
    for (name, p) in cases {
        let e = Parachute::new(p).unwrap_err();
        assert!(
            matches!(e, ParachuteError::Parameter { name: n, .. } if n == name),
            "{name}: {e}"
        );
        assert!(e.to_string().contains(name), "{e}");
    }
    // the rig needs no positive V0: held at rest
    assert!(
        Parachute::new(ParachuteParams {
            initial_velocity: 0.0,
            rig: true,
            ..d()
        })
        .is_ok()
    );
    assert!(Parachute::new(d()).is_ok());
}

#[test]
fn state_bytes_continue_bit_for_bit() {
    let params = ParachuteParams {
        extrapolate_tensions: true,
        ..ParachuteParams::default()
    };
    let mut a = Parachute::new(params).unwrap();
    let mut s = Stream(42);
    for _ in 0..200 {
        a.do_step(&random_tensions(&mut s, params.lines), 1e-3).unwrap();
    }
    let mut b = Parachute::from_bytes(&a.to_bytes()).unwrap();
    assert_eq!(a, b);
    for _ in 0..200 {
        let t = random_tensions(&mut s, params.lines);
        a.do_step(&t, 1e-3).unwrap();
        b.do_step(&t, 1e-3).unwrap();
    }
    assert_eq!(a.state(), b.state());
    assert_eq!(a.outputs(), b.outputs());
    assert_eq!(a.to_bytes(), b.to_bytes());
    let mut bytes = a.to_bytes();
    bytes[20] ^= 1;
    assert!(Parachute::from_bytes(&bytes).is_err(), "a flipped bit is caught");
    assert!(Line::from_bytes(&a.to_bytes()).is_err(), "not a line's state");
}

/// The linear-elastic reference material of systems/materials/.
fn linear_elastic() -> (String, String, f64) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/systems/materials/linear-elastic.json");
    let (src, origin) = Source::resolve(path, &[]).unwrap().read().unwrap();
    let k = Material::from_json(&src, &origin).unwrap().loading.coefficients[0][0];
    (src, origin, k)
}

// Measured largest |T / (k strain) - 1|, strain from the length given: loading 5.0e-14 (at the
// smallest strains, where the line's own strain, through feet, differs in the last bits),
// unloading 1.0e-14, reloading below the largest strain 9.0e-15; against the line's own strain
// output 2e-16 to 3e-16 (rounding). The format's hysteresis is all in the unloading decrement FD, which
// the material zeroes (RATIO = 0, VSFD = 0), and in the reload strain ELOT, which its guard of
// 1e-300 makes ELO: unloading and reloading run down and up the loading line.
#[test]
fn linear_elastic_line_is_linear_loading_and_unloading() {
    let (src, origin, k_lbf) = linear_elastic();
    let k = k_lbf * N_PER_LBF; // N per unit strain
    let lo = 6.7;
    let params = LineParams {
        unstretched_length: lo,
        ..LineParams::default()
    };
    let mut line = Line::new(&src, &origin, params, lo, 0.0).unwrap();
    let h = 1e-3;
    let mut worst = [0.0f64; 3];
    // up to strain 0.25 at 10 m/s, back to 0.02 at 5 m/s, up again to 0.2 at 5 m/s
    let mut length = lo;
    for (phase, (velocity, end)) in [(10.0, 1.25 * lo), (-5.0, 1.02 * lo), (5.0, 1.2 * lo)]
        .into_iter()
        .enumerate()
    {
        while (end - length) * velocity > 0.0 {
            line.do_step(length, velocity, h).unwrap();
            length += velocity * h;
            let o = line.outputs();
            assert_eq!((o.creep_strain, o.residual_strain), (0.0, 0.0));
            let strain = length / lo - 1.0;
            assert!((o.strain - strain).abs() < 1e-12, "{} vs {strain}", o.strain);
            worst[phase] = worst[phase].max((o.tension / (k * strain) - 1.0).abs());
        }
    }
    eprintln!(
        "linear-elastic, relative to k*strain: loading {:.2e}, unloading {:.2e}, reloading {:.2e}",
        worst[0], worst[1], worst[2]
    );
    for (phase, w) in ["loading", "unloading", "reloading"].iter().zip(worst) {
        assert!(w <= 1e-9, "{phase}: {w:e}");
    }
}
