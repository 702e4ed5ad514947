"""Views of pinocchio's placements and CoM, and the index map's gathers."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.model import RobotModel


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def test_views_follow_every_update_and_are_read_only(model: RobotModel) -> None:
    frames = (model.imu_frame_id, model.pelvis_frame_id, *model.sole_frame_id.values(),
              *model.ft_frame_id.values())  # fmt: skip
    views = [model.placement_views(f) for f in frames]
    com, vcom = model.com_views()
    rng = np.random.default_rng(2)
    for _ in range(5):
        q = pin.randomConfiguration(model.model, -np.ones(model.nq), np.ones(model.nq))
        v = rng.normal(0.0, 1.0, model.nv)
        pin.centerOfMass(model.model, model.data, q, v, False)
        pin.updateFramePlacements(model.model, model.data)
        for frame, (translation, rotation) in zip(frames, views, strict=True):
            placement = model.data.oMf[frame]
            assert translation.tobytes() == placement.translation.tobytes()
            assert np.array_equal(rotation, placement.rotation)
        assert com.tobytes() == model.data.com[0].tobytes()
        assert vcom.tobytes() == model.data.vcom[0].tobytes()
    for array in (views[0][0], views[0][1], com, vcom):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0
    assert model.data.oMf[frames[0]].translation.flags.writeable  # pinocchio's own stay so


def test_gathers_are_np_take(model: RobotModel) -> None:
    rng = np.random.default_rng(3)
    v, q = rng.normal(size=model.nv), rng.normal(size=model.nq)
    out_v, out_q = np.zeros(20), np.zeros(20)
    assert model.index.joints_from_v(v, out_v) is out_v
    assert out_v.tolist() == np.take(v, model.index.v_index).tolist()
    assert model.index.joints_from_q(q, out_q) is out_q
    assert out_q.tolist() == np.take(q, model.index.q_index).tolist()
