#!/usr/bin/env python3
"""PyTorch CPU reference for `unirlhf policy bench`: offline-RL gradient steps per second.

The PyTorch side of `unirlhf policy bench` (issue #20's target: unirlhf at least 2x these
figures on the same 2 cores). It mirrors CORL's single-file implementations
(github.com/tinkoff-ai/CORL, algorithms/offline/td3_bc.py, iql.py and any_percent_bc.py)
with their D4RL-locomotion defaults, on synthetic data, and times their training steps:

- td3bc: actor obs -> 256 -> 256 -> act (ReLU, tanh * max_action, max_action = 1), twin
  critics (obs + act) -> 256 -> 256 -> 1, each with a target copy; Adam 3e-4 for the actor
  and both critics; discount 0.99, tau 0.005, policy_noise 0.2, noise_clip 0.5,
  policy_freq 2, alpha 2.5. One step = CORL's TD3_BC.train: a critic update, plus the actor
  update and the three soft target updates on every 2nd step.
- iql: GaussianPolicy (MLP obs -> 256 -> 256 -> act, tanh on the mean, state-independent
  log_std parameter, Normal, log_prob summed over action dims), TwinQ (obs + act) ->
  256 -> 256 -> 1 with a target copy, value net obs -> 256 -> 256 -> 1; Adam 3e-4 for all
  three; beta 3.0, iql_tau (expectile) 0.7, discount 0.99, tau 0.005, exp_adv clipped at
  100, actor lr on CosineAnnealingLR over the run's total steps (warmup + steps). One step =
  CORL's ImplicitQLearning.train: value update, Q update, soft target update, policy update.
- bc: the td3bc actor, MSE to the dataset actions, Adam 3e-4.

Data: N = 100000 synthetic transitions (numpy, seeded): observations and next observations
standard normal, actions uniform in [-1, 1], rewards standard normal, exactly 1% dones. They
are loaded once into float32 tensors, and every step samples a minibatch uniformly with
replacement as CORL's ReplayBuffer.sample does (np.random.randint indices into the
in-memory tensors); sampling is inside the timed loop, as it is in CORL's training loop.
Like CORL, each step also reads its losses back with .item() (CORL's log_dict).

For each algorithm: build it (torch and numpy re-seeded), run --warmup steps untimed, then
time --steps steps with time.perf_counter(). Prints one line per algorithm
("td3bc: 1234.5 steps/s") and finally one JSON line with every figure.

Setup and run (CPU wheels are fine; not run by CI):

    python3 -m venv /work/torchenv && /work/torchenv/bin/pip install torch numpy
    /work/torchenv/bin/python scripts/bench_policy_pytorch.py [--threads 2]
        [--obs-dim 17 --act-dim 6 --batch 256 --hidden 256]
        [--steps 1000 --warmup 50 --algos td3bc,iql,bc]

Compare with `unirlhf policy bench` on the same 2 cores (`--threads 2`, or taskset).
"""

import argparse
import copy
import json
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
from torch.distributions import Normal
from torch.optim.lr_scheduler import CosineAnnealingLR

N_TRANSITIONS = 100_000
SEED = 0
LR = 3e-4
MAX_ACTION = 1.0
# iql.py
EXP_ADV_MAX = 100.0
LOG_STD_MIN = -20.0
LOG_STD_MAX = 2.0

ALGOS = ("td3bc", "iql", "bc")


def seed_all(seed):
    np.random.seed(seed)
    torch.manual_seed(seed)


def soft_update(target, source, tau):
    # As CORL writes it (not lerp_), so the per-parameter cost is the same.
    for target_param, source_param in zip(target.parameters(), source.parameters()):
        target_param.data.copy_((1 - tau) * target_param.data + tau * source_param.data)


class ReplayBuffer:
    """CORL's ReplayBuffer, filled from numpy arrays at once (load_d4rl_dataset)."""

    def __init__(self, data):
        t = lambda a: torch.tensor(a, dtype=torch.float32)
        self._states = t(data["observations"])
        self._actions = t(data["actions"])
        self._rewards = t(data["rewards"][..., None])
        self._next_states = t(data["next_observations"])
        self._dones = t(data["terminals"][..., None])
        self._size = self._states.shape[0]

    def sample(self, batch_size):
        indices = np.random.randint(0, self._size, size=batch_size)
        return [
            self._states[indices],
            self._actions[indices],
            self._rewards[indices],
            self._next_states[indices],
            self._dones[indices],
        ]


