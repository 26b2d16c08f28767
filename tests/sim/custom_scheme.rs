//! A scheme defined outside `src/`, registered with one line and run through the public API by
//! name, like the built-in ones: the proof that adding a scheme needs no edit of the toolkit.
//! Here: the built-in PID laws with other gains (one without its anti-windup clamp, to measure
//! what the clamp is worth), and a controller written from scratch (a plain PD on the measured
//! state, no feed-forward).

use crate::common;

use ftauv::gnc::control::Controller;
use ftauv::gnc::control::pid::{Pid, PidGains};
use ftauv::sim::experiment::{self, Outcome, RunSpec};
use ftauv::gnc::observer::{Measured, Observer, Seen};
use ftauv::gnc::reference::Target;
use ftauv::sim::scenario::Scenario;
use ftauv::gnc::scheme::Composed;
use ftauv::sim::registry::{SchemeName, register, register_with_gains};
use ftauv::gnc::sensing::OutputMeasurement;
use ftauv::base::wrench::Wrench;

/// A PD on position and attitude, nothing else: what a first attempt looks like.
struct PlainPd {
    m1: nalgebra::Vector3<f64>,
    m2: nalgebra::Vector3<f64>,
    kp: f64,
    kd: f64,
}

impl Controller for PlainPd {
    type State = ();

    fn init(&mut self, _: &Target) {}

    fn command<O: Observer>(&self, y: &OutputMeasurement, seen: &Seen<'_, O>, _: &(), t: &Target) -> Wrench {
        let (r, v) = seen.estimate();
        let a = -(r - t.rs.r_d) * self.kp - (t.des.rot * v - t.rs.r_d_dot) * self.kd;
        let s = if t.des.e_q.eta < 0.0 { -1.0 } else { 1.0 };
        Wrench::new(
            self.m1.component_mul(&(t.des.rot.transpose() * a)),
            -self.m2.component_mul(&(t.des.e_q.eps * (8.0 * s) + y.w * 4.0)),
        )
    }

