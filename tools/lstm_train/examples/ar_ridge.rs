//! Ridge sweep of the AR(120) fit: nRMSE on the test sea (Hs 3 m, Tp 12 s) with clean and with
//! noisy + filtered inputs, against the clean truth. `cargo run -p lstm_train --release --example ar_ridge`.
use lstm_train::eval::{self, ArTraj, Inputs, TrajectoryPredictor};

fn main() -> anyhow::Result<()> {
    let horizons = [1.0, 3.0, 5.0];
    println!("ridge     inputs  nRMSE heave/pitch at 1 s | 3 s | 5 s");
    for rel in [1e-10, 1e-8, 1e-6, 1e-5, 1e-4, 1e-3] {
        let c = lstm_train::fit_ar::fit_with_ridge(lstm_train::fit_ar::DEFAULT_ORDER, rel)?;
        for inputs in [Inputs::Clean, Inputs::NoisyFiltered] {
            let (input, truth) = eval::test_series(inputs);
            let mut preds: Vec<Box<dyn TrajectoryPredictor>> = vec![Box::new(ArTraj {
                label: "ar".into(),
                heave: c.heave.clone(),
                pitch: c.pitch.clone(),
            })];
            let (t, _) = eval::evaluate(&mut preds, &input, &truth, inputs, &horizons, 5);
            let e = &t.rows[0].nrmse;
            println!(
                "{rel:8.0e}  {:6}  {:.3}/{:.3} | {:.3}/{:.3} | {:.3}/{:.3}",
                inputs.tag(),
                e[0][0],
                e[0][1],
                e[1][0],
                e[1][1],
                e[2][0],
                e[2][1]
            );
        }
    }
    Ok(())
}