def synthetic_dataset(n, obs_dim, act_dim, seed):
    rng = np.random.default_rng(seed)
    terminals = np.zeros(n, dtype=np.float32)
    terminals[rng.choice(n, size=n // 100, replace=False)] = 1.0
    return {
        "observations": rng.standard_normal((n, obs_dim), dtype=np.float32),
        "actions": rng.uniform(-1.0, 1.0, (n, act_dim)).astype(np.float32),
        "rewards": rng.standard_normal(n, dtype=np.float32),
        "next_observations": rng.standard_normal((n, obs_dim), dtype=np.float32),
        "terminals": terminals,
    }


# ---------------------------------------------------------------- td3_bc.py / any_percent_bc.py


class Actor(nn.Module):
    def __init__(self, state_dim, action_dim, max_action, hidden):
        super().__init__()
        self.net = nn.Sequential(
            nn.Linear(state_dim, hidden),
            nn.ReLU(),
            nn.Linear(hidden, hidden),
            nn.ReLU(),
            nn.Linear(hidden, action_dim),
            nn.Tanh(),
        )
        self.max_action = max_action

    def forward(self, state):
        return self.max_action * self.net(state)


class Critic(nn.Module):
    def __init__(self, state_dim, action_dim, hidden):
        super().__init__()
        self.net = nn.Sequential(
            nn.Linear(state_dim + action_dim, hidden),
            nn.ReLU(),
            nn.Linear(hidden, hidden),
            nn.ReLU(),
            nn.Linear(hidden, 1),
        )

    def forward(self, state, action):
        return self.net(torch.cat([state, action], 1))


class TD3_BC:
    def __init__(self, obs_dim, act_dim, hidden, max_action=MAX_ACTION, discount=0.99,
                 tau=0.005, policy_noise=0.2, noise_clip=0.5, policy_freq=2, alpha=2.5):
        self.actor = Actor(obs_dim, act_dim, max_action, hidden)
        self.actor_target = copy.deepcopy(self.actor)
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=LR)
        self.critic_1 = Critic(obs_dim, act_dim, hidden)
        self.critic_1_target = copy.deepcopy(self.critic_1)
        self.critic_1_optimizer = torch.optim.Adam(self.critic_1.parameters(), lr=LR)
        self.critic_2 = Critic(obs_dim, act_dim, hidden)
        self.critic_2_target = copy.deepcopy(self.critic_2)
        self.critic_2_optimizer = torch.optim.Adam(self.critic_2.parameters(), lr=LR)
        self.max_action = max_action
        self.discount = discount
        self.tau = tau
        # CORL passes policy_noise * max_action and noise_clip * max_action.
        self.policy_noise = policy_noise * max_action
        self.noise_clip = noise_clip * max_action
        self.policy_freq = policy_freq
        self.alpha = alpha
        self.total_it = 0

    def train(self, batch):
        log_dict = {}
        self.total_it += 1
        state, action, reward, next_state, done = batch
        not_done = 1 - done

        with torch.no_grad():
            noise = (torch.randn_like(action) * self.policy_noise).clamp(
                -self.noise_clip, self.noise_clip)
            next_action = (self.actor_target(next_state) + noise).clamp(
                -self.max_action, self.max_action)
            target_q1 = self.critic_1_target(next_state, next_action)
            target_q2 = self.critic_2_target(next_state, next_action)
            target_q = torch.min(target_q1, target_q2)
            target_q = reward + not_done * self.discount * target_q

        current_q1 = self.critic_1(state, action)
        current_q2 = self.critic_2(state, action)
        critic_loss = F.mse_loss(current_q1, target_q) + F.mse_loss(current_q2, target_q)
        log_dict["critic_loss"] = critic_loss.item()
        self.critic_1_optimizer.zero_grad()
        self.critic_2_optimizer.zero_grad()
        critic_loss.backward()
        self.critic_1_optimizer.step()
        self.critic_2_optimizer.step()

        if self.total_it % self.policy_freq == 0:
            pi = self.actor(state)
            q = self.critic_1(state, pi)
            lmbda = self.alpha / q.abs().mean().detach()
            actor_loss = -lmbda * q.mean() + F.mse_loss(pi, action)
            log_dict["actor_loss"] = actor_loss.item()
            self.actor_optimizer.zero_grad()
            actor_loss.backward()
            self.actor_optimizer.step()

            soft_update(self.critic_1_target, self.critic_1, self.tau)
            soft_update(self.critic_2_target, self.critic_2, self.tau)
            soft_update(self.actor_target, self.actor, self.tau)
        return log_dict


class BC:
    def __init__(self, obs_dim, act_dim, hidden, max_action=MAX_ACTION):
        self.actor = Actor(obs_dim, act_dim, max_action, hidden)
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=LR)
        self.total_it = 0

    def train(self, batch):
        log_dict = {}
        self.total_it += 1
        state, action, _, _, _ = batch
        pi = self.actor(state)
        actor_loss = F.mse_loss(pi, action)
        log_dict["actor_loss"] = actor_loss.item()
        self.actor_optimizer.zero_grad()
        actor_loss.backward()
        self.actor_optimizer.step()
        return log_dict


