#!/usr/bin/env python3
"""Behaviour cloning of one subtask from an arbor recording, exported to ONNX.

Reads a dataset written by `run-tree TREE --record DIR` (LeRobot v3.0 folder, or the `.npz` of
`--format npz`; several may be given and are aggregated, as DAgger does), keeps the frames whose
subtask label (the acting leaf's path) contains `--subtask`, and fits seed 001's network: a
hidden layer of 32 ReLU units, a linear (dx, dy, dz) head and a tanh gripper head, trained on
    MSE(dx) + lambda * BCE_beta(g)
where BCE_beta weights the "open" targets by beta, so a gripper that fails to open costs more.
Other sizes by `--hidden 64,64`. `--action arm_bounded` bounds every head by tanh to the
controller's ±1 (where the OSC saturates), so a policy cannot extrapolate into the guard;
`--action arm_yaw` does too and fits the whole of the expert's command, the wrist's turn (dyaw)
as well. Observations are standardised with stats written beside the
model (`<model>.norm.json`, which the policy leaf reads). `--ensemble K` (with `--action linear`)
trains K such networks side by side and exports their mean; `--mixture K` fits a head of K
Gaussians by likelihood and exports the mean of the most probable. Exports with `torch.onnx.export`: the
dynamo exporter (default, weights in a `.onnx.data` sidecar) or `--exporter torchscript`; the
exporter's provenance (stack traces with this machine's paths, node doc strings) is stripped.
`--val 0.02` holds out 2 % of the episodes and prints their loss beside the training loss.
`--init MODEL.onnx` (`--action linear`, one network) starts from a model this script wrote, its
weights and its observation and action statistics, as a DAgger round fine-tunes the last one.

    python -m arbor.training.train_bc --data /tmp/demos --subtask /pick/ \
        --observation ee_to_cubeA,gripper_fingers --out models/pick.onnx
"""

import argparse
import json
import os
import sys
import tempfile

import numpy as np


def load_frames(path):
    """Columns of one recording as numpy arrays, and its subtask labels."""
    if path.endswith(".npz"):
        z = np.load(path)
        cols = {k: z[k] for k in z.files}
        tasks = [str(t) for t in cols.pop("tasks")]
        return cols, tasks
    import pyarrow.parquet as pq

    data = pq.read_table(os.path.join(path, "data", "chunk-000", "file-000.parquet"))
    cols = {}
    for name in data.column_names:
        col = data.column(name).combine_chunks()
        if hasattr(col, "flatten") and str(col.type).startswith("fixed_size_list"):
            width = col.type.list_size
            cols[name] = col.flatten().to_numpy().reshape(-1, width)
        else:
            cols[name] = col.to_numpy()
    tasks_t = pq.read_table(os.path.join(path, "meta", "tasks.parquet"))
    order = np.argsort(tasks_t.column("task_index").to_numpy())
    tasks = [tasks_t.column("task").to_pylist()[i] for i in order]
    return cols, tasks


def strip_provenance(path):
    """Drops what the exporter records of the machine and the script that ran it: each node's
    doc string and metadata (`pkg.torch.onnx.*` stack traces with file paths, the `namespace`
    of the script's module hierarchy) and the model's `pkg.torch` metadata. Running the model
    needs none of it. `python -m arbor.training.strip_onnx FILE.onnx…` strips committed files in place."""
    import onnx

    m = onnx.load(path, load_external_data=False)
    m.doc_string = ""
    for g in [m.graph] + [f for f in m.functions]:
        for n in g.node:
            n.doc_string = ""
            del n.metadata_props[:]
    keep = [p for p in m.metadata_props if not p.key.startswith("pkg.torch")]
    del m.metadata_props[:]
    m.metadata_props.extend(keep)
    # Whole or not at all; the external weights (`.onnx.data`) are not rewritten.
    tmp = f"{path}.tmp"
    onnx.save(m, tmp)
    os.replace(tmp, path)


