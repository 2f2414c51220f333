#!/usr/bin/env python3
"""A training RL agent that asks humans while it runs, through unirlhf's online-run API.

Python standard library only. The "agent" is a toy: a point mass in the plane that a linear
policy steers toward the origin, its gain improving every iteration (standing in for a real
learner). Each iteration it pushes segments of its newest rollouts into the run's feedback
buffer, reads the labels annotators (or `unirlhf simulate-annotators`) have given so far, and,
once the server has retrained a reward model, asks it for the rewards of its replay buffer.
With --frames every step also carries a small rendered image, which annotators watch instead of
the plot (the reward model still learns from the observations).

    python3 examples/online_client.py --url http://127.0.0.1:3000 --token "$UNIRLHF_TOKEN"

Prints one JSON object per line: first {"project_id": ...} (so a script can point annotators at
the run), then one per iteration, and last a summary with `"done": true`. Exits 1 when no model
was trained within --timeout seconds.
"""

import argparse
import base64
import json
import math
import random
import sys
import time
import urllib.error
import urllib.request


class Api:
    def __init__(self, url, token):
        self.base = url.rstrip("/") + "/api/v1"
        self.token = token

    def call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method)
        req.add_header("Authorization", "Bearer " + self.token)
        if data is not None:
            req.add_header("Content-Type", "application/json")
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.loads(r.read() or b"null")
        except urllib.error.HTTPError as e:
            detail = e.read().decode(errors="replace")
            raise SystemExit(f"{method} {path}: HTTP {e.code}: {detail}")


class PointMass:
    """Observation [x, y, vx, vy]; action [ax, ay] in [-1, 1]; reward -distance to the origin."""

    def __init__(self, rng):
        self.rng = rng
        self.reset()

    def reset(self):
        self.x, self.y = self.rng.uniform(-1, 1), self.rng.uniform(-1, 1)
        self.vx = self.vy = 0.0

    def obs(self):
        return [self.x, self.y, self.vx, self.vy]

    def step(self, a):
        ax, ay = (max(-1.0, min(1.0, v)) for v in a)
        self.vx = 0.9 * self.vx + 0.05 * ax
        self.vy = 0.9 * self.vy + 0.05 * ay
        self.x += self.vx
        self.y += self.vy
        return -math.hypot(self.x, self.y)


FRAME = 24  # pixels per side of a rendered frame


