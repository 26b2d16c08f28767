//! Hostile input, fed in bulk: scenario TOML, replay CSV and MJCF files mutated from the valid
//! ones (lines deleted, duplicated and retyped, numbers made extreme, the file truncated, garbage
//! bytes inserted). Each must give a clear error or a valid run — never a panic, a hang or a
//! silently changed value. proptest counts a panic as a failure and shrinks it to a minimal case.
//!
//! What "clear" means here: one line, naming what is wrong, of bounded length (values it quotes
//! are cut, `ftauv::io::input::echo`). What "valid" means: the accepted scenario round-trips through
//! the echoed `scenario.toml` unchanged, and a short run of it either finishes or fails with an
//! error (divergence, engine), not a panic.

use ftauv::sim::experiment::{self, RunSpec};
use ftauv::sim::scenario::Scenario;
use ftauv::sim::registry::SchemeName;
use proptest::prelude::*;

/// Values a mutation puts where a value was.
const RETYPED: &[&str] = &[
    "\"x\"",
    "true",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "-0.0",
    "5e-324",
    "9223372036854775807",
    "[1.0, 2.0, 3.0, 4.0, 5.0]",
    "[]",
    "[\"a\", 1]",
    "{ a = 1 }",
    "\"none\"",
    "\"15/17\"",
    "\"1/0\"",
    "1979-05-27",
];

/// One mutation of a text file, as data (so that proptest can shrink it).
#[derive(Clone, Debug)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    /// Replace the value of the `i`-th `key = value` line.
    Retype(usize, usize),
    /// Replace the `i`-th number in the text.
    Extreme(usize, usize),
    Truncate(usize),
    Garbage(usize, Vec<u8>),
    /// A very long value in place of the `i`-th number.
    Long(usize),
    /// The `i`-th number scaled by a factor: mostly still valid, so accepted files get exercised.
    Scale(usize, usize),
}

/// Factors of [`Mutation::Scale`].
const FACTORS: &[f64] = &[0.5, 0.9, 1.1, 2.0, 10.0, -1.0, 0.0, 1e-3];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), 0..RETYPED.len()).prop_map(|(i, v)| Mutation::Retype(i, v)),
        (any::<usize>(), 0..RETYPED.len()).prop_map(|(i, v)| Mutation::Extreme(i, v)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..8)).prop_map(|(i, g)| Mutation::Garbage(i, g)),
        any::<usize>().prop_map(Mutation::Long),
        (any::<usize>(), 0..FACTORS.len()).prop_map(|(i, f)| Mutation::Scale(i, f)),
        (any::<usize>(), 0..FACTORS.len()).prop_map(|(i, f)| Mutation::Scale(i, f)),
    ]
}

/// Byte offsets of the numbers in `text` (a run of digits, with a sign, point or exponent).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = vec![];
    let mut i = 0;
    while i < text.len() {
        if text[i].is_ascii_digit() && (i == 0 || !text[i - 1].is_ascii_alphanumeric() && text[i - 1] != b'_') {
            let start = if i > 0 && text[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < text.len() && (text[j].is_ascii_digit() || matches!(text[j], b'.' | b'e' | b'E' | b'-' | b'+')) {
                j += 1;
            }
            out.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &[u8], m: &Mutation, assign: u8) -> Vec<u8> {
    let lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
    let join = |ls: Vec<&[u8]>| ls.join(&b'\n');
    match m {
        Mutation::DeleteLine(i) => {
            let k = i % lines.len();
            join(lines.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, l)| *l).collect())
        }
        Mutation::DuplicateLine(i) => {
            let k = i % lines.len();
            let mut ls = lines.clone();
            ls.insert(k, lines[k]);
            join(ls)
        }
        Mutation::Retype(i, v) => {
            let with: Vec<usize> = (0..lines.len()).filter(|&j| lines[j].contains(&assign)).collect();
            if with.is_empty() {
                return text.to_vec();
            }
            let k = with[i % with.len()];
            let pos = lines[k].iter().position(|&b| b == assign).unwrap();
            let mut line = lines[k][..=pos].to_vec();
            let value =
                if assign == b'=' { format!(" {}", RETYPED[*v]) } else { format!("\"{}\"", RETYPED[*v].replace('"', "")) };
            line.extend_from_slice(value.as_bytes());
            let mut ls: Vec<Vec<u8>> = lines.iter().map(|l| l.to_vec()).collect();
            ls[k] = line;
            ls.join(&b'\n')
        }
        Mutation::Extreme(i, v) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_vec();
            }
            let (a, b) = nums[i % nums.len()];
            let extremes = ["1e308", "-1e308", "0", "-0.0", "5e-324", "1e-300", "123456789012345678901234567890", "-1", "1e30"];
            [&text[..a], extremes[v % extremes.len()].as_bytes(), &text[b..]].concat()
        }
        Mutation::Truncate(i) => text[..i % text.len()].to_vec(),
        Mutation::Garbage(i, g) => {
            let k = i % text.len();
            [&text[..k], g.as_slice(), &text[k..]].concat()
        }
        Mutation::Scale(i, f) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_vec();
            }
            let (a, b) = nums[i % nums.len()];
            let Some(x) = std::str::from_utf8(&text[a..b]).ok().and_then(|t| t.parse::<f64>().ok()) else { return text.to_vec() };
            let y = x * FACTORS[*f];
            // keep integers integers (seeds, exponents' parts), floats floats
            let y = if text[a..b].contains(&b'.') || text[a..b].contains(&b'e') {
                format!("{y:?}")
            } else {
                format!("{}", y.trunc() as i64)
            };
            [&text[..a], y.as_bytes(), &text[b..]].concat()
        }
        Mutation::Long(i) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_vec();
            }
            let (a, b) = nums[i % nums.len()];
            [&text[..a], "9".repeat(200_000).as_bytes(), &text[b..]].concat()
        }
    }
}

