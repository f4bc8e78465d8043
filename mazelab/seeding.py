"""Named, reproducible random streams derived from one run seed."""

from __future__ import annotations

import numbers
import zlib

import numpy as np

from mazelab.errors import ConfigError


def stream_seed(seed: int, name: str) -> np.random.SeedSequence:
    """The seed sequence of stream `name` under run seed `seed` (stable across processes)."""
    return np.random.SeedSequence([int(seed), zlib.crc32(name.encode("utf-8"))])


def make_rng(seed: int, name: str) -> np.random.Generator:
    """A PCG64 generator for stream `name` of run `seed`; the same pair gives the same numbers."""
    return np.random.Generator(np.random.PCG64(stream_seed(seed, name)))


def check_seed(field_name: str, seed: object) -> None:
    """A ConfigError naming `field_name` unless `seed` is a whole number (a Python or numpy
    integer), 0 or more: what numpy's seed sequences take."""
    if not isinstance(seed, numbers.Integral) or isinstance(seed, bool) or int(seed) < 0:
        raise ConfigError(field_name, f"{seed!r}", allowed="a whole number, 0 or more")
