//! `ftauv replay`: a recorded body-frame wrench through the plants, checked against an
//! independent integrator written here from the paper's equations, and bad input files.

use std::path::Path;
use std::process::Command;

fn ftauv(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).output().expect("binary runs")
}

/// A recorded input: 4 s of a wrench changing every 50 ms (on the 1 ms grid).
fn write_input(path: &Path) {
    let mut s = String::from("t,fx,fy,fz,mx,my,mz\n");
    for k in 0..=80 {
        let t = k as f64 * 0.05;
        s += &format!(
            "{t},{},{},{},{},{},{}\n",
            250.0 + 100.0 * (0.7 * t).sin(),
            -80.0 * (1.1 * t).cos(),
            30.0,
            6.0 * t.sin(),
            -4.0,
            3.0 * (2.0 * t).cos()
        );
    }
    std::fs::write(path, s).unwrap();
}

fn read_trajectory(path: &Path) -> Vec<Vec<f64>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    r.records().map(|rec| rec.unwrap().iter().map(|v| v.parse().unwrap()).collect()).collect()
}

/// An independent implementation of (9), (10), (19), (24), (25) with Kambara's nominal values,
/// classical RK4, the quaternion renormalised each step: state [r, q(eta first), v, w].
fn independent(x0: [f64; 13], wrench: impl Fn(f64) -> [f64; 6], dt: f64, steps: usize) -> Vec<[f64; 13]> {
    let m1 = [175.4, 140.8, 140.8];
    let m2 = [14.08, 12.98, 16.07];
    let (dl1, dq1) = ([120.0, 90.0, 150.0], [90.0, 90.0, 120.0]);
    let (dl2, dq2) = ([15.0, 15.0, 18.0], [10.0, 12.0, 15.0]);
    let (w_, b_) = (1148.0, 1108.0);
    let (xb, yb, zb) = (-0.017, 0.0, -0.115);
    let cross = |a: [f64; 3], b: [f64; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    let f = |x: &[f64; 13], tau: &[f64; 6]| -> [f64; 13] {
        let (eta, e1, e2, e3) = (x[3], x[4], x[5], x[6]);
        let v = [x[7], x[8], x[9]];
        let w = [x[10], x[11], x[12]];
        // R(q) = I + 2 eta S(eps) + 2 S(eps)^2, (9)
        let r = [
            [1.0 - 2.0 * (e2 * e2 + e3 * e3), 2.0 * (e1 * e2 - eta * e3), 2.0 * (e1 * e3 + eta * e2)],
            [2.0 * (e1 * e2 + eta * e3), 1.0 - 2.0 * (e1 * e1 + e3 * e3), 2.0 * (e2 * e3 - eta * e1)],
            [2.0 * (e1 * e3 - eta * e2), 2.0 * (e2 * e3 + eta * e1), 1.0 - 2.0 * (e1 * e1 + e2 * e2)],
        ];
        // (19) as printed
        let a = 2.0 * (eta * e2 - e1 * e3);
        let c = 2.0 * (eta * e1 + e2 * e3);
        let d = -eta * eta + e1 * e1 + e2 * e2 - e3 * e3;
        let g = [
            a * (w_ - b_),
            -c * (w_ - b_),
            d * (w_ - b_),
            c * (-zb * b_),
            -d * (-xb * b_) + a * (-zb * b_),
            -c * (-xb * b_) - a * (-yb * b_),
        ];
        let m1v = [m1[0] * v[0], m1[1] * v[1], m1[2] * v[2]];
        let m2w = [m2[0] * w[0], m2[1] * w[1], m2[2] * w[2]];
        let c1 = cross(m1v, w);
        let c2 = cross(m1v, v);
        let c3 = cross(m2w, w);
        let mut out = [0.0; 13];
        for i in 0..3 {
            out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
            out[7 + i] = (c1[i] - (dl1[i] + dq1[i] * v[i].abs()) * v[i] - g[i] + tau[i]) / m1[i];
            out[10 + i] = (c2[i] + c3[i] - (dl2[i] + dq2[i] * w[i].abs()) * w[i] - g[3 + i] + tau[3 + i]) / m2[i];
        }
        // q_dot = 1/2 U(q) w, (10)
        out[3] = -0.5 * (e1 * w[0] + e2 * w[1] + e3 * w[2]);
        let exw = cross([e1, e2, e3], w);
        for i in 0..3 {
            out[4 + i] = 0.5 * (eta * w[i] + exw[i]);
        }
        out
    };
    let axpy = |x: &[f64; 13], k: &[f64; 13], h: f64| {
        let mut o = *x;
        for i in 0..13 {
            o[i] += h * k[i];
        }
        o
    };
    let mut x = x0;
    let mut out = vec![x];
    for n in 0..steps {
        let tau = wrench(n as f64 * dt + 0.5 * dt);
        let k1 = f(&x, &tau);
        let k2 = f(&axpy(&x, &k1, dt / 2.0), &tau);
        let k3 = f(&axpy(&x, &k2, dt / 2.0), &tau);
        let k4 = f(&axpy(&x, &k3, dt), &tau);
        for i in 0..13 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let n = (x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]).sqrt();
        for c in &mut x[3..7] {
            *c /= n;
        }
        out.push(x);
    }
    out
}

