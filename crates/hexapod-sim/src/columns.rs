//! The columns of a run's time series, named once. [`Columns`] writes the
//! header and every row from the same list of groups, so that readers — the
//! summary, the report, tests — find a column by its name and never by its
//! place.

use hexapod_core::JointColumn;
use nalgebra::Vector6;

/// Names of the pose coordinates, with units, as they appear in columns.
pub const AXES: [&str; 6] = ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"];

/// The commanded wrench `Jᵀ·F` on the platform, per axis of {B}, as columns
/// name it (moment about the {P} origin) — the "control action per axis".
pub const WRENCH: [&str; 6] = ["fx_n", "fy_n", "fz_n", "mx_n_m", "my_n_m", "mz_n_m"];

/// What one control tick records.
#[derive(Debug, Clone, Copy)]
pub struct Tick<'a> {
    /// Time of the tick [s].
    pub time_s: f64,
    /// Reference pose coordinates [m, rad].
    pub reference: &'a Vector6<f64>,
    /// True pose coordinates [m, rad].
    pub actual: &'a Vector6<f64>,
    /// Reference minus actual, angles wrapped [m, rad].
    pub error: &'a Vector6<f64>,
    /// True actuated coordinates `q` [m].
    pub q_m: &'a Vector6<f64>,
    /// Their reference `q_d` [m], by inverse kinematics of the reference pose.
    pub q_ref_m: &'a Vector6<f64>,
    /// The reference rates `q̇_d` [m/s].
    pub qd_ref_m_s: &'a Vector6<f64>,
    /// The pose coordinates the controller was given: true with ideal
    /// sensors, else by forward kinematics of the readings [m, rad].
    pub measured: &'a Vector6<f64>,
    /// Commanded forces [N].
    pub command_n: &'a Vector6<f64>,
    /// Forces the drives deliver [N].
    pub applied_n: &'a Vector6<f64>,
    /// The commanded wrench `Jᵀ·F` [N, N·m].
    pub wrench: &'a Vector6<f64>,
    /// The controller's own signals, in the order of its names.
    pub signals: &'a [f64],
}

/// The groups of standard columns, in order: how each is named, from which
/// field of a [`Tick`] its values come.
type Values = for<'a> fn(&'a Tick<'a>) -> &'a [f64];
/// A column's name from its index in the group and the unit of the legs'
/// coordinate.
type Name = fn(usize, &str) -> String;

const GROUPS: [(Name, Values); 10] = [
    (
        |i, _| format!("ref_{}", AXES[i]),
        |t| t.reference.as_slice(),
    ),
    (|i, _| AXES[i].to_string(), |t| t.actual.as_slice()),
    (|i, _| format!("err_{}", AXES[i]), |t| t.error.as_slice()),
    (
        |i, _| format!("meas_{}", AXES[i]),
        |t| t.measured.as_slice(),
    ),
    (
        |i, unit| JointColumn::Position.name(i + 1, unit),
        |t| t.q_m.as_slice(),
    ),
    (
        |i, unit| JointColumn::Reference.name(i + 1, unit),
        |t| t.q_ref_m.as_slice(),
    ),
    (
        |i, unit| JointColumn::ReferenceRate.name(i + 1, unit),
        |t| t.qd_ref_m_s.as_slice(),
    ),
    (
        |i, _| format!("force_cmd_leg{}_n", i + 1),
        |t| t.command_n.as_slice(),
    ),
    (
        |i, _| format!("force_leg{}_n", i + 1),
        |t| t.applied_n.as_slice(),
    ),
    (
        |i, _| format!("wrench_cmd_{}", WRENCH[i]),
        |t| t.wrench.as_slice(),
    ),
];

/// The columns of a run: `time_s`, the standard groups, the controller's signals.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    names: Vec<String>,
}

impl Columns {
    /// Number of standard columns (time and every group), before the signals.
    pub const STANDARD: usize = 1 + 6 * GROUPS.len();

    /// The columns of a run whose controller exposes `signals`, on legs
    /// whose coordinate has unit `coordinate_unit` (`"m"`).
    pub fn new(signals: &[String], coordinate_unit: &str) -> Self {
        let mut names = vec!["time_s".to_string()];
        for (name, _) in GROUPS {
            names.extend((0..6).map(|i| name(i, coordinate_unit)));
        }
        names.extend(signals.iter().cloned());
        Self { names }
    }

