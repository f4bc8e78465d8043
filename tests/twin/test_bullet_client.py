"""`BulletClient`: one physics server per object, every call sent to it."""

from __future__ import annotations

import pytest

from twin._pybullet import BulletClient, p


def _box(physics: BulletClient) -> int:
    shape = physics.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 0.1, 0.1])
    return int(physics.createMultiBody(1.0, shape, -1, basePosition=[0, 0, 1]))


def test_calls_go_to_the_clients_own_server() -> None:
    a, b = BulletClient(), BulletClient()
    try:
        assert a.id != b.id
        _box(a)
        assert (a.getNumBodies(), b.getNumBodies()) == (1, 0), "a body made in a showed up in b"
        a.setGravity(0, 0, -9.81)
        for _ in range(10):
            a.stepSimulation()
        (_, _, z), _ = a.getBasePositionAndOrientation(0)
        assert z < 1.0, "the box in a should have fallen"
    finally:
        a.close()
        b.close()


def test_constants_and_client_less_maths_read_through() -> None:
    physics = BulletClient()
    try:
        assert physics.GEOM_BOX == p.GEOM_BOX
        assert physics.error is p.error, "the exception class reads through as it is"
        assert physics.getQuaternionFromEuler([0, 0, 0]) == (0.0, 0.0, 0.0, 1.0)
    finally:
        physics.close()


def test_close_disconnects_once_and_later_calls_fail() -> None:
    physics = BulletClient()
    physics.stepSimulation()  # bound once, then taken from the instance
    assert physics.connected
    physics.close()
    physics.close()  # a second close is a no-op
    assert not physics.connected
    with pytest.raises(p.error):
        physics.stepSimulation()
