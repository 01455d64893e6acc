//! Fig. 9: nRMSE against input length for AR (refitted), Wiener (window = length) and the
//! windowed LSTM (short retrainings).

use super::score::evaluate;
use super::{
    steps_of, test_sea, test_series, ArTraj, Inputs, TrajectoryPredictor, WienerTraj,
    WindowedLstmTraj, HORIZONS_S, INPUT_LENGTHS_S,
};
use crate::data;
use anyhow::Result;

/// One row of the input-length sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct LengthRow {
    pub predictor: String,
    pub input_length_s: f64,
    /// `[heave, pitch]` at [`HORIZONS_S`].
    pub nrmse: Vec<[f64; 2]>,
    /// How the point was obtained (e.g. training epochs).
    pub note: String,
}

/// Fig. 9: nRMSE vs input length.
#[derive(Debug, Clone, PartialEq)]
pub struct LengthSweep {
    pub rows: Vec<LengthRow>,
}

/// Fig. 9 sweep on the clean test inputs. AR: order = length/dt refitted; Wiener: window =
/// length; windowed LSTM: `crate::lstm::train` with its default configuration except
/// `window` = length/dt, `epochs` = `lstm_epochs` and `stride` = `lstm_stride` (window ends
/// per record and epoch; 0 epochs skips the LSTM: the retraining is the expensive part, and
/// such short trainings rank the lengths, they do not reach the shipped network's accuracy).
pub fn length_sweep(
    lstm_epochs: usize,
    lstm_stride: usize,
    stride: usize,
    log: &mut dyn FnMut(&str),
) -> Result<LengthSweep> {
    let (input, truth) = test_series(Inputs::Clean);
    let mut rows = vec![];
    let train_series = if lstm_epochs > 0 {
        crate::lstm::series(&data::training(), false)
    } else {
        vec![]
    };
    for &len_s in &INPUT_LENGTHS_S {
        let n = steps_of(len_s);
        let mut preds = linear_predictors(n)?;
        if lstm_epochs > 0 {
            preds.push(retrained_lstm(
                n,
                lstm_epochs,
                lstm_stride,
                &train_series,
                log,
            )?);
        }
        let notes: Vec<String> = preds.iter().map(|p| p.1.clone()).collect();
        let mut boxes: Vec<Box<dyn TrajectoryPredictor>> = preds.into_iter().map(|p| p.0).collect();
        let (tab, _) = evaluate(
            &mut boxes,
            &input,
            &truth,
            Inputs::Clean,
            &HORIZONS_S,
            stride,
        );
        for (r, note) in tab.rows.into_iter().zip(notes) {
            let name = if r.name.starts_with("ar") {
                "ar".to_string()
            } else {
                r.name
            };
            log(&format!(
                "  {name} {len_s} s: nRMSE@3s {:.4} {:.4}",
                r.nrmse[3][0], r.nrmse[3][1]
            ));
            rows.push(LengthRow {
                predictor: name,
                input_length_s: len_s,
                nrmse: r.nrmse,
                note,
            });
        }
    }
    Ok(LengthSweep { rows })
}

/// A predictor of the sweep and how it was obtained.
type Noted = (Box<dyn TrajectoryPredictor>, String);

/// AR(n) refitted and Wiener with an n-sample window.
fn linear_predictors(n: usize) -> Result<Vec<Noted>> {
    let ks: Vec<usize> = HORIZONS_S.iter().map(|h| steps_of(*h)).collect();
    Ok(vec![
        (
            Box::new(ArTraj::fitted(n)?),
            format!("AR({n}) least squares on the 8 training records"),
        ),
        (
            Box::new(WienerTraj::new(&test_sea(), n, &ks)?),
            format!("Wiener window {n} samples, test spectrum"),
        ),
    ])
}

/// The windowed LSTM retrained with an n-sample window.
fn retrained_lstm(
    n: usize,
    epochs: usize,
    stride: usize,
    train_series: &[crate::lstm::Series],
    log: &mut dyn FnMut(&str),
) -> Result<Noted> {
    let cfg = crate::lstm::TrainConfig {
        window: n,
        epochs,
        stride,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let (cn, scale) = crate::lstm::train(&cfg, train_series, None, |_| {})?;
    let net = cn.to_net(&cfg, scale, format!("eval Fig. 9 sweep: {}", cfg.command()))?;
    let secs = t0.elapsed().as_secs_f64();
    log(&format!(
        "  lstm window {n}: trained {epochs} epochs in {secs:.0} s"
    ));
    Ok((
        Box::new(WindowedLstmTraj {
            label: "lstm".into(),
            net,
        }),
        format!("windowed LSTM retrained: {} ({secs:.0} s)", cfg.command()),
    ))
}