    /// The names, in row order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The controller's signals' names.
    pub fn signals(&self) -> &[String] {
        &self.names[Self::STANDARD..]
    }

    /// Where the column `name` is in a row.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Write `tick` into `row` (as long as the names). Allocates nothing.
    pub fn fill(&self, tick: &Tick, row: &mut [f64]) {
        debug_assert_eq!(row.len(), self.names.len());
        row[0] = tick.time_s;
        let mut at = 1;
        for (_, values) in GROUPS {
            let v = values(tick);
            row[at..at + v.len()].copy_from_slice(v);
            at += v.len();
        }
        row[at..].copy_from_slice(tick.signals);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header and the row come from one list: each value lands under the
    /// name of its group and index.
    #[test]
    fn every_value_lands_under_its_name() {
        let v = |k: f64| Vector6::from_fn(|i, _| k + i as f64);
        let (r, a, e, q, c, f, w) = (
            v(10.0),
            v(20.0),
            v(30.0),
            v(40.0),
            v(50.0),
            v(60.0),
            v(70.0),
        );
        let (qr, qdr, m) = (v(80.0), v(90.0), v(100.0));
        let signals = [1.5, 2.5];
        let tick = Tick {
            time_s: 0.25,
            reference: &r,
            actual: &a,
            error: &e,
            q_m: &q,
            q_ref_m: &qr,
            qd_ref_m_s: &qdr,
            measured: &m,
            command_n: &c,
            applied_n: &f,
            wrench: &w,
            signals: &signals,
        };
        let cols = Columns::new(&["s1".to_string(), "s2".to_string()], "m");
        let mut row = vec![0.0; cols.names().len()];
        cols.fill(&tick, &mut row);
        let at = |n: &str| row[cols.index(n).unwrap()];
        assert_eq!(at("time_s"), 0.25);
        assert_eq!(at("ref_pitch_rad"), 14.0);
        assert_eq!(at("yaw_rad"), 25.0);
        assert_eq!(at("err_x_m"), 30.0);
        assert_eq!(at("q_leg6_m"), 45.0);
        assert_eq!(at("q_ref_leg2_m"), 81.0);
        assert_eq!(at("qd_ref_leg6_m_s"), 95.0);
        assert_eq!(at("meas_roll_rad"), 103.0);
        assert_eq!(at("force_cmd_leg1_n"), 50.0);
        assert_eq!(at("force_leg3_n"), 62.0);
        assert_eq!(at("wrench_cmd_mz_n_m"), 75.0);
        assert_eq!(at("s2"), 2.5);
        assert_eq!(cols.signals(), ["s1", "s2"]);
    }

    /// The joint columns carry the unit of the legs' coordinate: a rotary
    /// leg's run would record `q_leg3_rad` and `qd_ref_leg3_rad_s`, and the
    /// readers find them by leg whatever the unit.
    #[test]
    fn joint_columns_carry_the_coordinates_unit() {
        use crate::record::{MemorySink, Sink};
        for unit in ["m", "rad"] {
            let cols = Columns::new(&[], unit);
            let names = cols.names();
            assert!(names.contains(&format!("q_leg3_{unit}")));
            assert!(names.contains(&format!("q_ref_leg3_{unit}")));
            assert!(names.contains(&format!("qd_ref_leg3_{unit}_s")));
            let mut sink = MemorySink::with_capacity(1);
            sink.begin(names).unwrap();
            let row: Vec<f64> = (0..names.len()).map(|k| k as f64).collect();
            sink.record(&row).unwrap();
            for (c, name) in [
                (JointColumn::Position, format!("q_leg3_{unit}")),
                (JointColumn::Reference, format!("q_ref_leg3_{unit}")),
                (JointColumn::ReferenceRate, format!("qd_ref_leg3_{unit}_s")),
            ] {
                assert_eq!(sink.joint(c, 3), sink.column(&name), "{name}");
                assert!(sink.joint(c, 3).is_some());
            }
        }
    }
}