def load_init(args, width):
    """The weights (`net.K.weight` of the export, as the Sequential's `K.weight`), the action
    statistics (`am`, `asd`) and the observation statistics (its .norm.json) of `--init`."""
    import onnx
    from onnx import numpy_helper

    try:
        m = onnx.load(args.init)
        norm = json.load(open(os.path.splitext(args.init)[0] + ".norm.json"))["observation"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"--init {args.init}: {e}")
    tensors = {t.name: numpy_helper.to_array(t).astype(np.float32) for t in m.graph.initializer}
    missing = [k for k in ("am", "asd") if k not in tensors]
    weights = {k[4:]: v for k, v in tensors.items() if k.startswith("net.")}
    if missing or not weights:
        sys.exit(f"--init {args.init}: not a --action linear model of this script "
                 f"(no {missing or 'net.* weights'})")
    mean, std = np.asarray(norm["mean"], np.float32), np.asarray(norm["std"], np.float32)
    if mean.shape != (width,):
        sys.exit(f"--init {args.init}: it observes {mean.shape[0]} numbers, --observation gives {width}")
    return {"weights": weights, "am": tensors["am"], "asd": tensors["asd"], "mean": mean, "std": std}


def restandardise(init, mean, std):
    """Moves `--init`'s network onto new observation statistics without changing its function:
    with z = (x − m₀)/s₀ = ((x − m)/s)·(s/s₀) + (m − m₀)/s₀, the first layer W z + b becomes
    W·diag(s/s₀) z′ + (b + W (m − m₀)/s₀) on z′ = (x − m)/s. A feature its demonstrations held
    constant (the puck's velocity before a hit) keeps the 5 mm floor as s₀, so new data in which
    it varies would otherwise reach the network tens of s₀ wide."""
    w, b = init["weights"]["0.weight"], init["weights"]["0.bias"]
    m0, s0 = init["mean"], init["std"]
    init["weights"]["0.bias"] = (b + w @ ((mean - m0) / s0)).astype(np.float32)
    init["weights"]["0.weight"] = (w * (std / s0)[None, :]).astype(np.float32)
    init["mean"], init["std"] = mean.astype(np.float32), std.astype(np.float32)


ACTION_WIDTH = {"arm": 4, "arm_bounded": 4, "arm_yaw": 5, "linear": None}


