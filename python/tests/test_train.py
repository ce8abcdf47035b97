"""bmds.train: the tool's training with the tool's options and messages; the README's flow from
demonstrations to a header a C++ compiler builds and that computes what Python computed."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import bmds
from conftest import SOURCE, cli_error, cli_usage_error, run_cli


@pytest.fixture(scope="module")
def example_csv(tmp_path_factory):
    path = tmp_path_factory.mktemp("demos") / "example.csv"
    assert run_cli("example", "-o", path).returncode == 0
    return path


def without_input(text):
    doc = json.loads(text)
    doc.pop("input")
    return doc


def test_train_equals_bmds_train_with_the_same_options(example_csv, tmp_path):
    cli = tmp_path / "cli.json"
    done = run_cli("train", example_csv, "-o", cli, "--seed", 3, "--restarts", 2,
                   "--demos", "1,2,3,4", "--no-retry-changed", "-q")
    assert done.returncode == 0, done.stderr
    model = bmds.train(bmds.load_csv(str(example_csv)), seed=3, restarts=2, demos=[1, 2, 3, 4],
                       retry_changed=False, quiet=True)
    assert without_input(model.text) == without_input(cli.read_text())
    assert model.report["K"] == model.num_gaussians
    assert model.report["convergence"]["converged"] == model.report["convergence"]["starts"]
    # Control: another seed is another model file (the comparison sees the options).
    other = bmds.train(bmds.load_csv(str(example_csv)), seed=4, restarts=2, demos=[1, 2, 3, 4],
                       retry_changed=False, quiet=True)
    assert without_input(other.text) != without_input(cli.read_text())


def test_booleans_are_the_tools_flags(example_csv):
    demos = bmds.load_csv(str(example_csv))
    quick = dict(restarts=1, grid=40, validation_points=1000, quiet=True)  # 0.15 s, not 0.4
    def parameters(**flags):
        return bmds.train(demos, **quick, **flags).parameters
    default = parameters()
    assert default["repair"] and default["error_gate"] == "mean_sqrt"
    assert parameters(repair=True) == default  # True where only --no-repair exists: the default
    assert not parameters(repair=False)["repair"]  # --no-repair
    assert not parameters(no_repair=True)["repair"]
    assert parameters(retry_changed=False)["retry_changed"] is False
    assert parameters(retry_changed=True)["retry_changed"] is True
    # The model file names the demonstrations it was trained on.
    model = bmds.train(demos, **quick)
    assert json.loads(model.text)["input"] == {"demonstrations": [d.source for d in demos]}


def test_bad_options_raise_the_tools_messages(example_csv, tmp_path):
    demos = bmds.load_csv(str(example_csv))
    expected = cli_usage_error("train", example_csv, "-o", tmp_path / "m.json", "--samples", "many")
    with pytest.raises(bmds.InputError) as error:
        bmds.train(demos, samples="many")
    assert str(error.value) == expected
    for option, value in (("samples", 2), ("alpha", -1.0), ("demos", [9])):
        flag = "--" + option
        text = ",".join(map(str, value)) if isinstance(value, list) else str(value)
        expected = cli_error("train", example_csv, "-o", tmp_path / "m.json", flag, text)
        with pytest.raises(bmds.InputError) as error:
            bmds.train(demos, **{option: value})
        assert str(error.value) == expected
    with pytest.raises(bmds.InputError, match="not expected"):
        bmds.train(demos, no_such_option=1)
    with pytest.raises(bmds.InputError, match="belongs to bmds.load_csv"):
        bmds.train(demos, dt=0.01)


def test_a_model_that_cannot_be_trained_is_a_training_error(example_csv, tmp_path):
    done = run_cli("train", example_csv, "-o", tmp_path / "m.json", "--e-max", "0.001", "-q")
    assert done.returncode == 1
    expected = done.stderr.strip().splitlines()[-1].split("training failed: ", 1)[1]
    with pytest.raises(bmds.TrainingError) as error:
        bmds.train(bmds.load_csv(str(example_csv)), e_max=0.001, quiet=True)
    assert str(error.value) == expected
    assert issubclass(bmds.TrainingError, RuntimeError)


def compiled_velocities(header, name, states, tmp_path):
    """Builds a C++17 program on the generated header as a controller would be built (the
    deterministic flags) and returns the velocities it evaluates at `states`."""
    lines = ",\n".join("{%s}" % ", ".join(float(x).hex() for x in s) for s in states)
    (tmp_path / f"{name}_model.hpp").write_text(header)
    (tmp_path / "main.cpp").write_text(f"""
#include <cstdio>
#include "{name}_model.hpp"
int main() {{
  const double states[][{states.shape[1]}] = {{{lines}}};
  for (const auto& s : states) {{
    {name}::State xi;
    for (int i = 0; i < {name}::kDim; ++i) xi[i] = s[i];
    const auto e = {name}::evaluate(xi);
    for (int i = 0; i < {name}::kDim; ++i) std::printf("%a ", e.velocity[i]);
    std::printf("\\n");
  }}
}}
""")
    program = tmp_path / "program"
    subprocess.run([os.environ["BMDS_CXX"], "-std=c++17", "-O2", "-ffp-contract=off",
                    "-fno-fast-math", "-DEIGEN_DONT_VECTORIZE", "-fno-exceptions", "-fno-rtti",
                    f"-I{SOURCE / 'runtime' / 'include'}", f"-I{os.environ['BMDS_EIGEN_INCLUDE']}",
                    f"-I{tmp_path}", str(tmp_path / "main.cpp"), "-o", str(program)], check=True)
    out = subprocess.run([str(program)], capture_output=True, text=True, check=True).stdout
    return np.array([[float.fromhex(x) for x in line.split()] for line in out.splitlines()])


def readme_flow(demos, name, tmp_path):
    model = bmds.train(demos, seed=1, quiet=True)
    points = np.vstack([d.pos for d in demos])
    rng = np.random.default_rng(5)
    X = rng.uniform(points.min(axis=0), points.max(axis=0), size=(64, model.dim))
    X = np.vstack([X, model.target])
    v = model.velocity(X)
    assert v.shape == X.shape and np.array_equal(v[-1], np.zeros(model.dim))
    model.save(str(tmp_path / f"{name}.json"))
    assert bmds.Model.load(str(tmp_path / f"{name}.json")).text == model.text
    assert "namespace %s" % name in model.codegen(name, scalar="float")
    assert np.array_equal(compiled_velocities(model.codegen(name), name, X, tmp_path), v)


def test_readme_flow_on_the_example(tmp_path):
    readme_flow(bmds.example_demos(), "example", tmp_path)


@pytest.mark.lasa
def test_readme_flow_on_a_lasa_shape(lasa_mat_dir, tmp_path):
    readme_flow(bmds.load_lasa(str(lasa_mat_dir / "Angle.mat")), "angle", tmp_path)


def test_the_example_script_writes_figure_model_and_header(tmp_path):
    script = SOURCE / "examples" / "python" / "train_and_plot.py"
    done = subprocess.run([sys.executable, str(script), "-o", str(tmp_path)],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    png = tmp_path / "example.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 30000
    model = bmds.Model.load(str(tmp_path / "example.json"))
    assert f"K = {model.num_gaussians} Gaussians" in done.stdout
    header = (tmp_path / "example_model.hpp").read_text()
    assert header == model.codegen("example", scalar="float")