# ---------------------------------------------------------------- iql.py


def asymmetric_l2_loss(u, tau):
    return torch.mean(torch.abs(tau - (u < 0).float()) * u**2)


class Squeeze(nn.Module):
    def __init__(self, dim=-1):
        super().__init__()
        self.dim = dim

    def forward(self, x):
        return x.squeeze(dim=self.dim)


class MLP(nn.Module):
    def __init__(self, dims, activation_fn=nn.ReLU, output_activation_fn=None,
                 squeeze_output=False):
        super().__init__()
        layers = []
        for i in range(len(dims) - 2):
            layers.append(nn.Linear(dims[i], dims[i + 1]))
            layers.append(activation_fn())
        layers.append(nn.Linear(dims[-2], dims[-1]))
        if output_activation_fn is not None:
            layers.append(output_activation_fn())
        if squeeze_output:
            layers.append(Squeeze(-1))
        self.net = nn.Sequential(*layers)

    def forward(self, x):
        return self.net(x)


class GaussianPolicy(nn.Module):
    def __init__(self, state_dim, act_dim, max_action, hidden_dim=256, n_hidden=2):
        super().__init__()
        self.net = MLP([state_dim, *([hidden_dim] * n_hidden), act_dim],
                       output_activation_fn=nn.Tanh)
        self.log_std = nn.Parameter(torch.zeros(act_dim, dtype=torch.float32))
        self.max_action = max_action

    def forward(self, obs):
        mean = self.net(obs)
        std = torch.exp(self.log_std.clamp(LOG_STD_MIN, LOG_STD_MAX))
        return Normal(mean, std)


class TwinQ(nn.Module):
    def __init__(self, state_dim, action_dim, hidden_dim=256, n_hidden=2):
        super().__init__()
        dims = [state_dim + action_dim, *([hidden_dim] * n_hidden), 1]
        self.q1 = MLP(dims, squeeze_output=True)
        self.q2 = MLP(dims, squeeze_output=True)

    def both(self, state, action):
        sa = torch.cat([state, action], 1)
        return self.q1(sa), self.q2(sa)

    def forward(self, state, action):
        return torch.min(*self.both(state, action))


class ValueFunction(nn.Module):
    def __init__(self, state_dim, hidden_dim=256, n_hidden=2):
        super().__init__()
        self.v = MLP([state_dim, *([hidden_dim] * n_hidden), 1], squeeze_output=True)

    def forward(self, state):
        return self.v(state)


