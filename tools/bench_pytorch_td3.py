#!/usr/bin/python3
"""Times TD3 updates in PyTorch on the CPU: the anchor `cdds bench td3` is compared with.

    tools/bench_pytorch_td3.py [--preset paper|small] [--hidden 128,128] [--batch 256]
                               [--iters 50] [--runs 5] [--threads 2] [--obs-dim 25]

The update is the reference TD3.py's (Fujimoto et al. 2018): the target actor with clipped
noise, the twin target critics' minimum, both critics' MSE and Adam steps, and every second
iteration the actor's step through Q1 and the soft updates; random data in a 10,000-transition
buffer sampled every iteration, as `cdds bench td3` does. The networks are `cdds bench td3`'s:
paper (actor obs-800-600-400-400-2, critic obs-800, then 800->600 plus act->600, 600-600, 600-1)
or small (actor obs-256-256-2, critic [obs; act]-256-256-1), `--hidden` replacing the hidden
layers of both. Prints each run's iterations per second and their median.
Debian: apt-get install python3-torch (PyTorch 1.13).

OpenBLAS, which Debian's PyTorch does its products with, reads OPENBLAS_CORETYPE and
OPENBLAS_L2_SIZE when it is loaded; some machines set them as a guard for old builds
(OPENBLAS_CORETYPE=Haswell holds it to AVX2 kernels on an AVX-512 CPU). The script starts itself
again without them before PyTorch is imported, so that OpenBLAS picks its kernel for the CPU,
and prints the kernel it chose (threadpoolctl, python3-threadpoolctl, else OpenBLAS's
openblas_get_corename) beside the figures.
"""
import argparse
import copy
import ctypes
import os
import statistics
import sys
import time

OPENBLAS_GUARDS = ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
# What the guards were when the script was started ("" if neither was set), carried over the
# restart below so that the header can say what was unset.
_WAS = "BENCH_PYTORCH_TD3_UNSET"
if any(v in os.environ for v in OPENBLAS_GUARDS):
    env = {k: v for k, v in os.environ.items() if k not in OPENBLAS_GUARDS}
    env[_WAS] = " ".join(f"{v}={os.environ[v]}" for v in OPENBLAS_GUARDS if v in os.environ)
    os.execve(sys.executable, [sys.executable] + sys.argv, env)
UNSET = os.environ.pop(_WAS, "")

try:
    import torch
    import torch.nn as nn
    import torch.nn.functional as F
except ImportError:
    sys.exit("bench_pytorch_td3.py: PyTorch is missing (Debian: apt-get install python3-torch)")


def blas_kernels():
    """The BLAS libraries loaded into this process and the kernel (core) each runs, as
    "openblas 0.3.21 Cooperlake"; PyTorch's own BLAS_INFO if none is found."""
    found = []
    try:
        from threadpoolctl import threadpool_info
        for lib in threadpool_info():
            if lib.get("user_api") == "blas":
                found.append(f"{lib.get('internal_api')} {lib.get('version')} "
                             f"{lib.get('architecture')} ({lib.get('filepath')})")
    except ImportError:
        with open("/proc/self/maps") as maps:
            paths = sorted({line.split()[-1] for line in maps if "openblas" in line and ".so" in line})
        for path in paths:
            try:
                name = ctypes.CDLL(path).openblas_get_corename
            except (OSError, AttributeError):
                continue
            name.restype = ctypes.c_char_p
            found.append(f"openblas {name().decode()} ({path})")
    if not found:
        blas = [x for x in torch.__config__.show().splitlines() if "BLAS_INFO" in x]
        found.append(f"no OpenBLAS loaded; PyTorch's {blas[0].strip() if blas else 'BLAS unknown'}")
    return "; ".join(found)


class Actor(nn.Module):
    def __init__(self, obs, act, hidden):
        super().__init__()
        sizes = [obs] + hidden
        self.layers = nn.ModuleList(nn.Linear(a, b) for a, b in zip(sizes, sizes[1:]))
        self.out = nn.Linear(sizes[-1], act)

    def forward(self, s):
        for layer in self.layers:
            s = F.relu(layer(s))
        return torch.tanh(self.out(s))


