"""The served twin's radio pair (`twin.radio_air.RadioAir`): the noise a receiver without
squelch puts out while its sender is silent, and never while it sends."""

from __future__ import annotations

import numpy as np
import pytest

from mazelab.link.frames import airtime_s
from twin.radio_air import RadioAir
from twin.sim_link import LinkFaults

BYTE_S = airtime_s(1, 300)


def _air(idle_noise: float, seed: int = 0) -> RadioAir:
    return RadioAir(300, LinkFaults(), np.random.default_rng(seed), idle_noise=idle_noise)


def test_a_silent_line_carries_noise_at_its_chance_each_byte_time() -> None:
    air = _air(0.5)
    air.draw_noise(1000 * BYTE_S)
    heard, _, from_host = air.at_robot(1000 * BYTE_S)
    assert not from_host, "noise is no host byte"
    for count in (len(heard), len(air.at_host(1000 * BYTE_S))):
        assert 430 <= count <= 570, f"about half of 1000 byte times carry noise: {count}"
    assert (air.noise_to_robot, air.noise_to_host) == (len(heard), count)


def test_no_noise_comes_while_the_sender_sends() -> None:
    air = _air(1.0)
    air.send_to_host(b"ROBOT", 10 * BYTE_S)  # on the air from 10 to 15 byte times
    air.draw_noise(20 * BYTE_S)
    times = [t for t, _ in air.noise_host]
    assert times == pytest.approx([k * BYTE_S for k in (*range(1, 11), *range(16, 21))]), (
        "noise fills the byte times before and after the reply, none during it"
    )
    heard = air.at_host(20 * BYTE_S)
    assert heard[10:15] == b"ROBOT", "the reply comes through whole, in its place"
    assert len(heard) == 20


def test_the_same_seed_draws_the_same_noise() -> None:
    drawn = []
    for seed in (3, 3, 4):
        air = _air(0.3, seed)
        air.draw_noise(200 * BYTE_S)
        drawn.append(air.at_host(200 * BYTE_S) + air.at_robot(200 * BYTE_S)[0])
    assert drawn[0] == drawn[1], "one seed, one noise"
    assert drawn[0] != drawn[2], "another seed, another noise"


def test_without_idle_noise_nothing_is_drawn() -> None:
    air = _air(0.0)
    air.draw_noise(1000 * BYTE_S)
    assert air.next_due_v() is None
    assert (air.noise_to_host, air.noise_to_robot) == (0, 0)