/// A clear message: non-empty, one line, of bounded length.
fn assert_clear(e: &str) {
    assert!(!e.trim().is_empty(), "empty error message");
    assert!(!e.contains('\n'), "message of more than one line: {e}");
    assert!(e.len() < 2_000, "message of {} bytes: {}...", e.len(), &e[..200]);
}

/// `s` cut to a few hundred steps (keeping every field's meaning), for a quick run.
fn short(s: &Scenario) -> Option<Scenario> {
    let mut q = s.clone();
    let per = q.steps_per_sample().max(1);
    q.duration_s = q.dt_s * (per.max(50) * 4).min(s.steps()) as f64;
    q.validate().ok().map(|()| q)
}

/// A fixed seed: the same cases on every run (CI is reproducible; a failure names its case).
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 600,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_f7a0),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Mutated scenario files: a clear error, or a scenario that round-trips through its echo
    /// unchanged and runs (or fails cleanly) with every scheme.
    #[test]
    fn mutated_scenarios_error_clearly_or_round_trip_and_run(ms in proptest::collection::vec(mutation(), 1..4)) {
        let mut text = std::fs::read("scenarios/paper.toml").unwrap();
        for m in &ms {
            text = apply(&text, m, b'=');
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, &text).unwrap();
        match Scenario::load(path.to_str().unwrap()) {
            Err(e) => assert_clear(&e.to_string()),
            Ok(s) => {
                let echoed = s.to_toml();
                let back = Scenario::from_toml(&echoed).expect("the echo parses");
                prop_assert_eq!(&back, &s, "the echoed scenario.toml changed a value");
                prop_assert_eq!(back.to_toml(), echoed);
                if let Some(q) = short(&s) {
                    for scheme in SchemeName::ALL {
                        if let Err(e) = experiment::run(&RunSpec::analytic(scheme, q.clone())) {
                            assert_clear(&format!("{:#}", anyhow::Error::from(e)));
                        }
                    }
                }
            }
        }
    }

    /// Mutated wrench files: a clear error, or a log that replays (or fails cleanly).
    #[test]
    fn mutated_wrench_files_error_clearly_or_replay(ms in proptest::collection::vec(mutation(), 1..4)) {
        let mut text = String::from("t,fx,fy,fz,mx,my,mz\n");
        for k in 0..40 {
            let t = k as f64 * 1e-3;
            text.push_str(&format!("{t},{},{},-20.5,1.5,-2.25,0.5\n", 100.0 * (t * 7.0).sin(), 3.0));
        }
        let mut bytes = text.into_bytes();
        for m in &ms {
            bytes = apply(&bytes, m, b',');
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("w.csv");
        std::fs::write(&path, &bytes).unwrap();
        match ftauv::studies::replay::WrenchLog::from_csv(&path) {
            Err(e) => assert_clear(&e.to_string()),
            Ok(log) => {
                let (t0, t1) = log.span();
                if (t1 - t0) <= 1.0 && log.skipped_rows(1e-3).0 == 0 {
                    let x0 = Scenario::paper().initial_state();
                    let p = ftauv::model::vehicle::VehicleParams::kambara();
                    let mut plant = ftauv::model::plant::AnalyticPlant::new(p, 1e-3, t0, x0).unwrap();
                    if let Err(e) = ftauv::studies::replay::replay(&mut plant, &log, ftauv::model::disturbance::Disturbance::off()) {
                        assert_clear(&e.to_string());
                    }
                }
            }
        }
    }
}

