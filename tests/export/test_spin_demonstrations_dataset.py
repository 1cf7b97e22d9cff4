"""The spin's demonstrations as a LeRobot dataset: written and read back bit for bit, a
user's own recording (LeRobot's float32 timestamps, other channel order, more channels)
read by its names, and a spin campaign that learns from a dataset of demonstrations
giving the same model, and the same trials, as one learning from its own teacher."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from regrasp.datasets.lerobot import DatasetWriter, Feature, open_dataset
from regrasp.experiments import registry
from regrasp.experiments.protocol import CampaignOptions
from regrasp.experiments.spin import campaign
from regrasp.experiments.spin.demonstrations import (
    COLUMNS,
    Demonstration,
    DemonstrationError,
    TeacherScript,
    is_dataset,
    load_demonstrations,
    load_demonstrations_dataset,
    save_demonstrations_dataset,
    teach,
)
from regrasp.experiments.spin.learning import learn

SEED = 150
SMALL = {"trials": 1, "targets_deg": [90.0], "gaiting": False, "demonstrations": 3, "seed": SEED}


def _teacher(m: int) -> list[Demonstration]:
    rngs = [np.random.default_rng(s) for s in np.random.SeedSequence([SEED, 3]).spawn(m)]
    return [teach(TeacherScript(), rng) for rng in rngs]


def test_demonstrations_round_trip_through_a_dataset(tmp_path: Path) -> None:
    demos = _teacher(2)
    root = save_demonstrations_dataset(demos, tmp_path / "demos")
    assert is_dataset(root)
    info = json.loads((root / "meta" / "info.json").read_text())
    assert info["fps"] == 1000 and info["robot_type"] == "spin_hand"
    assert info["features"]["observation.state"]["names"] == list(COLUMNS[1:])
    assert "action" not in info["features"]  # the teacher moves the fingers: no command
    back = load_demonstrations_dataset(root)
    assert len(back) == 2
    for a, b in zip(demos, back):
        np.testing.assert_array_equal(a.samples, b.samples)
    assert back[1].source == "demos episode 1"
    # load_demonstrations takes a dataset directory for its episodes, beside files.
    assert len(load_demonstrations([root])) == 2


def test_a_users_own_recording_is_read_by_its_channel_names(tmp_path: Path) -> None:
    """A LeRobot recording: float32 timestamps only, the channels in another order and
    one more (a gripper), as ``lerobot-record`` would write them."""
    demo = _teacher(1)[0]
    names = ("f_right", "theta_r2", "gripper", "theta_l1", "f_left", "theta_r1", "theta_l2")
    channels = {**dict(zip(COLUMNS[1:5], demo.theta.T)), "f_left": demo.force[:, 0], "f_right": demo.force[:, 1]}
    channels["gripper"] = np.zeros(len(demo.t))
    state = np.column_stack([channels[n] for n in names]).astype(np.float32)
    writer = DatasetWriter(tmp_path / "mine", fps=1000, features={"observation.state": Feature("float32", (7,), names)})
    writer.add_episode({"observation.state": state}, "spin")
    writer.add_episode({"observation.state": state[::-1].copy()}, "spin")
    writer.close()
    demos = load_demonstrations_dataset(tmp_path / "mine")
    np.testing.assert_array_equal(demos[0].theta, demo.theta.astype(np.float32))
    np.testing.assert_array_equal(demos[0].force, demo.force.astype(np.float32))
    np.testing.assert_allclose(demos[0].t, demo.t, atol=1e-6)  # LeRobot's timestamps are float32
    bad = DatasetWriter(
        tmp_path / "bad", fps=1000, features={"observation.state": Feature("float64", (2,), ("a", "b"))}
    )
    bad.add_episode({"observation.state": np.zeros((20, 2))}, "spin")
    bad.close()
    with pytest.raises(DemonstrationError, match="no channel"):
        load_demonstrations_dataset(tmp_path / "bad")


def test_learning_from_the_dataset_gives_the_same_model_as_from_the_teacher(tmp_path: Path) -> None:
    demos = _teacher(3)
    direct = learn(demos, 5, SEED)
    through = learn(campaign.through_dataset(demos, tmp_path / "d"), 5, SEED)
    for name in ("t", "theta", "force", "theta_var", "force_var"):
        np.testing.assert_array_equal(getattr(direct, name), getattr(through, name))
    assert (direct.t_contact, direct.t_spin, direct.t_release) == (through.t_contact, through.t_spin, through.t_release)


def test_a_campaign_learns_from_a_dataset_of_demonstrations_to_the_same_model(tmp_path: Path) -> None:
    spin = registry.get("spin")
    config, _ = spin.load_config(None, SMALL)
    own = tmp_path / "own"
    spin.execute(config, own, CampaignOptions(workers=1, progress=False))
    dataset = own / "demonstrations" / "lerobot"
    assert open_dataset(dataset).info["total_episodes"] == 3
    # A campaign given that dataset as its recorded demonstrations (a user's own path).
    recorded, _ = spin.load_config(None, {**SMALL, "demonstration_files": [str(dataset)]})
    other = tmp_path / "recorded"
    spin.execute(recorded, other, CampaignOptions(workers=1, progress=False))
    assert (other / "profile.npz").read_bytes() == (own / "profile.npz").read_bytes()
    assert (other / "learning.json").read_bytes() == (own / "learning.json").read_bytes()
    assert (other / "trials.csv").read_bytes() == (own / "trials.csv").read_bytes()
    for m in range(3):
        name = f"demonstrations/demo_{m}.csv"
        assert (other / name).read_bytes() == (own / name).read_bytes()
    assert not (own / "demonstrations" / "lerobot.tmp").exists()
