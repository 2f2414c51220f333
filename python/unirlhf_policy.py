"""Load a unirlhf policy (a `unirlhf policy train --out DIR` folder) with NumPy alone.

    from unirlhf_policy import load
    policy = load("runs/iql-hopper")
    action = policy(observation)          # one observation, or a batch [N, obs_dim]

The folder holds `policy.json` (dimensions, observation mean/std, max_action) and
`policy.safetensors` (the actor's layers `actor.l{i}.weight` [out, in] and `.bias`). The action
is `max_action * tanh(mlp((obs - obs_mean) / obs_std))` with ReLU between layers, for every
algorithm (IQL's Gaussian actor by its mean). An attribute-conditioned policy (its
`policy.json` has a `condition` with `attributes` and a default `target`) reads
`concat(obs, target)` instead of `obs`: `policy(observation, target=[1.0, 0.5])`. A
keypoint-conditioned one (a `subgoal` entry) carries its keypoint predictor g as
`subgoal.l{i}.*` (leaky ReLU of the given slope between layers) and reads `concat(obs, g(obs))`.
A discrete-action policy (discrete CQL: `"discrete": n` in `policy.json`) stores its Q-network
as the actor, n outputs, and acts by the index of the largest: `policy(obs)` is `[a]` (an
array of one action number per row). On image observations (an `image` entry: channels,
height, width and its `convs`) the Q-network starts with convolutions `actor.conv{i}.weight`
[OC, C, K, K] / `.bias` (valid, ReLU after each) on the pixels' byte values divided by 255,
channels first: `policy(obs)` takes rows of C*H*W pixel values; `obs_mean` / `obs_std` are
empty.
Run as a script to print the actions of observations read from a JSON file:
`python3 unirlhf_policy.py DIR OBS.json [TARGET,...]`.
"""

import json
import os
import struct
import sys

import numpy as np

_DTYPES = {"F32": np.float32, "F64": np.float64, "F16": np.float16, "BF16": None}


def read_safetensors(path):
    """All tensors of a .safetensors file as NumPy arrays (no safetensors package needed)."""
    with open(path, "rb") as f:
        data = f.read()
    (header_len,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8 : 8 + header_len])
    body = data[8 + header_len :]
    out = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        dtype = _DTYPES.get(info["dtype"])
        if dtype is None:
            raise ValueError(f"{path}: tensor {name} has dtype {info['dtype']}, not a float")
        start, end = info["data_offsets"]
        out[name] = np.frombuffer(body[start:end], dtype=dtype).reshape(info["shape"])
    return out


class Policy:
    def __init__(self, folder):
        with open(os.path.join(folder, "policy.json")) as f:
            self.config = json.load(f)
        tensors = read_safetensors(os.path.join(folder, "policy.safetensors"))
        n = len(self.config["hidden"]) + 1
        self.layers = [
            (
                tensors[f"actor.l{i}.weight"].astype(np.float32),
                tensors[f"actor.l{i}.bias"].astype(np.float32),
            )
            for i in range(n)
        ]
        image = self.config.get("image")
        self.image = image
        self.convs = []
        if image is not None:
            self.convs = [
                (
                    tensors[f"actor.conv{i}.weight"].astype(np.float32),
                    tensors[f"actor.conv{i}.bias"].astype(np.float32),
                    int(layer["stride"]),
                )
                for i, layer in enumerate(image["convs"])
            ]
        self.mean = np.asarray(self.config["obs_mean"], np.float32)
        self.std = np.asarray(self.config["obs_std"], np.float32)
        self.max_action = np.float32(self.config["max_action"])
        self.discrete = self.config.get("discrete")
        subgoal = self.config.get("subgoal")
        self.subgoal = None
        if subgoal is not None:
            self.slope = np.float32(subgoal["slope"])
            self.subgoal = [
                (
                    tensors[f"subgoal.l{i}.weight"].astype(np.float32),
                    tensors[f"subgoal.l{i}.bias"].astype(np.float32),
                )
                for i in range(len(subgoal["hidden"]) + 1)
            ]
        condition = self.config.get("condition")
        self.target = None if condition is None else np.asarray(condition["target"], np.float32)

    def __call__(self, obs, target=None):
        x = np.asarray(obs, np.float32)
        single = x.ndim == 1
        x = np.atleast_2d(x)
        if self.subgoal is not None:
            g = x
            for i, (w, b) in enumerate(self.subgoal):
                g = g @ w.T + b
                if i + 1 < len(self.subgoal):
                    g = np.where(g > 0, g, self.slope * g)
            x = np.concatenate([x, g], axis=1)
        if self.target is not None:
            t = self.target if target is None else np.asarray(target, np.float32)
            if t.shape != self.target.shape:
                raise ValueError(f"target of {t.size} values for {self.target.size} attributes")
            x = np.concatenate([x, np.broadcast_to(t, (x.shape[0], t.size))], axis=1)
        elif target is not None:
            raise ValueError("this policy is not conditioned on attributes: it takes no target")
        if self.image is not None:
            c, h, w = self.image["channels"], self.image["height"], self.image["width"]
            x = x.reshape(x.shape[0], c, h, w) / np.float32(255.0)
            for weight, bias, stride in self.convs:
                x = np.maximum(_conv2d(x, weight, stride) + bias[None, :, None, None], 0.0)
            x = x.reshape(x.shape[0], -1)
        elif self.mean.size:
            x = (x - self.mean) / self.std
        for i, (w, b) in enumerate(self.layers):
            x = x @ w.T + b
            if i + 1 < len(self.layers):
                x = np.maximum(x, 0.0)
        if self.discrete is not None:
            a = np.argmax(x, axis=1).astype(np.float32)[:, None]
        else:
            a = self.max_action * np.tanh(x)
        return a[0] if single else a


def _conv2d(x, weight, stride):
    """Valid cross-correlation of [N, C, H, W] with [OC, C, K, K] at `stride` (PyTorch's
    `conv2d`), by gathering every K x K window once and one tensor contraction."""
    k = weight.shape[2]
    n, c, h, w = x.shape
    oh, ow = (h - k) // stride + 1, (w - k) // stride + 1
    sn, sc, sh, sw = x.strides
    windows = np.lib.stride_tricks.as_strided(
        x, (n, c, oh, ow, k, k), (sn, sc, sh * stride, sw * stride, sh, sw), writeable=False
    )
    return np.einsum("nchwij,ocij->nohw", windows, weight, optimize=True).astype(np.float32)


def load(folder):
    return Policy(folder)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit("usage: unirlhf_policy.py POLICY_DIR OBSERVATIONS.json [TARGET,...]")
    with open(sys.argv[2]) as f:
        obs = json.load(f)
    target = [float(v) for v in sys.argv[3].split(",")] if len(sys.argv) == 4 else None
    print(json.dumps(load(sys.argv[1])(obs, target).tolist()))
