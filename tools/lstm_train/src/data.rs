//! Training and test records: the Fig. 4 sea states synthesised by `barge_motion` (2000 s at
//! 0.1 s, the paper's Sect. 2.3), eight for training and Hs 3 m / Tp 12 s for testing.

use seakeeping::rao::RaoTable;
use seakeeping::sea::{Role, FIG4_PRESETS};
use seakeeping::synth::{generate_preset, BargeSeries};

/// Sample period of all records [s].
pub const DT_S: f64 = 0.1;

/// A record with its label.
pub struct Record {
    pub label: String,
    pub series: BargeSeries,
}

fn records(role: Role) -> Vec<Record> {
    let rao = RaoTable::embedded_default();
    FIG4_PRESETS
        .iter()
        .filter(|p| p.role == role)
        .map(|p| Record {
            label: format!(
                "Fig.4 #{} Hs {} m Tp {} s gamma {} seed {}",
                p.index, p.sea.hs_m, p.sea.tp_s, p.sea.gamma, p.seed
            ),
            series: generate_preset(p, &rao),
        })
        .collect()
}

/// The eight training records.
pub fn training() -> Vec<Record> {
    records(Role::Train)
}

/// The test record (Hs 3 m, Tp 12 s).
pub fn test() -> Record {
    records(Role::Test)
        .into_iter()
        .next()
        .expect("Fig. 4 has one test sea state")
}
