#!/usr/bin/env python3
"""Train a BM model in Python and draw it as in the paper's figures: the learned field as
streamlines, the domain D shaded, the demonstrations and the reproductions from their starts.
Then write the model file and the constexpr C++ header for the controller.

    python3 train_and_plot.py                         # the bundled example demonstrations
    python3 train_and_plot.py .../lasa/mat/Angle.mat  # a LASA shape
    python3 train_and_plot.py demos.csv -o out/       # CSV demonstrations

Writes <out>/<name>.png, <name>.json (bmds-model) and <name>_model.hpp (float).
"""
import argparse
import pathlib
import re

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import bmds  # noqa: E402


def load(path):
    """(name, demonstrations); the name, a C++ identifier, names the outputs and the header's
    namespace."""
    if path is None:
        return "example", bmds.example_demos()
    path = pathlib.Path(path)
    name = re.sub(r"\W", "_", path.stem.lower())
    if path.suffix == ".mat":
        return name, bmds.load_lasa(str(path))
    return name, bmds.load_csv(str(path))


def plot(model, demos, title, out):
    points = np.vstack([d.pos for d in demos])
    low, high = points.min(axis=0), points.max(axis=0)
    low, high = low - 0.25 * (high - low), high + 0.25 * (high - low)  # the box grown by 50%
    x, y = np.meshgrid(np.linspace(low[0], high[0], 200), np.linspace(low[1], high[1], 200))
    states = np.column_stack([x.ravel(), y.ravel()])
    velocity, _, in_domain = model.evaluate(states)  # one call: the runtime's evaluator in C++
    u, v = velocity[:, 0].reshape(x.shape), velocity[:, 1].reshape(x.shape)

    fig, ax = plt.subplots(figsize=(8, 6.5))
    ax.contourf(x, y, in_domain.reshape(x.shape).astype(float), levels=[0.5, 1.5],
                colors=["#d9e6f2"])
    ax.streamplot(x, y, u, v, color="#a8a8a8", density=1.4, linewidth=0.7, arrowsize=0.8)
    for i, demo in enumerate(demos):
        ax.plot(demo.pos[:, 0], demo.pos[:, 1], color="black", lw=2,
                label="demonstrations" if i == 0 else None)
        duration = demo.t[-1] - demo.t[0]
        path = model.rollout(demo.pos[0], dt=0.005, steps=int(3 * duration / 0.005))
        ax.plot(path[:, 0], path[:, 1], color="#d62728", lw=1.5,
                label="reproductions from the demos' starts" if i == 0 else None)
    ax.plot(*model.target, "o", color="black", label="target")
    ax.fill_between([], [], color="#d9e6f2", label="domain D (Eq. 4)")
    ax.plot([], [], color="#a8a8a8", label="streamlines of the field")
    ax.set(xlim=(low[0], high[0]), ylim=(low[1], high[1]), xlabel="x1", ylabel="x2",
           title=title, aspect="equal")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("demos", nargs="?", help="LASA .mat or CSV file (default: bmds example)")
    parser.add_argument("-o", "--out", default=".", help="output folder")
    args = parser.parse_args()
    name, demos = load(args.demos)
    model = bmds.train(demos, seed=1, quiet=True)
    report = model.report
    print(f"{name}: K = {report['K']} Gaussians, e_bar = {report['e_bar']:.4f}, "
          f"{report['convergence']['converged']}/{report['convergence']['starts']} starts converge")

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    plot(model, demos, f"{name}: d = {model.dim}, K = {model.num_gaussians}", out / f"{name}.png")
    model.save(str(out / f"{name}.json"))
    (out / f"{name}_model.hpp").write_text(model.codegen(name, scalar="float"))
    print(f"wrote {out / (name + '.png')}, {out / (name + '.json')}, {out / (name + '_model.hpp')}")


if __name__ == "__main__":
    main()
