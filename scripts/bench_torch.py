#!/usr/bin/env python3
"""PyTorch CPU anchor for the predictor benchmarks (`cargo run -p lstm_train --release -- bench`).

The same two networks as the Rust side, with random weights (timing only, no data needed):

* windowed LSTM (fmus/predictor_lstm): LSTM(2 -> H) over n = 250 steps, last h -> FC 512 ->
  ReLU -> FC 512 -> ReLU -> FC 100; training step at batch 64 (MSE, Adam), batch-1 inference;
* streaming LSTM (fmus/predictor_lstm_stream): LSTM(2 -> 64) carried state, head at every step
  64 -> FC 128 -> ReLU -> FC 100; training step = 32 streams x TBPTT 100 steps, loss at every
  step; inference = one LSTM step + head at batch 1.

Never used by the tests. Setup (PyPI), in a venv outside the repository:
    python3 -m venv ../venv-torch && ../venv-torch/bin/pip install torch
    nice -n 10 ../venv-torch/bin/python scripts/bench_torch.py [--hidden 64] [--threads 2]
Prints a Markdown table (ms per training step with `--threads` threads, µs per prediction
with 1 thread).

`--serve WEIGHTS` is the same-run mode driven by `cargo run -p predictor_lstm --release
--example forward_cost -- --python PATH`: the windowed network with the weights of a
`predictor_lstm/1` safetensors file, batch 1, 1 thread, `torch.inference_mode`, answering on
stdout one line per line read on stdin:
    (start)              -> `ready PyTorch <version>`, or `error <why>` (torch missing, bad file)
    `window v0 v1 ...`   -> `out y0 y1 ...`: the 2m outputs for the normalised window
                            (n samples, heave and pitch interleaved)
    `time R`             -> `us T`: µs per prediction, mean of R predictions on that window
"""
import argparse
import json
import struct
import sys
import time
import warnings

warnings.filterwarnings("ignore", message="Failed to initialize NumPy")  # numpy is not needed
try:
    import torch
    from torch import nn
except ImportError as e:  # the serve mode reports it to its caller
    torch, nn, TORCH_ERROR = None, None, e


class Windowed(nn.Module if nn else object):
    def __init__(self, hidden, fc=512, m=50):
        super().__init__()
        self.lstm = nn.LSTM(2, hidden, batch_first=True)
        self.fc1, self.fc2, self.fc3 = nn.Linear(hidden, fc), nn.Linear(fc, fc), nn.Linear(fc, 2 * m)

    def forward(self, x):
        _, (h, _) = self.lstm(x)
        a = torch.relu(self.fc1(h[-1]))
        return self.fc3(torch.relu(self.fc2(a)))


class Streaming(nn.Module if nn else object):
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


def read_safetensors(path):
    """Tensors (F16/F32, little-endian) and metadata of a safetensors file."""
    with open(path, "rb") as f:
        raw = f.read()
    (n,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8:8 + n])
    meta = header.pop("__metadata__", {})
    dtypes = {"F16": torch.float16, "F32": torch.float32}
    tensors = {}
    for name, t in header.items():
        a, b = t["data_offsets"]
        data = bytearray(raw[8 + n + a:8 + n + b])
        v = torch.frombuffer(data, dtype=dtypes[t["dtype"]]) if data else torch.zeros(0)
        tensors[name] = v.to(torch.float32).reshape(t["shape"])
    return tensors, meta


def serve(path):
    """The same-run mode (module docstring)."""
    if torch is None:
        print(f"error torch not importable: {TORCH_ERROR}", flush=True)
        return
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)
    try:
        tensors, meta = read_safetensors(path)
        tensors.pop("norm.scale", None)
        w = Windowed(int(meta["hidden"]), int(meta["fc"]), int(meta["horizon_steps"]))
        w.load_state_dict(tensors, strict=True)
    except (OSError, KeyError, ValueError, RuntimeError) as e:
        print(f"error {path}: {e}", flush=True)
        return
    w.eval()
    print(f"ready PyTorch {torch.__version__}", flush=True)
    x = torch.zeros(1, int(meta.get("window", 250)), 2)
    with torch.inference_mode():
        for line in sys.stdin:
            cmd, *args = line.split()
            if cmd == "window":
                x = torch.tensor([float(v) for v in args], dtype=torch.float32).reshape(1, -1, 2)
                print("out " + " ".join(repr(float(v)) for v in w(x)[0]), flush=True)
            elif cmd == "time":
                print(f"us {1e6 * timed(lambda: w(x), int(args[0]), warm=0):.3f}", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hidden", type=int, default=64, help="windowed LSTM hidden size")
    ap.add_argument("--threads", type=int, default=2, help="threads for the training steps")
    ap.add_argument("--steps", type=int, default=5, help="training steps timed")
    ap.add_argument("--serve", metavar="WEIGHTS", help="same-run mode (module docstring)")
    a = ap.parse_args()
    if a.serve:
        serve(a.serve)
        return
    if torch is None:
        sys.exit(f"bench_torch.py: torch not importable: {TORCH_ERROR}")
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