/// The model file `model` after the mutations `ms`: a clear error, or `s` runs briefly with the
/// ft-output scheme on each of `setups` (or fails cleanly).
#[cfg(feature = "mujoco")]
fn mutated_model_runs(
    model: &str,
    ms: &[Mutation],
    s: &Scenario,
    setups: &[(ftauv::sim::experiment::PlantKind, ftauv::model::plant::Coupling)],
) {
    let mut text = std::fs::read(model).unwrap();
    for m in ms {
        text = apply(&text, m, b'"');
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.xml");
    std::fs::write(&path, &text).unwrap();
    for &(kind, coupling) in setups {
        let r = ftauv::sim::experiment::PlantSetup::new(kind, coupling, Some(std::path::Path::new(&path)))
            .and_then(|p| RunSpec::new(p, SchemeName::FT_OUTPUT, s.clone()))
            .and_then(|spec| experiment::run(&spec).map(|_| ()));
        if let Err(e) = r {
            assert_clear(&format!("{:#}", anyhow::Error::from(e)));
        }
    }
}

#[cfg(feature = "mujoco")]
proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..config() })]

    /// Mutated MJCF models: MuJoCo's (or ftauv's) clear error, or a model both plants can be
    /// built from that runs briefly on MuJoCo (or fails cleanly), with either coupling.
    #[test]
    fn mutated_models_error_clearly_or_run(ms in proptest::collection::vec(mutation(), 1..3)) {
        use ftauv::sim::experiment::PlantKind;
        use ftauv::model::plant::Coupling;
        let mut s = Scenario::paper();
        s.duration_s = 0.05;
        s.control = ftauv::sim::scenario::ControlTiming::Sampled { rate_hz: 1000.0, discretization: Default::default() };
        mutated_model_runs("models/kambara.xml", &ms, &s, &[(PlantKind::Mujoco, Coupling::Callback), (PlantKind::Mujoco, Coupling::Xfrc)]);
    }
}

#[cfg(feature = "mujoco")]
proptest! {
    #![proptest_config(ProptestConfig { cases: 150, ..config() })]

    /// Mutated thruster models (the BlueROV2 Heavy's eight T200 as MJCF actuators): a clear
    /// error, or thrusters both plants fly briefly in a current (or fail cleanly).
    #[test]
    fn mutated_thruster_models_error_clearly_or_run(ms in proptest::collection::vec(mutation(), 1..3)) {
        use ftauv::sim::experiment::PlantKind;
        use ftauv::model::plant::Coupling;
        let mut s = Scenario::load("scenarios/bluerov2-heavy-thrusters.toml").unwrap();
        s.duration_s = 0.05;
        mutated_model_runs("models/bluerov2-heavy.xml", &ms, &s, &[(PlantKind::Analytic, Coupling::Callback), (PlantKind::Mujoco, Coupling::Callback)]);
    }

    /// Mutated thruster-and-current scenarios (`paper-thrusters-current` as a file): a clear
    /// error, or a scenario that round-trips and runs briefly on the thrusters (or fails cleanly).
    #[test]
    fn mutated_thruster_scenarios_error_clearly_or_run(ms in proptest::collection::vec(mutation(), 1..4)) {
        use ftauv::sim::experiment::{PlantKind, PlantSetup};
        use ftauv::model::plant::Coupling;
        let mut text = Scenario::paper_thrusters_current().to_toml().into_bytes();
        for m in &ms {
            text = apply(&text, m, b'=');
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, &text).unwrap();
        match Scenario::load(path.to_str().unwrap()) {
            Err(e) => assert_clear(&e.to_string()),
            Ok(s) => {
                let back = Scenario::from_toml(&s.to_toml()).expect("the echo parses");
                prop_assert_eq!(&back, &s);
                if let Some(q) = short(&s) {
                    let p = PlantSetup::new(PlantKind::Analytic, Coupling::Callback, Some(std::path::Path::new("models/kambara-thrusters.xml"))).unwrap();
                    let r = RunSpec::new(p, SchemeName::FT_OUTPUT, q).and_then(|spec| experiment::run(&spec).map(|_| ()));
                    if let Err(e) = r {
                        assert_clear(&format!("{:#}", anyhow::Error::from(e)));
                    }
                }
            }
        }
    }
}