def select(paths, subtask, features, max_episodes, action_width=None):
    xs, ys, gs, n_eps = [], [], [], 0
    for k, path in enumerate(paths):
        cols, tasks = load_frames(path)
        keep_task = np.array([subtask in t for t in tasks])
        mask = keep_task[cols["task_index"]]
        # --episodes limits the demonstrations (the first recording); DAgger's rollouts after it
        # are used whole.
        if max_episodes is not None and k == 0:
            mask &= cols["episode_index"] < max_episodes
        n_eps += len(np.unique(cols["episode_index"][mask]))
        missing = [f for f in features if f"observation.{f}" not in cols]
        if missing:
            sys.exit(f"{path}: no feature {missing}; it has "
                     + ", ".join(k[12:] for k in cols if k.startswith("observation.")))
        parts = [cols[f"observation.{f}"].reshape(len(mask), -1) for f in features]
        widths = [p.shape[1] for p in parts]
        x = np.concatenate(parts, axis=1)
        xs.append(x[mask])
        ys.append(cols["action"][mask][:, :action_width])
        gs.append(cols["episode_index"][mask].astype(np.int64) + (k << 32))
    if not xs or sum(len(x) for x in xs) == 0:
        sys.exit(f"no frames with subtask containing {subtask!r}")
    return (np.concatenate(xs).astype(np.float32), np.concatenate(ys).astype(np.float32), n_eps,
            widths, np.concatenate(gs))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", nargs="+", required=True, help="recordings (LeRobot folders or .npz)")
    ap.add_argument("--subtask", required=True, help="keep frames whose leaf path contains this, e.g. /pick/")
    ap.add_argument("--observation", required=True, help="feature names, comma-separated, as the leaf declares")
    ap.add_argument("--out", required=True, help="the .onnx to write")
    ap.add_argument("--hidden", default="32", help="hidden layer sizes, e.g. 32 or 64,64")
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--min-steps", type=int, default=0,
                    help="train for at least this many batches (small datasets get more epochs)")
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--lam", type=float, default=5.0, help="lambda: weight of the gripper loss")
    ap.add_argument("--beta", type=float, default=2.0, help="beta: weight of 'open' gripper targets")
    ap.add_argument("--episodes", type=int, default=None,
                    help="use only the first N episodes of the first --data recording")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--val", type=float, default=0.0,
                    help="hold out this fraction of the episodes (whole episodes) and print their "
                         "loss beside the training loss; the model is trained on the rest")
    ap.add_argument("--mixture", type=int, default=0,
                    help="K > 0 (--action linear): a mixture-density head of K Gaussians, trained on "
                         "the labels' likelihood; the model outputs the mean of the most probable "
                         "one, so labels that differ at one state (wait or go) give one of them, "
                         "not their average")
    ap.add_argument("--ensemble", type=int, default=1,
                    help="train this many networks of --hidden from different initial weights on the "
                         "same batches; the model outputs their mean (--action linear)")
    ap.add_argument("--exporter", choices=["dynamo", "torchscript"], default="dynamo")
    ap.add_argument("--action", default="arm", choices=["arm", "arm_bounded", "arm_yaw", "linear"],
                    help="arm: (dx, dy, dz) linear + tanh gripper with BCE; arm_bounded: every head "
                         "tanh-bounded to the controller's range; arm_yaw: the same and dyaw; "
                         "linear: all outputs MSE")
    ap.add_argument("--yaw-weight", type=float, default=1.0,
                    help="arm_yaw: weight of the wrist's turn in the loss, beside the motion's")
    ap.add_argument("--residual", default=None,
                    help="an observation feature as wide as the action (mallet_reference): the net "
                         "learns the change from it, and the exported model adds it back")
    ap.add_argument("--init", default=None,
                    help="start from this model's weights and statistics (a .onnx this script wrote "
                         "with --action linear and the same --hidden and observation)")
    ap.add_argument("--restandardise", action="store_true",
                    help="with --init: standardise the observations by this data's statistics, the "
                         "init's first layer rewritten to compute the same function on them")
    args = ap.parse_args(argv)
    if args.restandardise and not args.init:
        sys.exit("--restandardise: only with --init")
    if args.init and (args.action != "linear" or args.ensemble > 1 or args.mixture):
        sys.exit("--init: only with --action linear and one network")

    import torch
    from torch import nn

    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    features = [f for f in args.observation.replace(" ", ",").split(",") if f]
    x, y, n_eps, widths, episode = select(args.data, args.subtask, features, args.episodes,
                                          ACTION_WIDTH[args.action])
    init = load_init(args, x.shape[1]) if args.init else None
    # A floor of 5 mm (or 5 mrad): a feature nearly constant in the demonstrations (closed
    # fingers while placing) must not turn a millimetre of difference into a huge input.
    mean, std = x.mean(0), np.maximum(x.std(0), 0.005)
    if init and args.restandardise:
        restandardise(init, mean, std)
    elif init:
        # The weights only mean something on the inputs they were fitted to.
        mean, std = init["mean"], init["std"]
    xn = (x - mean) / std
    act_mean = act_std = None
    res_idx = None
    if args.residual:
        start = 0
        for f, width in zip(features, widths):
            if f == args.residual:
                res_idx = list(range(start, start + width))
            start += width
        if res_idx is None or len(res_idx) != y.shape[1]:
            sys.exit(f"--residual {args.residual}: not an observation feature as wide as the action")
        y = y - x[:, res_idx]
    if args.action == "linear":
        if init:
            act_mean, act_std = init["am"], init["asd"]
            if act_mean.shape != (y.shape[1],):
                sys.exit(f"--init {args.init}: its action is {act_mean.shape[0]} wide, the labels {y.shape[1]}")
        else:
            act_mean, act_std = y.mean(0), y.std(0)
            act_std[act_std < 1e-6] = 1.0
        y = (y - act_mean) / act_std

    sizes = [x.shape[1]] + [int(h) for h in args.hidden.split(",")]
    def hidden():
        layers = []
        for a, b in zip(sizes, sizes[1:]):
            layers += [nn.Linear(a, b), nn.ReLU()]
        return layers

    def mlp():
        return nn.Sequential(*hidden(), nn.Linear(sizes[-1], y.shape[1]))

    class Mean(nn.Module):
        """Members trained side by side on the same batches, each on its own loss; the output is
        their mean, which averages away the part of each fit that is its initial weights'."""

        def __init__(self, members):
            super().__init__()
            self.members = nn.ModuleList(members)

        def forward(self, obs):
            return torch.stack([m(obs) for m in self.members]).mean(0)

        def losses(self, obs, target):
            return sum(((m(obs) - target) ** 2).mean() for m in self.members)

    class Mixture(nn.Module):
        """A mixture of K diagonal Gaussians over the (standardised) action; `forward` is the
        mean of the component of largest weight, picked with ops every runtime has (ReduceMax,
        Equal) rather than ArgMax and Gather."""

        def __init__(self, k, d):
            super().__init__()
            self.k, self.d = k, d
            self.body = nn.Sequential(*hidden())
            self.head = nn.Linear(sizes[-1], k * (1 + 2 * d))

        def parts(self, obs):
            h = self.head(self.body(obs))
            k, d = self.k, self.d
            logits = h[:, :k]
            mu = h[:, k:k + k * d].reshape(-1, k, d)
            log_sd = h[:, k + k * d:].reshape(-1, k, d).clamp(-6.0, 2.0)
            return logits, mu, log_sd

        def forward(self, obs):
            logits, mu, _ = self.parts(obs)
            best = (logits == logits.max(dim=1, keepdim=True).values).float()
            w = best / best.sum(dim=1, keepdim=True)
            return (w.unsqueeze(2) * mu).sum(dim=1)

        def losses(self, obs, target):
            logits, mu, log_sd = self.parts(obs)
            z = (target.unsqueeze(1) - mu) / log_sd.exp()
            log_n = (-0.5 * z ** 2 - log_sd).sum(dim=2)
            return -(torch.logsumexp(torch.log_softmax(logits, dim=1) + log_n, dim=1)).mean()

    if (args.ensemble > 1 or args.mixture) and args.action != "linear":
        sys.exit("--ensemble, --mixture: only with --action linear")
    if args.ensemble > 1 and args.mixture:
        sys.exit("--ensemble and --mixture: one or the other")
    if args.mixture:
        body = Mixture(args.mixture, y.shape[1])
    else:
        body = mlp() if args.ensemble == 1 else Mean([mlp() for _ in range(args.ensemble)])

    class ArmPolicy(nn.Module):
        """Seed 001's heads: linear motion, tanh gripper."""

        def __init__(self, body):
            super().__init__()
            self.body = body

        def forward(self, obs):
            out = self.body(obs)
            return torch.cat([out[:, :3], torch.tanh(out[:, 3:4])], dim=1)

    class BoundedArmPolicy(nn.Module):
        """Every head in the controller's ±1: motion, gripper and the wrist's turn."""

        def __init__(self, body):
            super().__init__()
            self.body = body

        def forward(self, obs):
            return torch.tanh(self.body(obs))

    if init:
        want = {k: tuple(v.shape) for k, v in body.state_dict().items()}
        have = {k: tuple(v.shape) for k, v in init["weights"].items()}
        if want != have:
            sys.exit(f"--init {args.init}: its layers {have} are not --hidden {args.hidden}'s {want}")
        body.load_state_dict({k: torch.from_numpy(v) for k, v in init["weights"].items()})

    model = {"arm": ArmPolicy, "arm_bounded": BoundedArmPolicy, "arm_yaw": BoundedArmPolicy}.get(
        args.action, lambda b: b)(body)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)

    def batch_loss(obs, t):
        if args.ensemble > 1 or args.mixture:
            return model.losses(obs, t)
        out = model(obs)
        if args.action in ("arm", "arm_bounded", "arm_yaw"):
            mse = ((out[:, :3] - t[:, :3]) ** 2).mean()
            if args.action == "arm_yaw":
                mse = mse + args.yaw_weight * ((out[:, 4] - t[:, 4]) ** 2).mean()
            p = ((out[:, 3] + 1) / 2).clamp(1e-6, 1 - 1e-6)
            closed = (t[:, 3] > 0).float()
            bce = -(closed * torch.log(p) + args.beta * (1 - closed) * torch.log(1 - p)).mean()
            return mse + args.lam * bce
        return ((out - t) ** 2).mean()

    X, Y = torch.from_numpy(xn), torch.from_numpy(y)
    X_val = Y_val = None
    if args.val > 0:
        # Whole episodes held out: frames of one episode are too alike to test each other.
        ids = np.unique(episode)
        held = np.random.default_rng(args.seed).permutation(ids)[:max(1, int(args.val * len(ids)))]
        out_of_training = torch.from_numpy(np.isin(episode, held))
        X_val, Y_val = X[out_of_training], Y[out_of_training]
        X, Y = X[~out_of_training], Y[~out_of_training]
    n = len(X)
    batches = max(1, -(-n // args.batch))
    args.epochs = max(args.epochs, -(-args.min_steps // batches))
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=args.epochs)
    for epoch in range(args.epochs):
        perm = torch.randperm(n)
        total = 0.0
        for i in range(0, n, args.batch):
            idx = perm[i:i + args.batch]
            loss = batch_loss(X[idx], Y[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        sched.step()
        if epoch % 10 == 0 or epoch == args.epochs - 1:
            line = f"epoch {epoch:3d} loss {total / n:.5f}"
            if X_val is not None:
                with torch.no_grad():
                    v = sum(batch_loss(xb, yb).item() * len(xb)
                            for xb, yb in zip(X_val.split(8192), Y_val.split(8192))) / len(X_val)
                line += f" held-out {v:.5f} ({len(X_val)} frames)"
            print(line, file=sys.stderr)

    model.eval()
    if act_mean is not None:
        # The exported model maps back to physical units itself (and adds the residual).
        class Export(nn.Module):
            def __init__(self, net):
                super().__init__()
                self.net = net
                self.register_buffer("am", torch.from_numpy(act_mean))
                self.register_buffer("asd", torch.from_numpy(act_std))
                if res_idx is not None:
                    self.register_buffer("idx", torch.tensor(res_idx))
                    self.register_buffer("m", torch.from_numpy(mean[res_idx]))
                    self.register_buffer("sd", torch.from_numpy(std[res_idx]))

            def forward(self, obs):
                out = self.net(obs) * self.asd + self.am
                if res_idx is not None:
                    out = out + obs[:, self.idx] * self.sd + self.m
                return out

        model = Export(model)
        model.eval()
        act_mean = None
    out_dir = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(out_dir, exist_ok=True)
    example = torch.zeros(1, x.shape[1])
    base = os.path.basename(args.out)
    # Exported into a scratch folder beside the target, then renamed (sidecar first): a reader
    # never sees half a model. The dynamo exporter names its sidecar `<file>.data`.
    with tempfile.TemporaryDirectory(dir=out_dir) as scratch:
        tmp = os.path.join(scratch, base)
        if args.exporter == "dynamo":
            torch.onnx.export(model, (example,), tmp, dynamo=True, input_names=["observation"],
                              output_names=["action"], external_data=True)
        else:
            torch.onnx.export(model, (example,), tmp, dynamo=False, input_names=["observation"],
                              output_names=["action"],
                              dynamic_axes={"observation": {0: "batch"}, "action": {0: "batch"}})
        if os.path.exists(tmp + ".data"):
            os.replace(tmp + ".data", args.out + ".data")
        elif os.path.exists(args.out + ".data"):
            os.remove(args.out + ".data")
        strip_provenance(tmp)
        os.replace(tmp, args.out)
    norm = {"observation": {"mean": mean.tolist(), "std": std.tolist()}}
    if act_mean is not None:
        norm["action"] = {"mean": act_mean.tolist(), "std": act_std.tolist()}
    norm_path = os.path.splitext(args.out)[0] + ".norm.json"
    with open(norm_path + ".tmp", "w") as f:
        json.dump(norm, f, indent=1)
    os.replace(norm_path + ".tmp", norm_path)
    print(json.dumps({"model": args.out, "frames": int(n), "episodes": int(n_eps),
                      "held_out_frames": 0 if X_val is None else int(len(X_val)),
                      "features": features, "hidden": args.hidden, "ensemble": args.ensemble,
                      "mixture": args.mixture, "init": args.init,
                      "exporter": args.exporter}))


if __name__ == "__main__":
    main()
