//! `eval ceiling`: every predictor against the noise-aware ceiling, per input chain and sea.
//!
//! For each evaluation sea ([`crate::seas::evaluation_seas`]: the Fig. 4 test sea and two
//! states no training or fitting used, one off the Fig. 4 grid) and each chain (clean, raw
//! noisy, Eq. 21 noisy; evaluation noise seeds, disjoint from the training ones), the ceiling
//! ([`crate::ceiling::Ceiling`], 30 s window, true covariances of that sea and chain) and every
//! predictor of [`PREDICTORS`] are scored on the same instants (every `stride`-th sample after
//! 30 s), nRMSE against the clean motion, at 0.5, 1, …, 5 s. Each figure is reported as a
//! ratio to the ceiling's measured nRMSE on the same instants.
//!
//! Adding a predictor is one entry in [`PREDICTORS`]: a name and a function that builds it
//! for a chain and a sea (`Ok(None)` where it has no model for that chain: it is then listed as
//! refused, as its FMU would refuse at initialization).

use crate::bank::set_file;
use crate::ceiling::{Ceiling, CEILING_WINDOW};
use crate::eval::{
    evaluate, steps_of, ArTraj, Inputs, PersistenceTraj, StreamTraj, TrajectoryPredictor,
    WienerTraj, WindowedLstmTraj,
};
use crate::seas::{Chain, SeaSpec};
use anyhow::Result;
use predictor_common::weights::TrainedNet as _;
use predictor_lstm::LstmNet;
use predictor_lstm_stream::{LstmStream, StreamNet};
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

/// Horizons of the ceiling table [s].
pub const CEILING_HORIZONS_S: [f64; 10] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0];

/// What a predictor builder sees.
pub struct Ctx<'a> {
    pub root: &'a Path,
    pub chain: Chain,
    pub sea: &'a SeaSpec,
}

/// Builds a predictor for a chain and sea; `Ok(None)`: no model for this chain.
pub type Build = fn(&Ctx) -> Result<Option<Box<dyn TrajectoryPredictor>>>;

/// The predictors of the table, in order. One line per predictor.
pub const PREDICTORS: &[(&str, Build)] = &[
    ("persistence", |_| Ok(Some(Box::new(PersistenceTraj)))),
    ("ar", |c| Ok(Some(Box::new(ArTraj::shipped(c.root)?)))),
    ("wiener_clean_spectrum", wiener_clean),
    ("lstm", lstm_windowed),
    ("lstm_stream", lstm_stream),
    // The AR FMU through the contract (it refuses noisy chains: listed as refused there).
    ("predictor_ar", |c| {
        contract::<predictor_ar::Ar>(c, "fmus/predictor_ar", ())
    }),
];

/// Any contract predictor `P` (its FMU code: `load` from its `resources/`, `configure` with the
/// chain, `on_sample` and `predict` every sample), one instance per horizon. For a
/// [`PREDICTORS`] entry: `("name", |c| contract::<my_crate::MyPredictor>(c, "fmus/my_crate", ()))`
/// (`extra`: the values of the predictor's own parameters, `()` for none); a refusal at
/// `configure` (no model for the chain) gives `Ok(None)`.
pub fn contract<P: predictor_common::Predictor>(
    c: &Ctx,
    crate_dir: &str,
    extra: P::Extra,
) -> Result<Option<Box<dyn TrajectoryPredictor>>> {
    let res = c.root.join(crate_dir).join("resources");
    let ctx = fmi2_export::InstantiateContext {
        instance_name: "eval",
        resource_dir: res.exists().then_some(res.as_path()),
    };
    let mut per_k = vec![];
    for h in CEILING_HORIZONS_S
        .iter()
        .chain(crate::eval::ROLLING_HORIZONS_S.iter())
    {
        let k = steps_of(*h);
        if per_k.iter().any(|(kk, _)| *kk == k) {
            continue;
        }
        let mut p = P::load(&ctx).map_err(|e| anyhow::anyhow!("{}: {e:?}", P::MODEL_IDENTIFIER))?;
        let cfg = predictor_common::Config {
            horizon_s: k as f64 * crate::data::DT_S,
            sample_period_s: crate::data::DT_S,
            chain: c.chain.input_chain(),
            extra: extra.clone(),
        };
        if p.configure(&cfg).is_err() {
            return Ok(None);
        }
        per_k.push((k, p));
    }
    Ok(Some(Box::new(ContractTraj {
        name: P::MODEL_IDENTIFIER.into(),
        per_k,
    })))
}

struct ContractTraj<P> {
    name: String,
    per_k: Vec<(usize, P)>,
}

impl<P: predictor_common::Predictor> TrajectoryPredictor for ContractTraj<P> {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        let last = *x.last()?;
        for (_, p) in self.per_k.iter_mut() {
            p.on_sample(last);
        }
        if !want {
            return None;
        }
        ks.iter()
            .map(|k| {
                let (_, p) = self.per_k.iter_mut().find(|(kk, _)| kk == k)?;
                let n = p.history_len().min(x.len());
                p.predict(&x[x.len() - n..], *k as f64 * crate::data::DT_S)
                    .ok()
            })
            .collect()
    }
}

