#!/usr/bin/env python3
"""PyTorch CPU anchor for the predictor benchmarks (`cargo run -p lstm_train --release -- bench`).

The same two networks as the Rust side, with random weights (timing only, no data needed):

* windowed LSTM (fmus/predictor_lstm): LSTM(2 -> H) over n = 250 steps, last h -> FC 512 ->
  ReLU -> FC 512 -> ReLU -> FC 100; training step at batch 64 (MSE, Adam), batch-1 inference;
* streaming LSTM (fmus/predictor_lstm_stream): LSTM(2 -> 64) carried state, head at every step
  64 -> FC 128 -> ReLU -> FC 100; training step = 32 streams x TBPTT 100 steps, loss at every
  step; inference = one LSTM step + head at batch 1.

Never used by the tests. Setup (PyPI):
    python3 -m venv .venv-torch && .venv-torch/bin/pip install torch
    nice -n 10 .venv-torch/bin/python scripts/bench_torch.py [--hidden 64] [--threads 2]
Prints a Markdown table (ms per training step with `--threads` threads, µs per prediction
with 1 thread).
"""
import argparse
import time

import torch
from torch import nn


class Windowed(nn.Module):
    def __init__(self, hidden, fc=512, m=50):
        super().__init__()
        self.lstm = nn.LSTM(2, hidden, batch_first=True)
        self.fc1, self.fc2, self.fc3 = nn.Linear(hidden, fc), nn.Linear(fc, fc), nn.Linear(fc, 2 * m)

    def forward(self, x):
        _, (h, _) = self.lstm(x)
        a = torch.relu(self.fc1(h[-1]))
        return self.fc3(torch.relu(self.fc2(a)))


class Streaming(nn.Module):
    def __init__(self, hidden=64, fc=128, m=50):
        super().__init__()
        self.lstm = nn.LSTM(2, hidden, batch_first=True)
        self.fc1, self.fc2 = nn.Linear(hidden, fc), nn.Linear(fc, 2 * m)

    def forward(self, x, state=None):
        y, state = self.lstm(x, state)
        return self.fc2(torch.relu(self.fc1(y))), state


def timed(f, reps, warm=2):
    for _ in range(warm):
        f()
    t0 = time.perf_counter()
    for _ in range(reps):
        f()
    return (time.perf_counter() - t0) / reps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hidden", type=int, default=64, help="windowed LSTM hidden size")
    ap.add_argument("--threads", type=int, default=2, help="threads for the training steps")
    ap.add_argument("--steps", type=int, default=5, help="training steps timed")
    a = ap.parse_args()
    torch.manual_seed(0)
    rows = []

    torch.set_num_threads(a.threads)
    w = Windowed(a.hidden)
    opt = torch.optim.Adam(w.parameters(), lr=1e-3)
    x, y = torch.randn(64, 250, 2), torch.randn(64, 100)

    def wstep():
        opt.zero_grad()
        loss = nn.functional.mse_loss(w(x), y)
        loss.backward()
        opt.step()

    rows.append((f"windowed LSTM H {a.hidden}: training step, batch 64, n 250 ({a.threads} threads)",
                 1e3 * timed(wstep, a.steps), "ms"))

    s = Streaming()
    sopt = torch.optim.Adam(s.parameters(), lr=1e-3)
    xs, ys = torch.randn(32, 100, 2), torch.randn(32, 100, 100)
    state = [None]

    def sstep():
        sopt.zero_grad()
        out, st = s(xs, state[0])
        loss = nn.functional.mse_loss(out, ys)
        loss.backward()
        sopt.step()
        state[0] = tuple(t.detach() for t in st)

    rows.append((f"streaming LSTM H 64 F 128: training step, 32 streams x TBPTT 100 ({a.threads} threads)",
                 1e3 * timed(sstep, a.steps), "ms"))

    torch.set_num_threads(1)
    with torch.inference_mode():
        x1 = torch.randn(1, 250, 2)
        rows.append((f"windowed LSTM H {a.hidden}: one prediction (250 steps + head), batch 1, 1 thread",
                     1e6 * timed(lambda: w(x1), 200), "µs"))
        x1s = torch.randn(1, 1, 2)
        st = [None]

        def one():
            _, st[0] = s(x1s, st[0])

        rows.append(("streaming LSTM H 64 F 128: one prediction (1 step + head), batch 1, 1 thread",
                     1e6 * timed(one, 2000), "µs"))

    print(f"PyTorch {torch.__version__} CPU\n")
    print("| what | time | unit |\n|---|---:|---|")
    for what, v, unit in rows:
        print(f"| {what} | {v:.1f} | {unit} |")


if __name__ == "__main__":
    main()
