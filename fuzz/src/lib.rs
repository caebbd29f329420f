//! The entry points of graspwell's fuzz targets, one per input kind, and the contract
//! each one checks. The fuzz targets (fuzz_targets/*.rs) call them on libFuzzer's
//! inputs; tests/fuzz_corpus.rs includes this file and replays every committed corpus
//! input through them in the ordinary `cargo test`, so a crash once found stays fixed.
//!
//! The contract, for every input: the library returns `Ok` or a typed `Err`, never
//! panics, never hangs, and never returns a NaN or an infinity where a result is a
//! number. A violated contract is a panic here (libFuzzer reports it as a crash).
//!
//! Only graspwell and nalgebra are used, so that the main package's tests can include
//! this file without the fuzzing dependencies.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use graspwell::analysis::{
    Direction, Grasp, Settings, Squeeze, Workspace, alpha_max, alpha_max_linear, preload,
};
use graspwell::hand::{FingerSpec, HandData, build_hand, forward_kinematics};
use graspwell::object::ObjectModel;

/// The repository root: the crate folder of graspwell (this file is built both from
/// fuzz/, as graspwell-fuzz, and from the main package, as a test module).
fn root() -> &'static Path {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    ROOT.get_or_init(|| {
        let here = Path::new(env!("CARGO_MANIFEST_DIR"));
        [here, here.parent().unwrap_or(here)]
            .into_iter()
            .find(|d| d.join("examples/paper_table1.toml").is_file())
            .unwrap_or(here)
            .to_path_buf()
    })
}

/// Panic unless `v` is finite: the contract's "no NaN or infinity in a result".
fn finite(what: &str, v: f64) {
    assert!(v.is_finite(), "{what} = {v} is not finite");
}

/// A hand input: a URDF (text starting with `<`) given the paper hand's three fingers,
/// or else a hand description file (TOML) in robots/, whose `urdf` resolves there
/// (robots/paper_hand.urdf, robots/four_finger.urdf). A hand that loads must have
/// finite kinematics at its mid-range configuration.
pub fn hand_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let model = if text.trim_start().starts_with('<') {
        let path = root().join("robots/fuzz_input.urdf");
        let Ok(robot) = graspwell::hand::parse_urdf(&text, &path) else {
            return;
        };
        let specs: Vec<FingerSpec> = ["f1", "f2", "f3"]
            .iter()
            .map(|f| FingerSpec {
                name: f.to_string(),
                base_link: "palm".into(),
                tip_link: format!("{f}_distal"),
                pad: Default::default(),
            })
            .collect();
        let Ok(model) = build_hand(
            "fuzz",
            &robot,
            &graspwell::error::Source::from(path.as_path()),
            &specs,
            &|i| format!("finger[{i}]"),
        ) else {
            return;
        };
        model
    } else {
        let path = root().join("robots/fuzz_input.toml");
        match graspwell::hand::parse_hand(&text, &path) {
            Ok(h) => h.model,
            Err(_) => return,
        }
    };
    let q = model.mid_configuration();
    for (j, v) in model.joints.iter().zip(&q) {
        finite(&format!("mid-range value of joint '{}'", j.name), *v);
    }
    let mut data = HandData::new(&model);
    forward_kinematics(&model, &mut data, &q);
    for (f, p) in model.fingers.iter().zip(&data.p_wpad) {
        for c in p.iter() {
            finite(&format!("pad centre of finger '{}'", f.name), *c);
        }
    }
}

/// A scenario file in examples/ (its `hand` resolves from there, e.g.
/// `../robots/paper_hand.toml`). A scenario that loads has its `[search]` table
/// parsed, and its first object variant evaluated along its first two directions: every
/// alpha_max finite and >= 0.
pub fn scenario_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let path = root().join("examples/fuzz_input.toml");
    let Ok(mut sc) = graspwell::io::parse_scenario(&text, &path) else {
        return;
    };
    if sc.search.is_some() {
        let _ = graspwell::planner::SearchSpace::from_scenario(&sc);
    }
    // Enough to reach the preload and the continuation, bounded in time per input.
    sc.directions.truncate(2);
    sc.variants.truncate(1);
    if let Ok(table) = graspwell::study::evaluate_table(&sc) {
        for r in table.cells.iter().flatten() {
            finite("alpha_max", r.alpha_max);
            assert!(r.alpha_max >= 0.0, "alpha_max = {} < 0", r.alpha_max);
        }
    }
}

/// A task file. A task that loads has at least one direction, each finite and nonzero
/// with a finite required magnitude > 0.
pub fn task_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let path = root().join("examples/fuzz_input.toml");
    let Ok(task) = graspwell::io::parse_task(&text, &path) else {
        return;
    };
    assert!(!task.directions.is_empty(), "a task without directions");
    for d in &task.directions {
        for v in d.direction.wrench_w.iter() {
            finite(&format!("direction '{}'", d.name), *v);
        }
        assert!(d.direction.wrench_w.norm() > 0.0, "zero direction");
        finite("required", d.required);
        assert!(d.required > 0.0, "required = {} <= 0", d.required);
    }
}