/// The clean-input Wiener weights of the true sea spectrum (what `predictor_wiener` computes
/// from Hs/Tp, whatever the chain).
fn wiener_clean(c: &Ctx) -> Result<Option<Box<dyn TrajectoryPredictor>>> {
    let mut ks: Vec<usize> = CEILING_HORIZONS_S.iter().map(|h| steps_of(*h)).collect();
    ks.extend(crate::eval::ROLLING_HORIZONS_S.iter().map(|h| steps_of(*h)));
    Ok(Some(Box::new(WienerTraj::new(
        &c.sea.sea,
        CEILING_WINDOW,
        &ks,
    )?)))
}

/// The windowed LSTM set shipped for the chain (`predictor_lstm`'s selection).
fn lstm_windowed(c: &Ctx) -> Result<Option<Box<dyn TrajectoryPredictor>>> {
    let p = c
        .root
        .join("fmus/predictor_lstm/resources")
        .join(set_file("lstm", c.chain));
    if !p.exists() {
        return Ok(None);
    }
    let net = LstmNet::from_file(&p).map_err(anyhow::Error::msg)?;
    Ok(Some(Box::new(WindowedLstmTraj {
        label: "lstm".into(),
        net,
    })))
}

/// The streaming LSTM set shipped for the chain.
fn lstm_stream(c: &Ctx) -> Result<Option<Box<dyn TrajectoryPredictor>>> {
    let p = c
        .root
        .join("fmus/predictor_lstm_stream/resources")
        .join(set_file("lstm_stream", c.chain));
    if !p.exists() {
        return Ok(None);
    }
    let net = StreamNet::from_file(&p).map_err(anyhow::Error::msg)?;
    Ok(Some(Box::new(StreamTraj {
        label: "lstm_stream".into(),
        p: LstmStream::new(Arc::new(net)),
    })))
}

/// One row: a predictor on one sea and chain.
#[derive(Debug, Clone, PartialEq)]
pub struct CeilingRow {
    pub sea: String,
    pub chain: Chain,
    pub predictor: String,
    /// nRMSE [heave, pitch] at [`CEILING_HORIZONS_S`]; `None`: refused (no model for the chain).
    pub nrmse: Option<Vec<[f64; 2]>>,
    /// The ceiling's measured nRMSE on the same instants.
    pub ceiling: Vec<[f64; 2]>,
    /// The ceiling's theoretical nRMSE (error std / signal std).
    pub ceiling_theory: Vec<[f64; 2]>,
    pub count: usize,
}

impl CeilingRow {
    /// nRMSE / ceiling at horizon index j.
    pub fn ratio(&self, j: usize) -> Option<[f64; 2]> {
        let e = self.nrmse.as_ref()?;
        Some([e[j][0] / self.ceiling[j][0], e[j][1] / self.ceiling[j][1]])
    }
}

/// Score every predictor on every sea and chain.
pub fn ceiling_table(
    root: &Path,
    seas: &[SeaSpec],
    chains: &[Chain],
    stride: usize,
    log: &mut dyn FnMut(&str),
) -> Result<Vec<CeilingRow>> {
    let mut rows = vec![];
    let mut ks: Vec<usize> = CEILING_HORIZONS_S.iter().map(|h| steps_of(*h)).collect();
    for h in crate::eval::ROLLING_HORIZONS_S {
        let k = steps_of(h);
        if !ks.contains(&k) {
            ks.push(k);
        }
    }
    for sea in seas {
        for &chain in chains {
            let t0 = std::time::Instant::now();
            let ceiling = Ceiling::new(sea, chain, CEILING_WINDOW, &ks)?;
            let (input, truth) = sea.series(chain);
            let ctx = Ctx { root, chain, sea };
            let mut preds: Vec<Box<dyn TrajectoryPredictor>> = vec![Box::new(ceiling.clone())];
            let mut refused = vec![];
            for (name, build) in PREDICTORS {
                match build(&ctx)? {
                    Some(mut p) => {
                        if p.name() != *name {
                            p = Box::new(Renamed(name.to_string(), p));
                        }
                        preds.push(p);
                    }
                    None => refused.push(name.to_string()),
                }
            }
            let inputs = if chain == Chain::Clean {
                Inputs::Clean
            } else {
                Inputs::NoisyFiltered
            };
            let (tab, _) = evaluate(
                &mut preds,
                &input,
                &truth,
                inputs,
                &CEILING_HORIZONS_S,
                stride,
            );
            let ceil = tab.rows[0].nrmse.clone();
            let theory: Vec<[f64; 2]> = CEILING_HORIZONS_S
                .iter()
                .map(|h| {
                    let j = ceiling
                        .ks
                        .iter()
                        .position(|k| *k == steps_of(*h))
                        .unwrap_or(0);
                    [
                        ceiling.error_std[j][0] / ceiling.signal_std[0],
                        ceiling.error_std[j][1] / ceiling.signal_std[1],
                    ]
                })
                .collect();
            for r in &tab.rows {
                rows.push(CeilingRow {
                    sea: sea.label.clone(),
                    chain,
                    predictor: r.name.clone(),
                    nrmse: Some(r.nrmse.clone()),
                    ceiling: ceil.clone(),
                    ceiling_theory: theory.clone(),
                    count: r.count,
                });
            }
            for name in refused {
                rows.push(CeilingRow {
                    sea: sea.label.clone(),
                    chain,
                    predictor: name,
                    nrmse: None,
                    ceiling: ceil.clone(),
                    ceiling_theory: theory.clone(),
                    count: 0,
                });
            }
            let j3 = CEILING_HORIZONS_S
                .iter()
                .position(|h| *h == 3.0)
                .unwrap_or(0);
            log(&format!(
                "{} / {}: ceiling nRMSE@3s {:.4} / {:.4} (theory {:.4} / {:.4}), {:.0} s",
                sea.label,
                chain.tag(),
                ceil[j3][0],
                ceil[j3][1],
                theory[j3][0],
                theory[j3][1],
                t0.elapsed().as_secs_f64()
            ));
        }
    }
    Ok(rows)
}

