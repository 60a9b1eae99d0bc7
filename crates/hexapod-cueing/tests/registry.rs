//! The cueing laws' registry: each law read from its own keys, an empty
//! table giving the shipped tuning, and every wrong key named.

use hexapod_core::input::TableError;
use hexapod_cueing::mpc::{MpcConfig, MpcParams};
use hexapod_cueing::optimal::{OptimalConfig, OptimalParams};
use hexapod_cueing::registry::{configure, LAWS};
use hexapod_cueing::washout::{ClassicalConfig, WashoutParams};

fn table(text: &str) -> toml::Table {
    toml::from_str(text).unwrap()
}

#[test]
fn an_empty_table_gives_each_law_its_shipped_tuning() {
    let names: Vec<&str> = LAWS.iter().map(|l| l.name).collect();
    assert_eq!(
        names,
        ["classical washout", "optimal washout", "mpc", "clairvoyant"]
    );
    for law in LAWS {
        let c = configure(law.name, &toml::Table::new(), 0.01).unwrap();
        assert_eq!(c.law(), law.name);
    }
    let c = configure("mpc", &toml::Table::new(), 0.01).unwrap();
    let mpc = c.as_any().downcast_ref::<MpcConfig>().unwrap();
    assert_eq!(mpc.mpc, MpcParams::default());
    assert_eq!(mpc.washout, WashoutParams::default());
    let c = configure("optimal washout", &toml::Table::new(), 0.01).unwrap();
    let o = c.as_any().downcast_ref::<OptimalConfig>().unwrap();
    assert_eq!(o.optimal, OptimalParams::default());
    let c = configure("classical washout", &toml::Table::new(), 0.01).unwrap();
    let w = c.as_any().downcast_ref::<ClassicalConfig>().unwrap();
    assert_eq!(w.washout, WashoutParams::default());
    assert!(configure("clairvoyant", &toml::Table::new(), 0.01)
        .unwrap()
        .plans_ahead());
}

#[test]
fn each_key_is_read_where_the_law_keeps_it() {
    // the MPC's own keys and its prediction's share `[cueing.mpc]`; the
    // tilt limit is given in degrees and kept in radians
    let t = table(
        "[mpc]\nhorizon_s = 3.0\nprediction_decay_s = 2.5\ntrend_horizon_s = 0.4\n\
         tilt_rate_limit_deg_s = 6.0\nsolver = \"clarabel\"\n[washout]\nforce_scale = 0.7\n",
    );
    let c = configure("mpc", &t, 0.01).unwrap();
    let m = c.as_any().downcast_ref::<MpcConfig>().unwrap();
    assert_eq!(m.mpc.horizon_s, 3.0);
    assert_eq!(m.mpc.prediction.decay_s, 2.5);
    assert_eq!(m.mpc.prediction.trend_horizon_s, 0.4);
    assert!((m.mpc.tilt_rate_limit_rad_s - 6f64.to_radians()).abs() < 1e-15);
    assert_eq!(m.washout.force_scale, 0.7);
    // the others keep their defaults
    let d = MpcParams::default();
    assert_eq!(
        (m.mpc.blocks, m.mpc.prediction.steady_hold_s),
        (d.blocks, d.prediction.steady_hold_s)
    );
}

#[test]
fn every_wrong_key_is_named() {
    let cases: [(&str, &str, &str); 9] = [
        ("mpc", "[mpc]\nhorizon = 3.0\n", "mpc.horizon"),
        ("mpc", "[mpc]\nblocks = 1\n", "mpc.blocks"),
        ("mpc", "[mpc]\nblocks = -3\n", "mpc.blocks"),
        ("mpc", "[mpc]\nsolver = \"gurobi\"\n", "mpc.solver"),
        (
            "mpc",
            "[mpc]\nprediction_decay_s = -1.0\n",
            "mpc.prediction_decay_s",
        ),
        ("mpc", "[mpc]\nhorizon_s = 1.0\n", "mpc.horizon_s"),
        (
            "classical washout",
            "[washout]\ntilt_zeta = 0.0\n",
            "washout.tilt_zeta",
        ),
        ("classical washout", "[mpc]\nhorizon_s = 3.0\n", "mpc"),
        (
            "optimal washout",
            "[optimal]\nangle_weight = \"x\"\n",
            "optimal.angle_weight",
        ),
    ];
    for (law, text, key) in cases {
        let e = configure(law, &table(text), 0.01).unwrap_err();
        assert_eq!(e.key(), key, "{law} with {text:?}: {e}");
    }
    // a table the law does not read is refused, naming it
    let e = configure(
        "clairvoyant",
        &table("[washout]\nforce_scale = 0.5\n"),
        0.01,
    )
    .unwrap_err();
    assert!(
        matches!(&e, TableError::Parse { message, .. } if message.contains("washout")),
        "{e}"
    );
    let e = configure("kalman", &toml::Table::new(), 0.01).unwrap_err();
    assert_eq!(e.key(), "law");
    assert!(e.to_string().contains("\"clairvoyant\""), "{e}");
}
