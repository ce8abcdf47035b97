"""bmds.Model: the runtime's evaluator over the packed model, bit for bit what the generated
header computes on every target (the firmware example's fingerprints); the model file format;
codegen equal to `bmds codegen`; errors with the tool's messages."""
import re
import struct

import numpy as np
import pytest

import bmds
from conftest import DATA, FIRMWARE_EXPECTED, GOLDEN, cli_error, run_cli

CHAIN = DATA / "chain_d2_k8.json"


class Fnv1a64:
    """The firmware example's fingerprint (runtime/include/bmds/runtime/fingerprint.hpp)."""

    def __init__(self):
        self.state = 0xCBF29CE484222325

    def add_bytes(self, data):
        for byte in data:
            self.state = ((self.state ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF

    def add_evaluation(self, velocity, region, in_domain):
        self.add_bytes(struct.pack("<%dd" % len(velocity), *velocity))
        self.add_bytes(bytes([region, 1 if in_domain else 0, 0]))  # status kOk


def firmware_line(prefix):
    for line in FIRMWARE_EXPECTED.read_text().splitlines():
        if line.startswith(prefix):
            return line
    raise AssertionError(f"no line '{prefix}' in {FIRMWARE_EXPECTED}")


def grid_states(model, mu_x):
    """toolchains/firmware_example/workload.hpp's fixed states for d = 2, in its order."""
    target = model.target
    states = []
    for index in range(33 * 33):
        states.append([target[0] + (index % 33 - 16) / 16.0, target[1] + (index // 33 - 16) / 16.0])
    states += [list(target + m) for m in mu_x]
    for sign in (-1, 1):
        states.append([sign * 1.0 * 1048576, sign * 2.0 * 1048576])
        states.append([target[0] + sign * 2.0**-20, target[1] + sign * 2.0 * 2.0**-20])
    states.append(list(target))
    return np.array(states)


def fingerprint(model, states):
    velocity, region, in_domain = model.evaluate(states)
    h = Fnv1a64()
    for v, r, inside in zip(velocity, region, in_domain):
        h.add_evaluation(v, int(r), bool(inside))
    return h.state


@pytest.fixture(scope="module")
def chain():
    return bmds.Model.load(str(CHAIN))


@pytest.fixture(scope="module")
def chain_mu_x():
    import json
    doc = json.loads(CHAIN.read_text())
    return [np.array(g["mu"][: doc["dim"]]) for g in doc["gaussians"]]


def test_grid_fingerprint_equals_the_firmware_examples(chain, chain_mu_x):
    states = grid_states(chain, chain_mu_x)
    line = firmware_line("chain2 d=2 K=8 double grid")
    assert f"states={len(states)} " in line
    expected = int(re.search(r"fnv1a64=([0-9a-f]{16})", line).group(1), 16)
    assert fingerprint(chain, states) == expected
    # Control: one ulp in one state must change the fingerprint (a state next to the target,
    # where xi - xi* keeps that ulp).
    states[-2, 0] = np.nextafter(states[-2, 0], np.inf)
    assert fingerprint(chain, states) != expected


@pytest.mark.parametrize("which", [0, 1, 2])
def test_rollout_equals_the_firmware_examples_trajectory(chain, chain_mu_x, which):
    target, last = chain.target, chain_mu_x[-1]
    start = {0: target + last,
             1: target + last + np.array([0.125, -0.125]),
             2: target + np.array([2.0, 3.0]) * 0.75}[which]
    states = chain.rollout(start, 2.0**-8, 1500)
    assert states.shape == (1501, 2)
    line = firmware_line(f"chain2 trajectory {which} steps=1500")
    h = Fnv1a64()
    velocity, region, in_domain = chain.evaluate(states[:-1])
    for v, r, inside in zip(velocity, region, in_domain):
        h.add_evaluation(v, int(r), bool(inside))
        h.add_bytes(b"\0")  # not speed limited
    assert h.state == int(re.search(r"fnv1a64=([0-9a-f]{16})", line).group(1), 16)
    final = [float.fromhex(x) for x in line.split("final=")[1].split()]
    assert list(states[-1]) == final


def test_batch_equals_one_by_one_and_shapes(chain):
    rng = np.random.default_rng(7)
    x = chain.target + rng.normal(scale=0.3, size=(50, 2))
    batch = chain.velocity(x)
    assert batch.shape == (50, 2)
    for row, v in zip(x, batch):
        assert np.array_equal(chain.velocity(row), v)
    assert np.array_equal(chain.velocity(chain.target), [0.0, 0.0])
    velocity, region, in_domain = chain.evaluate(chain.target)
    assert region == 1 and in_domain
    assert chain.velocity(np.empty((0, 2))).shape == (0, 2)


def test_rollout_is_explicit_euler_of_velocity(chain):
    x0, dt = chain.target + np.array([0.3, 0.2]), 0.01
    states = chain.rollout(x0, dt, 20)
    x = x0.copy()
    for n in range(20):
        assert np.array_equal(states[n], x)
        x = x + dt * chain.velocity(x)
    assert np.array_equal(states[20], x)
    limited = chain.rollout(x0, dt, 20, max_speed=0.1)
    assert np.all(np.linalg.norm(np.diff(limited, axis=0), axis=1) <= 0.1 * dt * (1 + 1e-12))


def test_bad_states_are_input_errors(chain):
    with pytest.raises(bmds.InputError, match="row 1 holds a NaN or an infinity"):
        chain.velocity([[0.0, 0.0], [np.nan, 0.0]])
    # Finite but beyond the model: the runtime refuses f there (and gives 0), so does Python.
    with pytest.raises(bmds.InputError, match="X: row 1: f is not finite there"):
        chain.velocity([[0.0, 0.0], [1.7e308, 1.7e308]])
    with pytest.raises(bmds.InputError, match="rollout: step 0: f or the next state"):
        chain.rollout([1e154, 1e154], 1e160, 3)
    with pytest.raises(bmds.InputError, match="rollout: step 0 holds a NaN"):
        chain.rollout([np.nan, 0.0], 0.01, 3)
    with pytest.raises(bmds.InputError, match=r"shape \(n, 2\)"):
        chain.velocity(np.zeros((3, 3)))
    with pytest.raises(bmds.InputError, match="dt: must be a finite number > 0"):
        chain.rollout(chain.target, 0.0, 10)
    with pytest.raises(bmds.InputError, match="steps: must be between 0 and"):
        chain.rollout(chain.target, 0.01, 10**9)
    assert issubclass(bmds.InputError, ValueError)


def test_save_writes_the_file_format_byte_for_byte(tmp_path):
    # The fixture is a version-1 file: it loads as the paper's field and is saved as version 2.
    first, second = tmp_path / "first.json", tmp_path / "second.json"
    model = bmds.Model.load(str(CHAIN))
    model.save(str(first))
    again = bmds.Model.load(str(first))
    again.save(str(second))
    assert first.read_bytes() == second.read_bytes()
    assert again.text == first.read_text()
    assert '"version": 2' in again.text and '"form": "paper"' in again.text
    assert np.array_equal(again.velocity(model.target + 0.1), model.velocity(model.target + 0.1))


@pytest.mark.parametrize("scalar", ["double", "float"])
def test_codegen_is_what_bmds_codegen_writes(chain, tmp_path, scalar):
    header = tmp_path / "arm_model.hpp"
    done = run_cli("codegen", CHAIN, "-o", header, "--name", "arm", "--scalar", scalar)
    assert done.returncode == 0, done.stderr
    assert chain.codegen("arm", scalar) == header.read_text()
    golden = GOLDEN / f"chain_d2_k8_{scalar}.hpp"
    name = "chain2" if scalar == "double" else "chain2f"
    assert chain.codegen(name, scalar) == golden.read_text()


def test_errors_carry_the_tools_messages(tmp_path):
    bad = DATA / "bad_sigma_d2_k8.json"
    expected = cli_error("codegen", bad, "-o", tmp_path / "x.hpp", "--name", "bad")
    with pytest.raises(bmds.InputError) as error:
        bmds.Model.load(str(bad))
    assert str(error.value) == expected
    garbage = tmp_path / "garbage.json"
    garbage.write_text("{ not json")
    expected = cli_error("codegen", garbage, "-o", tmp_path / "x.hpp", "--name", "bad")
    with pytest.raises(bmds.InputError) as error:
        bmds.Model.load(str(garbage))
    assert str(error.value) == expected


def test_codegen_refuses_what_the_tool_refuses(chain, tmp_path):
    done = run_cli("codegen", CHAIN, "-o", tmp_path / "x.hpp", "--name", "namespace")
    assert done.returncode == 2
    with pytest.raises(bmds.InputError) as error:
        chain.codegen("namespace")
    assert str(error.value).split(": ", 1)[1] in done.stderr
    unstable = bmds.Model.load(str(DATA / "random_d3_k6.json"))
    with pytest.raises(bmds.InputError, match=r"condition \(b\) of Theorem 1 fails"):
        unstable.codegen("unstable")
    with pytest.raises(bmds.InputError, match=r"condition \(b\) of Theorem 1 fails"):
        unstable.codegen("unstable", strict=True, allow_uncertified=True)
    with pytest.warns(UserWarning, match=r"condition \(b\) of Theorem 1 fails"):
        unstable.codegen("unstable", allow_uncertified=True)