struct Renamed(String, Box<dyn TrajectoryPredictor>);
impl TrajectoryPredictor for Renamed {
    fn name(&self) -> String {
        self.0.clone()
    }
    fn feed(&mut self, x: &[[f64; 2]], want: bool, ks: &[usize]) -> Option<Vec<[f64; 2]>> {
        self.1.feed(x, want, ks)
    }
}

/// CSV: `sea,chain,predictor,horizon_s,heave_nrmse,pitch_nrmse,heave_vs_ceiling,pitch_vs_ceiling,ceiling_heave,ceiling_pitch,ceiling_theory_heave,ceiling_theory_pitch,count`
/// (empty figures for a refused predictor).
pub fn ceiling_csv(rows: &[CeilingRow]) -> String {
    let mut s = String::from("sea,chain,predictor,horizon_s,heave_nrmse,pitch_nrmse,heave_vs_ceiling,pitch_vs_ceiling,ceiling_heave,ceiling_pitch,ceiling_theory_heave,ceiling_theory_pitch,count\n");
    for r in rows {
        for (j, h) in CEILING_HORIZONS_S.iter().enumerate() {
            let (e, q) = match (&r.nrmse, r.ratio(j)) {
                (Some(e), Some(q)) => (
                    format!("{:.6},{:.6}", e[j][0], e[j][1]),
                    format!("{:.4},{:.4}", q[0], q[1]),
                ),
                _ => (",".into(), ",".into()),
            };
            let _ = writeln!(
                s,
                "\"{}\",{},{},{h},{e},{q},{:.6},{:.6},{:.6},{:.6},{}",
                r.sea,
                r.chain.tag(),
                r.predictor,
                r.ceiling[j][0],
                r.ceiling[j][1],
                r.ceiling_theory[j][0],
                r.ceiling_theory[j][1],
                r.count
            );
        }
    }
    s
}

/// Plain-text table: per sea and chain, ratio heave / pitch at 0.5, 1, 2, 3, 4, 5 s.
pub fn ceiling_text(rows: &[CeilingRow]) -> String {
    let show = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
    let js: Vec<usize> = show
        .iter()
        .filter_map(|h| CEILING_HORIZONS_S.iter().position(|x| x == h))
        .collect();
    let mut s = String::new();
    let mut last = (String::new(), None);
    for r in rows {
        if (r.sea.clone(), Some(r.chain)) != last {
            last = (r.sea.clone(), Some(r.chain));
            let _ = writeln!(
                s,
                "\n{} / {}: ratio to the ceiling, heave / pitch",
                r.sea,
                r.chain.tag()
            );
            let _ = write!(s, "{:22}", "predictor");
            for h in show {
                let _ = write!(s, " {:>13}", format!("{h} s"));
            }
            s.push('\n');
        }
        let _ = write!(s, "{:22}", r.predictor);
        for &j in &js {
            match r.ratio(j) {
                Some(q) => {
                    let _ = write!(s, " {:>13}", format!("{:.2}/{:.2}", q[0], q[1]));
                }
                None => {
                    let _ = write!(s, " {:>13}", "refused");
                }
            }
        }
        if r.predictor == "ceiling" {
            let j3 = CEILING_HORIZONS_S
                .iter()
                .position(|h| *h == 3.0)
                .unwrap_or(0);
            let _ = write!(
                s,
                "   (nRMSE@3s {:.4}/{:.4})",
                r.ceiling[j3][0], r.ceiling[j3][1]
            );
        }
        s.push('\n');
    }
    s
}