class Critic(nn.Module):
    """The action joins at layer `action_layer` through its own matrix (0: [s; a])."""

    def __init__(self, obs, act, hidden, action_layer):
        super().__init__()
        self.action_layer = action_layer
        sizes = [obs] + hidden
        self.layers = nn.ModuleList()
        for i, (a, b) in enumerate(zip(sizes, sizes[1:])):
            self.layers.append(nn.Linear(a + (act if i == 0 and action_layer == 0 else 0), b))
        self.act_in = nn.Linear(act, hidden[action_layer]) if action_layer > 0 else None
        self.out = nn.Linear(sizes[-1], 1)

    def forward(self, s, a):
        h = torch.cat([s, a], 1) if self.action_layer == 0 else s
        for i, layer in enumerate(self.layers):
            z = layer(h)
            if self.act_in is not None and i == self.action_layer:
                z = z + self.act_in(a)
            h = F.relu(z)
        return self.out(h)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--preset", choices=["paper", "small"], default="paper")
    p.add_argument("--hidden", default="")
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--iters", type=int, default=50)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--obs-dim", type=int, default=25)
    args = p.parse_args()
    if args.batch < 1 or args.iters < 1 or args.runs < 1 or args.threads < 1 or args.obs_dim < 1:
        sys.exit("bench_pytorch_td3.py: --batch, --iters, --runs, --threads and --obs-dim must be >= 1")
    torch.set_num_threads(args.threads)
    torch.manual_seed(1)
    obs, act = args.obs_dim, 2
    if args.hidden:
        try:
            hidden = [int(x) for x in args.hidden.split(",")]
        except ValueError:
            sys.exit(f"bench_pytorch_td3.py: --hidden: not a list of integers: {args.hidden}")
        actor_h, critic_h, layer = hidden, hidden, 0 if args.preset == "small" else 1
    elif args.preset == "paper":
        actor_h, critic_h, layer = [800, 600, 400, 400], [800, 600, 600], 1
    else:
        actor_h, critic_h, layer = [256, 256], [256, 256], 0

    actor = Actor(obs, act, actor_h)
    q1, q2 = Critic(obs, act, critic_h, layer), Critic(obs, act, critic_h, layer)
    actor_t, q1_t, q2_t = copy.deepcopy(actor), copy.deepcopy(q1), copy.deepcopy(q2)
    actor_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    critic_opt = torch.optim.Adam(list(q1.parameters()) + list(q2.parameters()), lr=3e-4)
    n = 10000
    buf_s, buf_a = torch.rand(n, obs), torch.rand(n, act) * 2 - 1
    buf_r, buf_s2 = torch.rand(n, 1) * 2 - 1, torch.rand(n, obs)
    buf_nd = (torch.rand(n, 1) >= 0.01).float()
    gamma, tau, noise, noise_clip = 0.99, 0.005, 0.2, 0.5

    def update(it):
        idx = torch.randint(0, n, (args.batch,))
        s, a, r, s2, nd = buf_s[idx], buf_a[idx], buf_r[idx], buf_s2[idx], buf_nd[idx]
        with torch.no_grad():
            eps = (torch.randn_like(a) * noise).clamp(-noise_clip, noise_clip)
            a2 = (actor_t(s2) + eps).clamp(-1, 1)
            y = r + gamma * nd * torch.min(q1_t(s2, a2), q2_t(s2, a2))
        loss = F.mse_loss(q1(s, a), y) + F.mse_loss(q2(s, a), y)
        critic_opt.zero_grad()
        loss.backward()
        critic_opt.step()
        if it % 2 == 0:
            actor_loss = -q1(s, actor(s)).mean()
            actor_opt.zero_grad()
            actor_loss.backward()
            actor_opt.step()
            with torch.no_grad():
                for net, tgt in ((q1, q1_t), (q2, q2_t), (actor, actor_t)):
                    for w, wt in zip(net.parameters(), tgt.parameters()):
                        wt.mul_(1 - tau).add_(w, alpha=tau)

    for it in range(4):  # warm-up
        update(it)
    print(f"bench_pytorch_td3: PyTorch {torch.__version__}, preset {args.preset}"
          f"{' with --hidden' if args.hidden else ''}, obs {obs}, batch {args.batch}, "
          f"{args.threads} threads, {args.runs} x {args.iters} iterations")
    print(f"  BLAS: {blas_kernels()}")
    still = " ".join(f"{v}={os.environ[v]}" for v in OPENBLAS_GUARDS if v in os.environ)
    print(f"  OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE: "
          f"{'set, ' + still if still else 'unset'}"
          f"{f' (were {UNSET} when started)' if UNSET else ' (neither was set)'}")
    rates = []
    for run in range(args.runs):
        t0 = time.perf_counter()
        for it in range(args.iters):
            update(it)
        rates.append(args.iters / (time.perf_counter() - t0))
        print(f"  run {run + 1}: {rates[-1]:8.2f} it/s")
    print(f"median: {statistics.median(rates):.2f} it/s")


if __name__ == "__main__":
    main()
