#![allow(missing_docs)]
use hexapod_core::kinematics::inverse_position;
use hexapod_core::Pose;
use hexapod_sim::cueing::judge::{delivered, perceive};
use hexapod_sim::cueing::mpc::{MpcCueing, MpcParams};
use hexapod_sim::cueing::tune::{cueing_scenarios, shipped_cases};
use hexapod_sim::cueing::washout::WashoutParams;
fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios = cueing_scenarios(std::path::Path::new(dir)).unwrap();
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let want: Vec<String> = std::env::args().skip(1).collect();
    for case in cases
        .iter()
        .filter(|c| want.iter().any(|w| c.name.contains(w.as_str())))
    {
        let vehicle_all: Vec<_> = (0..(case.duration_s * 100.0) as usize)
            .map(|k| case.signal.at(k as f64 * 0.01))
            .collect();
        let mut clair = hexapod_sim::cueing::clairvoyant::plan(
            model,
            &vehicle_all,
            0.01,
            &nalgebra::Vector3::zeros(),
            &Default::default(),
        )
        .unwrap()
        .replay(0.01);
        let mut mpc =
            MpcCueing::new(model, MpcParams::default(), WashoutParams::default(), 0.01).unwrap();
        let mut data = model.make_data();
        let home = *model.home();
        let (mut veh, mut plat, mut cues) = (vec![], vec![], vec![]);
        for k in 0..(case.duration_s * 100.0) as usize {
            let m = case.signal.at(k as f64 * 0.01);
            use hexapod_sim::cueing::tune::CueLaw;
            let cue = if std::env::var("CLAIR").is_ok() {
                clair.cue(&m.force_m_s2, &m.rate_rad_s)
            } else {
                mpc.step(&m.force_m_s2, &m.rate_rad_s).cue
            };
            veh.push(m);
            plat.push(delivered(&cue));
            cues.push(cue);
        }
        let pv = perceive(0.01, &veh);
        let pp = perceive(0.01, &plat);
        println!("== {}", case.name);
        for k in (0..cues.len()).step_by(
            std::env::var("STRIDE")
                .map(|v| v.parse().unwrap())
                .unwrap_or(10),
        ) {
            if k > 1200 {
                break;
            }
            let c = &cues[k];
            let pose = Pose::from_rpy(home.position_m + c.position_m, home.rpy_rad() + c.rpy_rad);
            inverse_position(model, &mut data, &pose).unwrap();
            let mg = model
                .legs()
                .iter()
                .enumerate()
                .map(|(i, l)| l.range.margin_m(data.q_m[i]))
                .fold(f64::INFINITY, f64::min);
            println!("{:5.2} acc {:6.2} {:6.2} {:6.2} pos {:7.3} {:7.3} {:7.3} ang {:6.2} {:6.2} {:6.2} deg  fv {:6.3} {:6.3}  fp {:6.3} {:6.3}  err {:6.3} {:6.3} mg {:5.1}mm",
                k as f64 * 0.01, c.acceleration_m_s2.x, c.acceleration_m_s2.y, c.acceleration_m_s2.z, c.position_m.x, c.position_m.y, c.position_m.z,
                c.rpy_rad.x.to_degrees(), c.rpy_rad.y.to_degrees(), c.rpy_rad.z.to_degrees(),
                pv[k].force_m_s2.x, pv[k].force_m_s2.y, pp[k].force_m_s2.x, pp[k].force_m_s2.y,
                pp[k].force_m_s2.x - pv[k].force_m_s2.x, pp[k].force_m_s2.y - pv[k].force_m_s2.y, mg * 1e3);
        }
    }
}
