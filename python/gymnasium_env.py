"""unirlhf environment adapter for gymnasium (MuJoCo locomotion, MiniGrid, ALE Atari, ...).

Speaks unirlhf's JSON-lines protocol (server/src/policy/env/process.rs) on stdin/stdout:
spec, reset {seed}, step {action}, render, close. The server runs it as
`$UNIRLHF_PYTHON -u -c <this file> ENV_ID`; it can also be run by hand:
`python3 python/gymnasium_env.py Hopper-v5`. Needs numpy and gymnasium, plus the simulator
of the task (`pip install "gymnasium[mujoco]"`, `minigrid`, `ale-py`). Set
UNIRLHF_RENDER=1 to answer `render` with RGB frames.

Image observations (a uint8 Box of [H, W], [H, W, C] or a frame stack [K, H, W]) go out as
their pixel values channels first, and the spec says `"image": [C, H, W]`. Atari ids (`ALE/...`)
get the DQN preprocessing the offline Atari datasets hold (d4rl-atari, the paper's Atari
tasks): no-op starts, frame skip 4 with max-pooling, 84x84 grayscale, 4 frames stacked; that
needs opencv (`pip install opencv-python-headless`). UNIRLHF_ATARI_RAW=1 keeps ALE's own
frames instead.
"""

import base64
import json
import os
import sys


def say(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def fail_forever(message):
    # Answer every request with the same error, so the caller reads why, then exit on close.
    for line in sys.stdin:
        if json.loads(line or "{}").get("cmd") == "close":
            break
        say({"error": message})
    sys.exit(0)


def main():
    if len(sys.argv) < 2:
        fail_forever("usage: gymnasium_env.py ENV_ID")
    env_id = sys.argv[-1]
    python = sys.executable or "python3"
    try:
        import numpy as np
    except ImportError:
        fail_forever(f"numpy is not installed for {python}: pip install numpy")
    try:
        import gymnasium as gym
    except ImportError:
        fail_forever(
            f"gymnasium is not installed for {python} (set UNIRLHF_PYTHON to another "
            f'interpreter, or: {python} -m pip install "gymnasium[mujoco]")'
        )
    low = env_id.lower()
    try:
        if low.startswith("minigrid") or low.startswith("babyai"):
            import minigrid  # noqa: F401  (registers the environments)
        if low.startswith("ale/") or "noframeskip" in low:
            import ale_py

            gym.register_envs(ale_py)
    except ImportError as e:
        fail_forever(f"{e.name} is not installed for {python}: {python} -m pip install {e.name}")
    render = os.environ.get("UNIRLHF_RENDER") == "1"
    atari = low.startswith("ale/") and os.environ.get("UNIRLHF_ATARI_RAW") != "1"
    try:
        if atari:
            from gymnasium.wrappers import AtariPreprocessing, FrameStackObservation

            env = gym.make(env_id, frameskip=1, render_mode="rgb_array" if render else None)
            try:
                env = AtariPreprocessing(env, frame_skip=4, screen_size=84, grayscale_obs=True)
            except gym.error.DependencyNotInstalled:
                fail_forever(
                    f"{env_id}: the DQN preprocessing needs opencv for {python}: {python} -m pip "
                    "install opencv-python-headless (or UNIRLHF_ATARI_RAW=1 for raw frames)"
                )
            env = FrameStackObservation(env, 4)
        else:
            env = gym.make(env_id, render_mode="rgb_array" if render else None)
    except gym.error.DependencyNotInstalled as e:
        fail_forever(f"{env_id} needs a simulator that is missing for {python}: {e}")
    except ImportError as e:
        fail_forever(f"{env_id}: {e.name or e} is not installed for {python}")
    except Exception as e:  # unknown id, bad version, ...
        fail_forever(f"cannot make {env_id}: {type(e).__name__}: {e}")

    space = env.observation_space
    minigrid_obs = isinstance(space, gym.spaces.Dict) and "image" in space.spaces
    # Images: how an observation becomes [C, H, W].
    image, to_chw = None, None
    if isinstance(space, gym.spaces.Box) and space.dtype == np.uint8 and len(space.shape) in (2, 3):
        shape = space.shape
        if len(shape) == 2:
            image, to_chw = [1, shape[0], shape[1]], lambda o: o[None]
        elif shape[-1] <= 4 < shape[0]:
            image, to_chw = [shape[2], shape[0], shape[1]], lambda o: np.transpose(o, (2, 0, 1))
        else:
            image, to_chw = list(shape), lambda o: o

    def flat(obs):
        if image is not None:
            return np.asarray(to_chw(np.asarray(obs)), np.float32).ravel()
        if minigrid_obs:
            # The 7x7x3 egocentric view and a one-hot direction (151 numbers).
            direction = np.zeros(4, dtype=np.float32)
            direction[int(obs["direction"]) % 4] = 1.0
            return np.concatenate([np.asarray(obs["image"], np.float32).ravel(), direction])
        return np.asarray(gym.spaces.flatten(space, obs), np.float32).ravel()

    sample, _ = env.reset(seed=0)
    obs_dim = int(flat(sample).size)
    act = env.action_space
    discrete = isinstance(act, gym.spaces.Discrete)
    if discrete:
        act_dim, act_low, act_high = 1, [0.0], [float(act.n - 1)]
    else:
        act_dim = int(np.prod(act.shape))
        act_low = [float(x) for x in np.asarray(act.low, np.float64).ravel()]
        act_high = [float(x) for x in np.asarray(act.high, np.float64).ravel()]
    # ALE ends an episode after 108000 frames (27000 agent steps at frame skip 4) itself.
    steps = (env.spec.max_episode_steps if env.spec else None) or (
        27000 if low.startswith("ale/") else 1000
    )

    for line in sys.stdin:
        line = line.strip()
        if not line:
            continue
        try:
            req = json.loads(line)
            cmd = req.get("cmd")
            if cmd == "spec":
                say({
                    "name": env_id,
                    "obs_dim": obs_dim,
                    "act_dim": act_dim,
                    "act_low": act_low,
                    "act_high": act_high,
                    "max_episode_steps": int(steps),
                    "discrete": discrete,
                    **({"image": [int(x) for x in image]} if image is not None else {}),
                })
            elif cmd == "reset":
                obs, _ = env.reset(seed=int(req.get("seed", 0)))
                say({"obs": flat(obs).tolist()})
            elif cmd == "step":
                a = np.asarray(req["action"], np.float64)
                if discrete:
                    a = int(np.clip(np.rint(a.ravel()[0]), 0, act.n - 1))
                else:
                    a = a.reshape(act.shape).astype(act.dtype)
                obs, reward, terminated, truncated, _ = env.step(a)
                say({
                    "obs": flat(obs).tolist(),
                    "reward": float(reward),
                    "terminated": bool(terminated),
                    "truncated": bool(truncated),
                })
            elif cmd == "render":
                if not render:
                    say({"error": "started without rendering: set UNIRLHF_RENDER=1"})
                    continue
                frame = np.ascontiguousarray(env.render(), dtype=np.uint8)
                say({
                    "height": int(frame.shape[0]),
                    "width": int(frame.shape[1]),
                    "rgb": base64.b64encode(frame[:, :, :3].tobytes()).decode("ascii"),
                })
            elif cmd == "close":
                break
            else:
                say({"error": f"unknown request {cmd!r}"})
        except Exception as e:
            say({"error": f"{type(e).__name__}: {e}"})
    env.close()


if __name__ == "__main__":
    main()
