"""Demonstrations: the trainer's own readers and checks, arrays as samples x d."""
import numpy as np
import pytest

import bmds
from conftest import run_cli


def test_load_csv_reads_back_the_bundled_example(tmp_path):
    path = tmp_path / "example.csv"
    assert run_cli("example", "-o", path).returncode == 0
    loaded, made = bmds.load_csv(str(path)), bmds.example_demos()
    assert len(loaded) == len(made) == 5
    for a, b in zip(loaded, made):
        assert a.pos.shape == b.pos.shape and a.pos.shape[1] == 2
        assert np.array_equal(a.pos, b.pos) and np.array_equal(a.t, b.t)
        assert np.array_equal(a.vel, b.vel)


@pytest.mark.lasa
def test_load_lasa(lasa_mat_dir):
    demos = bmds.load_lasa(str(lasa_mat_dir / "Angle.mat"))
    assert len(demos) == 7
    assert demos[0].pos.shape == (1000, 2) and demos[0].t.shape == (1000,)
    assert "Angle.mat" in demos[0].source


def test_demonstration_from_arrays_is_checked_like_a_file():
    t = np.linspace(0.0, 1.0, 50)
    pos = np.stack([1.0 - t, np.sin(np.pi * t)], axis=1)
    demo = bmds.Demonstration(pos, t=t, source="mine")
    assert np.array_equal(demo.pos, pos) and demo.vel is None
    assert np.array_equal(bmds.Demonstration(pos, dt=0.02).t, bmds.Demonstration(pos, dt=0.02).t)
    with pytest.raises(bmds.InputError, match="mine: field 't': give the time stamps t or"):
        bmds.Demonstration(pos, source="mine")
    with pytest.raises(bmds.InputError, match=r"field 'pos': expected an array of shape"):
        bmds.Demonstration(t, t=t)
    bad = pos.copy()
    bad[3, 1] = np.nan
    with pytest.raises(bmds.InputError, match="mine"):
        bmds.Demonstration(bad, t=t, source="mine")
    with pytest.raises(bmds.InputError, match="mine"):
        bmds.Demonstration(pos, t=t[::-1], source="mine")  # time must increase


def test_files_that_the_tool_refuses_are_refused_with_its_message(tmp_path):
    path = tmp_path / "short.csv"
    path.write_text("t,x1,x2\n0,1,1\n0.1,0.5,0.5\n")
    done = run_cli("train", path, "-o", tmp_path / "m.json")
    assert done.returncode == 2
    with pytest.raises(bmds.InputError) as error:
        bmds.load_csv(str(path))
    assert str(error.value) in done.stderr
    with pytest.raises(bmds.InputError, match="expected a LASA .mat file"):
        bmds.load_lasa(str(path))