class ImplicitQLearning:
    def __init__(self, obs_dim, act_dim, hidden, max_steps, max_action=MAX_ACTION,
                 iql_tau=0.7, beta=3.0, discount=0.99, tau=0.005):
        self.max_action = max_action
        self.qf = TwinQ(obs_dim, act_dim, hidden)
        self.q_target = copy.deepcopy(self.qf).requires_grad_(False)
        self.vf = ValueFunction(obs_dim, hidden)
        self.actor = GaussianPolicy(obs_dim, act_dim, max_action, hidden)
        self.v_optimizer = torch.optim.Adam(self.vf.parameters(), lr=LR)
        self.q_optimizer = torch.optim.Adam(self.qf.parameters(), lr=LR)
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=LR)
        self.actor_lr_schedule = CosineAnnealingLR(self.actor_optimizer, max_steps)
        self.iql_tau = iql_tau
        self.beta = beta
        self.discount = discount
        self.tau = tau
        self.total_it = 0

    def _update_v(self, observations, actions, log_dict):
        with torch.no_grad():
            target_q = self.q_target(observations, actions)
        v = self.vf(observations)
        adv = target_q - v
        v_loss = asymmetric_l2_loss(adv, self.iql_tau)
        log_dict["value_loss"] = v_loss.item()
        self.v_optimizer.zero_grad()
        v_loss.backward()
        self.v_optimizer.step()
        return adv

    def _update_q(self, next_v, observations, actions, rewards, terminals, log_dict):
        targets = rewards + (1.0 - terminals.float()) * self.discount * next_v.detach()
        qs = self.qf.both(observations, actions)
        q_loss = sum(F.mse_loss(q, targets) for q in qs) / len(qs)
        log_dict["q_loss"] = q_loss.item()
        self.q_optimizer.zero_grad()
        q_loss.backward()
        self.q_optimizer.step()
        soft_update(self.q_target, self.qf, self.tau)

    def _update_policy(self, adv, observations, actions, log_dict):
        exp_adv = torch.exp(self.beta * adv.detach()).clamp(max=EXP_ADV_MAX)
        policy_out = self.actor(observations)
        bc_losses = -policy_out.log_prob(actions).sum(-1, keepdim=False)
        policy_loss = torch.mean(exp_adv * bc_losses)
        log_dict["actor_loss"] = policy_loss.item()
        self.actor_optimizer.zero_grad()
        policy_loss.backward()
        self.actor_optimizer.step()
        self.actor_lr_schedule.step()

    def train(self, batch):
        self.total_it += 1
        observations, actions, rewards, next_observations, dones = batch
        log_dict = {}
        with torch.no_grad():
            next_v = self.vf(next_observations)
        adv = self._update_v(observations, actions, log_dict)
        rewards = rewards.squeeze(dim=-1)
        dones = dones.squeeze(dim=-1)
        self._update_q(next_v, observations, actions, rewards, dones, log_dict)
        self._update_policy(adv, observations, actions, log_dict)
        return log_dict


# ---------------------------------------------------------------- benchmark


def build(algo, args):
    if algo == "td3bc":
        return TD3_BC(args.obs_dim, args.act_dim, args.hidden)
    if algo == "iql":
        return ImplicitQLearning(args.obs_dim, args.act_dim, args.hidden,
                                 max_steps=args.warmup + args.steps)
    if algo == "bc":
        return BC(args.obs_dim, args.act_dim, args.hidden)
    raise ValueError(f"unknown algo {algo!r} (expected one of {', '.join(ALGOS)})")


def bench(algo, buffer, args):
    seed_all(SEED)
    trainer = build(algo, args)
    for _ in range(args.warmup):
        trainer.train(buffer.sample(args.batch))
    start = time.perf_counter()
    for _ in range(args.steps):
        trainer.train(buffer.sample(args.batch))
    elapsed = time.perf_counter() - start
    return args.steps / elapsed


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--obs-dim", type=int, default=17)
    p.add_argument("--act-dim", type=int, default=6)
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--hidden", type=int, default=256)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--warmup", type=int, default=50)
    p.add_argument("--algos", default=",".join(ALGOS),
                   help="comma-separated subset of td3bc,iql,bc")
    p.add_argument("--threads", type=int, default=None,
                   help="torch.set_num_threads (default: torch's own default)")
    args = p.parse_args()

    algos = [a.strip() for a in args.algos.split(",") if a.strip()]
    for a in algos:
        if a not in ALGOS:
            p.error(f"unknown algo {a!r} (expected one of {', '.join(ALGOS)})")
    if args.steps <= 0:
        p.error("--steps must be positive")
    if args.threads is not None:
        torch.set_num_threads(args.threads)

    seed_all(SEED)
    buffer = ReplayBuffer(synthetic_dataset(N_TRANSITIONS, args.obs_dim, args.act_dim, SEED))

    result = {
        "torch": torch.__version__,
        "threads": torch.get_num_threads(),
        "obs_dim": args.obs_dim,
        "act_dim": args.act_dim,
        "batch": args.batch,
        "hidden": args.hidden,
        "steps": args.steps,
    }
    rates = {a: None for a in ALGOS}
    for algo in algos:
        rates[algo] = bench(algo, buffer, args)
        print(f"{algo}: {rates[algo]:.1f} steps/s", flush=True)
    for algo in ALGOS:
        result[f"{algo}_steps_per_s"] = rates[algo]
    print(json.dumps(result))


if __name__ == "__main__":
    main()