    fn rate<O: Observer>(&self, _: &OutputMeasurement, _: &Seen<'_, O>, _: &(), _: &Target) {}
}

fn feasible(mut s: Scenario) -> Scenario {
    s.limits.force_n = Some(1000.0);
    s
}

fn run(name: &str, s: Scenario) -> Outcome {
    experiment::run(&RunSpec::analytic(SchemeName::new(name).unwrap(), s)).unwrap()
}

#[test]
fn schemes_defined_outside_the_crate_run_by_name() {
    // one line each
    register("outside-plain-pd", "a plain PD (test)", |_, n| {
        Composed::new(Measured { m1: n.m1 }, PlainPd { m1: n.m1, m2: n.m2, kp: 3.0, kd: 3.0 })
    })
    .unwrap();
    register("outside-pid-unclamped", "the PID laws without anti-windup (test)", |_, n| {
        Composed::new(Measured { m1: n.m1 }, Pid::new(PidGains { i_max: f64::INFINITY, ..PidGains::tuned() }, n))
    })
    .unwrap();
    // names are unique, and checked
    assert!(register("pid", "again", |_, n| Composed::new(Measured { m1: n.m1 }, Pid::new(PidGains::tuned(), n))).is_err());
    assert!(SchemeName::new("no-such-scheme").unwrap_err().to_string().contains("outside-plain-pd"));

    let plain = run("outside-plain-pd", feasible(Scenario::paper()));
    let pid = run("pid", feasible(Scenario::paper()));
    let unclamped = run("outside-pid-unclamped", feasible(Scenario::paper()));
    let ft = common::run(ftauv::sim::registry::SchemeName::FT_OUTPUT, feasible(Scenario::paper()));
    let show = |n: &str, o: &Outcome| {
        eprintln!(
            "{n}: settle {:?} s, tail mean e_r {:.3e} m, tail mean e_eps {:.3e}",
            o.metrics.settle_s.e_r_005, o.metrics.tail20_mean.e_r, o.metrics.tail20_mean.e_eps
        )
    };
    show("plain PD", &plain);
    show("PID", &pid);
    show("PID without clamp", &unclamped);
    show("ft-output", &ft);
    assert_eq!(plain.spec.scheme.name(), "outside-plain-pd");
    // the feed-forward and the model terms are what make the PID track; the plain PD lags the
    // 2 m/s circle by a steady error
    assert!(pid.metrics.tail20_mean.e_r < 0.02, "PID tracks at the feasible limit");
    assert!(plain.metrics.tail20_mean.e_r > 5.0 * pid.metrics.tail20_mean.e_r);
    // the clamp: the saturated start winds the unclamped integral up, and it settles later
    let (tc, tu) = (pid.metrics.settle_s.e_r_005.unwrap(), unclamped.metrics.settle_s.e_r_005.unwrap_or(f64::INFINITY));
    assert!(tc < tu, "anti-windup: settles at {tc} s with the clamp, {tu} s without");
    // and the paper's scheme is still the one to beat
    assert!(ft.metrics.settle_s.e_r_005.unwrap() < tc && ft.metrics.tail20_mean.e_r < pid.metrics.tail20_mean.e_r);
}

/// A scheme with gains of its own reads them from `[scheme.custom.NAME]`, parses and validates
/// them itself; a bad or missing table, or a table no scheme reads, is refused before the run.
#[test]
fn a_registered_scheme_reads_its_own_gains_table() {
    register_with_gains(
        "outside-pd-gains",
        "a plain PD with gains from the scenario (test)",
        |table| {
            let t = table.ok_or("needs a [scheme.custom.outside-pd-gains] table with kp and kd")?;
            let get = |k: &str| match t.get(k).and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))) {
                Some(x) if x.is_finite() && x > 0.0 => Ok(x),
                _ => Err(format!("{k} must be a positive number")),
            };
            if let Some(k) = t.keys().find(|k| !["kp", "kd"].contains(&k.as_str())) {
                return Err(format!("unknown field `{k}`"));
            }
            Ok((get("kp")?, get("kd")?))
        },
        |&(kp, kd), _, n| Composed::new(Measured { m1: n.m1 }, PlainPd { m1: n.m1, m2: n.m2, kp, kd }),
    )
    .unwrap();
    let name = SchemeName::new("outside-pd-gains").unwrap();
    let mut sc = feasible(Scenario::paper());
    sc.duration_s = 10.0;
    let spec = |sc: &Scenario| RunSpec::new(ftauv::sim::experiment::PlantSetup::analytic(), &name, sc.clone());
    let e = spec(&sc).unwrap_err().to_string();
    assert!(e.contains("needs a [scheme.custom.outside-pd-gains] table"), "{e}");
    let table: toml::Table = toml::from_str("kp = 2.0\nkd = 0").unwrap();
    sc.scheme.custom.insert("outside-pd-gains".into(), table);
    assert!(spec(&sc).unwrap_err().to_string().contains("kd must be a positive number"));
    sc.scheme.custom.insert("outside-pd-gains".into(), toml::from_str("kp = 2.0\nkd = 3.0").unwrap());
    // the table is part of the scenario: it round-trips through the echoed scenario.toml
    let echoed = sc.to_toml();
    assert!(echoed.contains("[scheme.custom.outside-pd-gains]"), "{echoed}");
    assert_eq!(Scenario::from_toml(&echoed).unwrap(), sc);
    let o = experiment::run(&spec(&sc).unwrap()).unwrap();
    assert!(o.metrics.tail20_mean.e_r.is_finite());
    // a table nobody reads (a typo) is an error, not ignored
    sc.scheme.custom.insert("outside-pd-gain".into(), toml::Table::new());
    assert!(spec(&sc).unwrap_err().to_string().contains("[scheme.custom.outside-pd-gain] is read by no registered scheme"));
}
