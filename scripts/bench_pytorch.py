#!/usr/bin/env python3
"""PyTorch CPU reference for `unirlhf bench` (issue #3's speed targets).

The same workload and models as `server/src/reward/bench.rs`: 1600 training pairs of 200
steps, obs 17, act 6; an MLP ensemble of 3 (23 -> 256 x3 LeakyReLU -> 1 tanh, Adam 3e-4,
batch 64 pairs, Bradley-Terry), a Preference Transformer (interleaved obs/act tokens with
timestep embeddings, one pre-LN causal GPT block of width 256 / 4 heads / FF 1024, dropout 0.1,
preference attention; AdamW 1e-4, batch 64), and relabelling 1M transitions with the MLP
ensemble. Written to be fast in PyTorch (one fused SDPA call, large relabel batches), so the
comparison is fair to it. Not run by CI (needs `pip install torch`); see NOTES.md.

    python3 scripts/bench_pytorch.py [--threads 2] [--skip-transformer]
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


def bt_loss(s0, s1, y):
    logp = torch.log_softmax(torch.stack([s0, s1], dim=1), dim=1)
    return -(y * logp).sum(1).mean()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--skip-transformer", action="store_true")
    args = ap.parse_args()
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

    report = {"threads": args.threads, "train_pairs": PAIRS, "torch": torch.__version__}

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

    print(json.dumps(report))


if __name__ == "__main__":
    main()
