#!/usr/bin/env python3
"""PyTorch CPU reference for `unirlhf bench` (issue #3's speed targets).

The same workload and models as `server/src/reward/bench.rs`: 1600 training pairs of 200
steps, obs 17, act 6; an MLP ensemble of 3 (23 -> 256 x3 LeakyReLU -> 1 tanh, Adam 3e-4,
batch 64 pairs, Bradley-Terry), a Preference Transformer (interleaved obs/act tokens with
timestep embeddings, one pre-LN causal GPT block of width 256 / 4 heads / FF 1024, dropout 0.1,
preference attention; AdamW 1e-4, batch 64), and relabelling 1M transitions with the MLP
ensemble. Written to be fast in PyTorch (one fused SDPA call, large relabel batches), so the
comparison is fair to it. Not run by CI (needs `pip install torch`); see NOTES.md.

    python3 scripts/bench_pytorch.py [--threads 2] [--skip-transformer] [--cnn-pairs 1600]
        [--seg-len 200 --obs-dim 17 --act-dim 6] [--transformer-relabel-steps 100000]

`--seg-len/--obs-dim/--act-dim` change the MLP and transformer workload's shape as
`unirlhf bench` does (#19: MiniGrid 50 / 151 / 7, hopper 200 / 11 / 3).

`--transformer-relabel-steps N` times relabelling N steps with the trained transformer by
Clean-Offline-RLHF's rule (consecutive H-step chunks; `unirlhf bench` keeps the per-window
definition: each step scored with its own H-1 steps of context).

`--cnn-pairs N` adds #19's image workload (`unirlhf bench --cnn-pairs N`): 20k steps of
84x84x1 uint8 frames, pairs of 40-step segments, the Nature-DQN CNN reward model (32 k8 s4,
64 k4 s2, 64 k3 s1, then 3 x 256 LeakyReLU, linear output), ensemble of 3, Adam 1e-4,
batch 64 pairs; frames stay uint8 until a batch needs them.
"""

import argparse
import json
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

OBS, ACT, SEG, PAIRS, BATCH = 17, 6, 200, 1600, 64
DATASET = 1_000_000


class Mlp(nn.Module):
    def __init__(self):
        super().__init__()
        d = OBS + ACT
        self.net = nn.Sequential(
            nn.Linear(d, 256), nn.LeakyReLU(0.01),
            nn.Linear(256, 256), nn.LeakyReLU(0.01),
            nn.Linear(256, 256), nn.LeakyReLU(0.01),
            nn.Linear(256, 1), nn.Tanh())

    def forward(self, x):
        return self.net(x).squeeze(-1)


