//! Kinematics of the paper hand (robots/paper_hand.toml): forward kinematics of all
//! fingers, forward kinematics plus every pad-centre Jacobian, and one inverse-kinematics
//! solve of all pads from a nearby start. Run with `cargo bench --bench kinematics`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use graspwell::hand::{
    HandData, IkSettings, IkTarget, forward_kinematics, inverse_kinematics, load_hand,
    point_jacobian,
};
use nalgebra::{Matrix3xX, Vector3};

fn kinematics(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/paper_hand.toml");
    let model = load_hand(&path).unwrap_or_else(|e| panic!("{e}")).model;
    let mut data = HandData::new(&model);
    let q0 = model.mid_configuration();
    let nf = model.fingers.len();
    let pads: Vec<Vector3<f64>> = model
        .fingers
        .iter()
        .map(|f| Vector3::from(f.pad.p_tpad))
        .collect();
    let mut jacs = vec![Matrix3xX::zeros(model.nq()); nf];

    let mut g = c.benchmark_group("paper_hand");
    g.sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));

    g.bench_function("fk_all_fingers", |b| {
        b.iter(|| {
            forward_kinematics(&model, &mut data, black_box(&q0));
            black_box(&data.p_wpad);
        })
    });

    g.bench_function("fk_and_pad_jacobians", |b| {
        b.iter(|| {
            forward_kinematics(&model, &mut data, black_box(&q0));
            for (k, jac) in jacs.iter_mut().enumerate() {
                point_jacobian(&model, &data, k, &pads[k], jac);
            }
            black_box(&jacs);
        })
    });

    // Targets at the mid-range configuration, start 0.05 rad away on every joint.
    forward_kinematics(&model, &mut data, &q0);
    let targets: Vec<IkTarget> = (0..nf)
        .map(|k| IkTarget {
            finger: k,
            p_w: data.p_wpad[k],
        })
        .collect();
    let start: Vec<f64> = q0
        .iter()
        .zip(&model.joints)
        .map(|(q, j)| (q + 0.05).clamp(j.lower, j.upper))
        .collect();
    let settings = IkSettings::default();
    let mut q = start.clone();
    inverse_kinematics(&model, &mut data, &targets, &mut q, &settings)
        .expect("IK from a nearby start converges");
    g.bench_function("ik_all_pads_nearby_start", |b| {
        b.iter(|| {
            q.copy_from_slice(&start);
            let r = inverse_kinematics(&model, &mut data, black_box(&targets), &mut q, &settings);
            black_box(r.unwrap());
        })
    });
    g.finish();
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