/// The analytic plant's replay equals the independent integrator (same method, so to rounding).
#[test]
fn replay_matches_an_independent_integrator() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("wrench.csv");
    write_input(&input);
    let out = dir.path().join("a");
    let o = ftauv(&[
        "replay",
        "--plant",
        "analytic",
        "--input",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--r",
        "1,2,3",
        "--q",
        "1,0,0,0",
        "--v",
        "0.5,0,0",
        "--omega",
        "0.2,-0.1,0.3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let traj = read_trajectory(&out.join("trajectory.csv"));
    assert_eq!(traj.len(), 4001);
    let rows: Vec<(f64, [f64; 6])> = csv::Reader::from_path(&input)
        .unwrap()
        .records()
        .map(|r| {
            let v: Vec<f64> = r.unwrap().iter().map(|x| x.parse().unwrap()).collect();
            (v[0], [v[1], v[2], v[3], v[4], v[5], v[6]])
        })
        .collect();
    let wrench = |t: f64| rows.iter().rev().find(|(ti, _)| *ti <= t).map_or(rows[0].1, |r| r.1);
    let x0 = [1.0, 2.0, 3.0, 1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.2, -0.1, 0.3];
    let ind = independent(x0, wrench, 1e-3, 4000);
    let mut worst = 0f64;
    for (row, x) in traj.iter().zip(&ind) {
        for i in 0..13 {
            worst = worst.max((row[1 + i] - x[i]).abs());
        }
    }
    assert!(worst < 1e-9, "replay vs independent RK4: {worst:e}");
    // the applied wrench column is the recorded one
    assert_eq!(traj[60][14], rows[1].1[0]);
}

/// Replaying a run's logged applied wrench (sampled control, every step logged) reproduces the
/// run's trajectory.
#[test]
fn replay_reproduces_a_logged_run() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let o = ftauv(&[
        "run",
        "--duration",
        "5",
        "--control-rate",
        "1000",
        "--limit-force",
        "1000",
        "--uncertainty",
        "0",
        "--decimation",
        "1",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let out = dir.path().join("replay");
    let o = ftauv(&["replay", "--input", run.join("timeseries.csv").to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let traj = read_trajectory(&out.join("trajectory.csv"));
    let logged: Vec<Vec<f64>> = {
        let mut r = csv::Reader::from_path(run.join("timeseries.csv")).unwrap();
        r.records().map(|rec| rec.unwrap().iter().map(|v| v.parse().unwrap_or(f64::NAN)).collect()).collect()
    };
    assert_eq!(traj.len(), logged.len());
    let worst = traj
        .iter()
        .zip(&logged)
        .map(|(a, b)| (0..3).map(|i| (a[1 + i] - b[1 + i]).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "replayed vs logged position: {worst:e} m");
}

/// Through MuJoCo (callback) the same recording gives the same trajectory within the compare
/// tolerance.
#[cfg(feature = "mujoco")]
#[test]
fn replay_through_both_plants_agrees() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("wrench.csv");
    write_input(&input);
    let run = |plant: &str, name: &str| {
        let out = dir.path().join(name);
        let o = ftauv(&[
            "replay",
            "--plant",
            plant,
            "--model",
            "models/kambara.xml",
            "--input",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        read_trajectory(&out.join("trajectory.csv"))
    };
    let (a, m) = (run("analytic", "a"), run("mujoco", "m"));
    let worst =
        a.iter().zip(&m).map(|(x, y)| (0..3).map(|i| (x[1 + i] - y[1 + i]).abs()).fold(0.0, f64::max)).fold(0.0, f64::max);
    assert!(worst < 1e-4, "analytic vs MuJoCo replay: {worst:e} m");
}

#[test]
fn bad_input_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("t,fx,fy,fz,mx,my\n0,1,2,3,4,5\n1,1,2,3,4,5\n", "missing columns mz"),
        ("fx,fy,fz,mx,my,mz\n1,2,3,4,5,6\n", "missing column `t`"),
        ("t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n0.5,1,2,3,4,5,6\n0.4,1,2,3,4,5,6\n", "line 4: time 0.4 s does not increase"),
        ("t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n1,NaN,2,3,4,5,6\n", "line 3: `fx` = NaN is not finite"),
        ("t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n1,x,2,3,4,5,6\n", "is not a number"),
        ("t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n", "at least two are needed"),
        ("t,fx,fy,fz,mx,my,mz\n0,1,2,3\n", "line 2"),
    ];
    for (i, (text, expect)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{i}.csv"));
        std::fs::write(&p, text).unwrap();
        let o = ftauv(&["replay", "--input", p.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(expect), "expected `{expect}` in `{err}`");
    }
    let o = ftauv(&["replay", "--input", "no/such.csv", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let p = dir.path().join("ok.csv");
    write_input(&p);
    let o = ftauv(&["replay", "--input", p.to_str().unwrap(), "--out", dir.path().to_str().unwrap(), "--q", "1,1,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unit quaternion"));
}