/// Every fixed-length array of a scenario file rejects an extra element, naming the field.
#[test]
fn every_fixed_length_array_rejects_extra_elements() {
    let text = Scenario::paper().to_toml();
    let mut table = String::new();
    let mut checked = 0;
    for line in text.lines() {
        if line.starts_with('[') {
            table = line.trim_matches(['[', ']']).to_string();
        }
        let Some((key, value)) = line.split_once(" = ") else { continue };
        if !value.starts_with('[') {
            continue;
        }
        let longer = text.replacen(line, &format!("{key} = {}, 1.0]", value.trim_end_matches(']')), 1);
        let e = Scenario::from_toml(&longer).unwrap_err();
        let field = if table.is_empty() { key.to_string() } else { format!("{table}.{key}") };
        assert!(e.starts_with(&format!("{field}: invalid length")), "{field}: {e}");
        checked += 1;
    }
    assert_eq!(checked, 18, "the paper scenario has 18 fixed-length arrays");
    let init = "r = [1.0, 2.0, 3.0, 4.0]\nq = [1.0, 0.0, 0.0, 0.0]\nv = [0.0, 0.0, 0.0]\nomega = [0.0, 0.0, 0.0]\n";
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("init.toml");
    std::fs::write(&p, init).unwrap();
    let e = ftauv::studies::replay::InitialState::from_file(&p).unwrap_err().to_string();
    assert!(e.contains("r: invalid length 4"), "{e}");
}

/// Every fixed-length array of a sweep spec (with the commented-out tables switched on) rejects
/// an extra and a missing element, naming the field.
#[test]
fn every_fixed_length_array_of_a_sweep_spec_is_exact() {
    let text = std::fs::read_to_string("sweeps/paper-robustness.toml").unwrap();
    // the optional tables' arrays, switched on (their tables' other fields are not needed to parse)
    let text = ["# [sensors]", "# seed = \"per-draw\"           # or", "# scale = [0.5, 2.0]", "# [current]", "# seed", "# speed_scale", "# set_deg"]
        .iter()
        .fold(text, |t, c| t.replace(c, c.trim_start_matches("# ")));
    let mut table = String::new();
    let mut checked = 0;
    for line in text.lines() {
        if line.starts_with('[') {
            table = line.trim_matches(['[', ']']).to_string();
        }
        let Some((key, value)) = line.split_once(" = ") else { continue };
        let value = value.split('#').next().unwrap().trim();
        if !value.starts_with("[0") && !value.starts_with("[1") {
            continue;
        }
        let field = format!("{table}.{key}");
        let inner = value.trim_matches(['[', ']']);
        for bad in [format!("[{inner}, 1.0]"), format!("[{}]", inner.split(',').next().unwrap())] {
            let e = ftauv::studies::sweep::SweepSpec::from_toml(&text.replacen(line, &format!("{key} = {bad}"), 1)).unwrap_err();
            assert!(e.starts_with(&format!("{field}: invalid length")), "{field} = {bad}: {e}");
        }
        checked += 1;
    }
    assert_eq!(checked, 9, "the spec has 9 fixed-length arrays");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..config() })]

    /// Mutated sweep specs (`sweeps/paper-robustness.toml`): a clear one-line error naming what
    /// is wrong, or a sweep whose first draws give valid scenarios that round-trip and run
    /// briefly with every scheme of the spec (or fail cleanly, as a row would).
    #[test]
    fn mutated_sweep_specs_error_clearly_or_draw_and_run(ms in proptest::collection::vec(mutation(), 1..4)) {
        let mut text = std::fs::read("sweeps/paper-robustness.toml").unwrap();
        for m in &ms {
            text = apply(&text, m, b'=');
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("spec.toml");
        std::fs::write(&path, &text).unwrap();
        match ftauv::studies::sweep::Sweep::open(&path) {
            Err(e) => assert_clear(&format!("{e:#}")),
            Ok(sw) => {
                let n = sw.spec.draws.min(3);
                for i in 0..n {
                    let sc = sw.scenario(i);
                    prop_assert!(sc.validate().is_ok(), "draw {} is not a valid scenario", i);
                    prop_assert_eq!(Scenario::from_toml(&sc.to_toml()).expect("the draw's TOML parses"), sc);
                }
                for s in 0..sw.spec.schemes.len() {
                    let mut spec = sw.run_spec(0, s);
                    if let Some(q) = short(&spec.scenario) {
                        spec.scenario = q;
                        if let Err(e) = experiment::run_metrics(&spec) {
                            assert_clear(&format!("{:#}", anyhow::Error::from(e)));
                        }
                    }
                }
            }
        }
    }
}