def render(o):
    """An RGB frame of the arena: the target at the centre in green, the point in white."""
    img = bytearray(FRAME * FRAME * 3)
    for y in range(FRAME):
        for x in range(FRAME):
            img[3 * (y * FRAME + x) + 2] = 40  # dark blue floor
    def dot(px, py, rgb, r):
        for y in range(max(0, py - r), min(FRAME, py + r + 1)):
            for x in range(max(0, px - r), min(FRAME, px + r + 1)):
                img[3 * (y * FRAME + x):3 * (y * FRAME + x) + 3] = bytes(rgb)
    to_px = lambda v: int(round((v + 1.5) / 3.0 * (FRAME - 1)))
    dot(FRAME // 2, FRAME // 2, (40, 200, 60), 1)
    dot(to_px(o[0]), to_px(-o[1]), (255, 255, 255), 1)
    return bytes(img)


def rollout(env, gain, rng, steps, frames=None):
    """One segment of the current policy: observations, actions, environment rewards (and
    rendered frames appended to `frames` when given)."""
    env.reset()
    obs, acts, rews = [], [], []
    for _ in range(steps):
        o = env.obs()
        if frames is not None:
            frames.append(render(o))
        a = [-gain * o[0] - 0.5 * o[2] + rng.gauss(0, 0.6),
             -gain * o[1] - 0.5 * o[3] + rng.gauss(0, 0.6)]
        obs.append(o)
        acts.append(a)
        rews.append(env.step(a))
    return obs, acts, rews


def pearson(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    va = sum((x - ma) ** 2 for x in a)
    vb = sum((y - mb) ** 2 for y in b)
    return cov / math.sqrt(va * vb) if va > 0 and vb > 0 else None


def emit(obj):
    print(json.dumps(obj), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--url", required=True)
    ap.add_argument("--token", required=True, help="an admin API token (POST /api/v1/tokens)")
    ap.add_argument("--name", default="online-pointmass")
    ap.add_argument("--iterations", type=int, default=4)
    ap.add_argument("--segments-per-iteration", type=int, default=8)
    ap.add_argument("--segment-length", type=int, default=20)
    ap.add_argument("--retrain-every", type=int, default=10)
    ap.add_argument("--timeout", type=float, default=180)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--frames", action="store_true", help="push a rendered frame per step")
    args = ap.parse_args()

    api = Api(args.url, args.token)
    rng = random.Random(args.seed)
    env = PointMass(rng)
    spec = {
        "name": args.name,
        "obs_dim": 4,
        "act_dim": 2,
        "segment_length": args.segment_length,
        "render": {"kind": "point2d", "x": 0, "y": 1, "goal": None,
                   "bounds": [-1.5, -1.5, 1.5, 1.5]},
        "instructions": "Which point gets closer to the **centre** and stays there?",
        "online": {"retrain_every": args.retrain_every,
                   "training": {"ensemble_size": 3, "epochs": 40, "mlp": {"hidden": [64, 64]}}},
    }
    if args.frames:
        spec["frame_shape"] = [FRAME, FRAME, 3]
        del spec["render"]  # the frames are shown
    run = api.call("POST", "/online-runs", spec)
    pid = run["project_id"]
    emit({"project_id": pid})

    replay_obs, replay_act, replay_rew = [], [], []
    labels, last_label = [], 0
    started = time.monotonic()
    for it in range(args.iterations):
        gain = 0.2 + 0.4 * it  # the agent gets better as it trains
        segments = []
        for _ in range(args.segments_per_iteration):
            frames = [] if args.frames else None
            o, a, r = rollout(env, gain, rng, args.segment_length, frames)
            seg = {"observations": o, "actions": a, "rewards": r}
            if frames is not None:
                seg["frames"] = base64.b64encode(b"".join(frames)).decode()
            segments.append(seg)
            replay_obs += o
            replay_act += a
            replay_rew += r
        pushed = api.call("POST", f"/online-runs/{pid}/segments", {"segments": segments})
        # Keep "training" while annotators work: wait for this iteration's queries to be labelled.
        wanted = (it + 1) * args.segments_per_iteration // 2
        while len(labels) < wanted and time.monotonic() - started < args.timeout:
            new = api.call("GET", f"/online-runs/{pid}/labels?after={last_label}")
            labels += new
            if new:
                last_label = new[-1]["id"]
            else:
                time.sleep(0.3)
        state = api.call("GET", f"/online-runs/{pid}")
        emit({"iteration": it, "segments": pushed["num_segments"], "labels": len(labels),
              "latest_model": state["latest_model"], "training": state["training"]})

    # The retraining triggered by the last labels may still run: wait for a model.
    state = api.call("GET", f"/online-runs/{pid}")
    while (state["latest_model"] is None or state["training"]) \
            and time.monotonic() - started < args.timeout:
        time.sleep(0.5)
        state = api.call("GET", f"/online-runs/{pid}")
    model = state["latest_model"]
    summary = {"done": True, "project_id": pid, "labels": len(labels),
               "segments": state["num_segments"], "latest_model": model}
    if model is None:
        emit(summary)
        sys.exit(1)
    pred = api.call("POST", f"/reward-models/{model}/predict",
                    {"observations": replay_obs, "actions": replay_act})
    summary["predicted"] = len(pred["rewards"])
    summary["pearson"] = pearson(pred["rewards"], replay_rew)
    emit(summary)


if __name__ == "__main__":
    main()