class Block(nn.Module):
    def __init__(self, d=256, heads=4, ff=1024, p=0.1):
        super().__init__()
        self.heads, self.p = heads, p
        self.ln1, self.ln2 = nn.LayerNorm(d), nn.LayerNorm(d)
        self.qkv, self.proj = nn.Linear(d, 3 * d), nn.Linear(d, d)
        self.fc, self.fc2 = nn.Linear(d, ff), nn.Linear(ff, d)
        self.drop = nn.Dropout(p)

    def forward(self, x):
        b, t, d = x.shape
        q, k, v = self.qkv(self.ln1(x)).split(d, dim=2)
        q, k, v = (z.view(b, t, self.heads, d // self.heads).transpose(1, 2) for z in (q, k, v))
        y = F.scaled_dot_product_attention(q, k, v, is_causal=True,
                                           dropout_p=self.p if self.training else 0.0)
        x = x + self.drop(self.proj(y.transpose(1, 2).reshape(b, t, d)))
        return x + self.drop(self.fc2(F.gelu(self.fc(self.ln2(x)))))


class PreferenceTransformer(nn.Module):
    def __init__(self, d=256):
        super().__init__()
        self.obs, self.act = nn.Linear(OBS, d), nn.Linear(ACT, d)
        self.pos = nn.Embedding(1001, d)
        self.ln = nn.LayerNorm(d)
        self.block = Block(d)
        self.ln_f = nn.LayerNorm(d)
        self.pref = nn.Linear(d, 2 * d + 1)
        self.d = d

    def forward(self, obs, act, ts):
        b, l, _ = obs.shape
        p = self.pos(ts)
        tok = torch.stack([self.obs(obs) + p, self.act(act) + p], dim=2).reshape(b, 2 * l, self.d)
        x = self.ln_f(self.block(self.ln(tok)))[:, 1::2]  # action-token outputs
        q, k, r = self.pref(x).split([self.d, self.d, 1], dim=2)
        a = torch.softmax(q @ k.transpose(1, 2) / self.d ** 0.5, dim=2)  # [b, l, l]
        w = a.mean(dim=1)  # importance weight of step t'
        return (w * r.squeeze(-1)).sum(dim=1)

    def step_rewards(self, obs, act, ts):
        """Per-step rewards w_t * r_t of whole chunks (the relabel output)."""
        b, l, _ = obs.shape
        p = self.pos(ts)
        tok = torch.stack([self.obs(obs) + p, self.act(act) + p], dim=2).reshape(b, 2 * l, self.d)
        x = self.ln_f(self.block(self.ln(tok)))[:, 1::2]
        q, k, r = self.pref(x).split([self.d, self.d, 1], dim=2)
        a = torch.softmax(q @ k.transpose(1, 2) / self.d ** 0.5, dim=2)
        return a.mean(dim=1) * r.squeeze(-1)


class Cnn(nn.Module):
    def __init__(self, side=84):
        super().__init__()
        self.convs = nn.Sequential(
            nn.Conv2d(1, 32, 8, 4), nn.LeakyReLU(0.01),
            nn.Conv2d(32, 64, 4, 2), nn.LeakyReLU(0.01),
            nn.Conv2d(64, 64, 3, 1), nn.LeakyReLU(0.01))
        with torch.no_grad():
            flat = self.convs(torch.zeros(1, 1, side, side)).numel()
        self.head = nn.Sequential(
            nn.Linear(flat, 256), nn.LeakyReLU(0.01),
            nn.Linear(256, 256), nn.LeakyReLU(0.01),
            nn.Linear(256, 256), nn.LeakyReLU(0.01),
            nn.Linear(256, 1))

    def forward(self, x):
        return self.head(self.convs(x).flatten(1)).squeeze(-1)


def cnn_epoch(pairs, seg=40, steps=20_000, side=84):
    frames = torch.randint(0, 256, (steps, 1, side, side), dtype=torch.uint8)
    starts = torch.randint(0, steps - seg, (pairs, 2))
    labels = torch.tensor([[1.0, 0.0], [0.0, 1.0]])[torch.arange(pairs) % 2]
    offs = torch.arange(seg)
    members = [Cnn(side) for _ in range(3)]
    opts = [torch.optim.Adam(m.parameters(), lr=1e-4) for m in members]
    t0 = time.perf_counter()
    for m, opt in zip(members, opts):
        for idx in torch.randperm(pairs).split(BATCH):
            n = len(idx)
            i = torch.cat([starts[idx, 0, None] + offs, starts[idx, 1, None] + offs])
            x = frames[i.reshape(-1)].float() / 255.0
            r = m(x).reshape(2, n, seg).sum(2)
            loss = bt_loss(r[0], r[1], labels[idx])
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
    return time.perf_counter() - t0


def bt_loss(s0, s1, y):
    logp = torch.log_softmax(torch.stack([s0, s1], dim=1), dim=1)
    return -(y * logp).sum(1).mean()


def main():
    global OBS, ACT, SEG, PAIRS
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--skip-transformer", action="store_true")
    ap.add_argument("--cnn-pairs", type=int, default=0)
    ap.add_argument("--transformer-relabel-steps", type=int, default=0)
    ap.add_argument("--seg-len", type=int, default=SEG)
    ap.add_argument("--obs-dim", type=int, default=OBS)
    ap.add_argument("--act-dim", type=int, default=ACT)
    ap.add_argument("--pairs", type=int, default=PAIRS,
                    help="training pairs (fewer to time relabeling alone)")
    args = ap.parse_args()
    OBS, ACT, SEG, PAIRS = args.obs_dim, args.act_dim, args.seg_len, args.pairs
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    obs = torch.rand(DATASET, OBS) * 2 - 1
    act = torch.rand(DATASET, ACT) * 2 - 1
    ts = torch.arange(DATASET) % 1000
    starts = torch.randint(0, DATASET - SEG, (PAIRS, 2))
    labels = torch.tensor([[1.0, 0.0], [0.0, 1.0], [0.5, 0.5]])[torch.randint(0, 3, (PAIRS,))]
    offs = torch.arange(SEG)

    def segs(idx):  # [n] starts -> index [n, SEG]
        return idx[:, None] + offs[None, :]

    report = {"threads": args.threads, "train_pairs": PAIRS, "torch": torch.__version__,
              "seg_len": SEG, "obs_dim": OBS, "act_dim": ACT}

    members = [Mlp() for _ in range(3)]
    opts = [torch.optim.Adam(m.parameters(), lr=3e-4) for m in members]
    t0 = time.perf_counter()
    for m, opt in zip(members, opts):
        for idx in torch.randperm(PAIRS).split(BATCH):
            i0, i1 = segs(starts[idx, 0]), segs(starts[idx, 1])
            x0 = torch.cat([obs[i0], act[i0]], dim=2)
            x1 = torch.cat([obs[i1], act[i1]], dim=2)
            loss = bt_loss(m(x0).sum(1), m(x1).sum(1), labels[idx])
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
    report["mlp_epoch_s"] = time.perf_counter() - t0

    with torch.inference_mode():
        best = 0.0
        for batch in (4096, 65536):
            t0 = time.perf_counter()
            out = torch.empty(DATASET)
            for lo in range(0, DATASET, batch):
                x = torch.cat([obs[lo:lo + batch], act[lo:lo + batch]], dim=1)
                out[lo:lo + batch] = sum(m(x) for m in members) / len(members)
            best = max(best, DATASET / (time.perf_counter() - t0))
        report["mlp_relabel_tps"] = best

    if not args.skip_transformer:
        pt = PreferenceTransformer()
        opt = torch.optim.AdamW(pt.parameters(), lr=1e-4, weight_decay=1e-4)
        pt.train()
        t0 = time.perf_counter()
        for idx in torch.randperm(PAIRS).split(BATCH):
            i0, i1 = segs(starts[idx, 0]), segs(starts[idx, 1])
            s0 = pt(obs[i0], act[i0], ts[i0])
            s1 = pt(obs[i1], act[i1], ts[i1])
            loss = bt_loss(s0, s1, labels[idx])
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        report["transformer_epoch_s"] = time.perf_counter() - t0
        if args.transformer_relabel_steps > 0:
            # Clean-Offline-RLHF's rule (`reward_from_preference`): consecutive chunks of H
            # steps, one forward each, here 64 chunks per call (the fastest batch measured).
            n = args.transformer_relabel_steps // SEG * SEG
            pt.eval()
            with torch.inference_mode():
                t0 = time.perf_counter()
                out = torch.empty(n)
                for lo in range(0, n, 64 * SEG):
                    hi = min(n, lo + 64 * SEG)
                    c = (hi - lo) // SEG
                    o = obs[lo:hi].reshape(c, SEG, OBS)
                    a = act[lo:hi].reshape(c, SEG, ACT)
                    t = ts[lo:hi].reshape(c, SEG)
                    out[lo:hi] = pt.step_rewards(o, a, t).reshape(-1)
                report["transformer_relabel_steps"] = n
                report["transformer_relabel_tps"] = n / (time.perf_counter() - t0)

    if args.cnn_pairs > 0:
        report["cnn_pairs"] = args.cnn_pairs
        report["cnn_epoch_s"] = cnn_epoch(args.cnn_pairs)

    print(json.dumps(report))


if __name__ == "__main__":
    main()