/// The paper's Table 1 scenario, loaded once.
fn paper() -> &'static graspwell::io::Scenario {
    static SC: OnceLock<graspwell::io::Scenario> = OnceLock::new();
    SC.get_or_init(|| {
        graspwell::io::load_scenario(&root().join("examples/paper_table1.toml"))
            .expect("examples/paper_table1.toml loads")
    })
}

/// Typed values decoded from fuzz bytes: each scalar is, by a tag byte, its nominal
/// value, a special value (0, -0, NaN, +-inf, subnormal, huge), raw f64 bits, or the
/// nominal scaled by a power of two in [2^-32, 2^32] (either sign) or perturbed by up
/// to +-100 %. So the fuzzer reaches both plausible and hostile values quickly.
struct Decoder<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Decoder<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// A scalar around `nominal`; `scale` stands in for a zero nominal when scaling.
    fn scalar(&mut self, nominal: f64, scale: f64) -> f64 {
        const SPECIAL: [f64; 12] = [
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            5e-324,
            1e-300,
            1e300,
            f64::MAX,
            -1.0,
            1.0,
        ];
        let base = if nominal == 0.0 { scale } else { nominal };
        match self.byte() % 8 {
            0 => nominal,
            1 => SPECIAL[self.byte() as usize % SPECIAL.len()],
            2 => {
                let mut b = [0u8; 8];
                for x in &mut b {
                    *x = self.byte();
                }
                f64::from_le_bytes(b)
            }
            3..=5 => base * 2f64.powf(f64::from(self.byte() as i8) / 4.0),
            6 => -base * 2f64.powf(f64::from(self.byte() as i8) / 4.0),
            _ => nominal + base * f64::from(self.byte() as i8) / 128.0,
        }
    }
}

/// The evaluator on typed inputs: the paper's grasp (examples/paper_table1.toml) with
/// the Young modulus, second moment of area, friction per contact, gains per joint,
/// pad compliances, squeeze, disturbance direction (a wrench), analysis settings and
/// mode taken from the fuzz bytes, fed through the library's API (object model,
/// preload, alpha_max or alpha_max_linear). Either a typed error, or an alpha_max that
/// is finite and >= 0 with a finite limit state.
pub fn evaluator(data: &[u8]) {
    let sc = paper();
    let mut d = Decoder { data, pos: 0 };
    let young_modulus = d.scalar(15.0e9, 1.0);
    let j_z = d.scalar(4.908738521234052e-10, 1.0);
    let mu: Vec<f64> = sc.mu.iter().map(|&m| d.scalar(m, 1.0)).collect();
    let kp: Vec<f64> = sc.kp.iter().map(|&k| d.scalar(k, 1.0)).collect();
    let mut hand = sc.hand.model.clone();
    let (c_n, c_t) = (d.scalar(1.0e-5, 1e-5), d.scalar(1.5e-5, 1e-5));
    for f in &mut hand.fingers {
        f.pad.c_normal = c_n;
        f.pad.c_tangential = c_t;
    }
    let lambda = d.scalar(20.0, 1.0);
    let base = sc.directions[d.byte() as usize % sc.directions.len()]
        .direction
        .wrench_w;
    let mut w = [0.0; 6];
    for (k, c) in w.iter_mut().enumerate() {
        *c = d.scalar(base[k], 1.0);
    }
    let mut settings = Settings {
        alpha_cap: d.scalar(1000.0, 1.0),
        alpha_tolerance: d.scalar(1e-6, 1e-6),
        step_tolerance: d.scalar(1e-5, 1e-5),
        ..Settings::default()
    };
    let mode = d.byte();
    settings.update_geometry = mode & 2 == 0;

    let Ok(mut object) = ObjectModel::beam(sc.x0_oc.clone(), young_modulus, j_z) else {
        return;
    };
    object.e_max = sc.e_max;
    let grasp = Grasp {
        hand: &hand,
        object,
        fingers: sc.fingers.clone(),
        x_wo: sc.x_wo,
        kp,
        mu,
    };
    let squeeze = Squeeze {
        lambda,
        pattern: None,
    };
    let Ok(pre) = preload(&grasp, &squeeze, &sc.q_start, &settings) else {
        return;
    };
    let mut ws = Workspace::new(&grasp);
    let dir = Direction::wrench(w);
    let result = if mode & 1 == 0 {
        alpha_max(&grasp, &pre, &dir, &settings, &mut ws)
    } else {
        alpha_max_linear(&grasp, &pre, &dir, &settings, &mut ws)
    };
    let Ok(r) = result else {
        return;
    };
    finite("alpha_max", r.alpha_max);
    assert!(r.alpha_max >= 0.0, "alpha_max = {} < 0", r.alpha_max);
    let l = &r.limit;
    for v in l.f_c.iter().flatten().chain(&l.q).chain(&l.torques) {
        finite("limit state", *v);
    }
    finite("energy", l.energy);
}
