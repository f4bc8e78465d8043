"""The link to the robot: byte-link port, frames, message payloads and the host's robot client.

Owns everything between "move north" and the bytes on the 300-baud radio: the `Link` port that
every transport implements (`port`), CRC-16 (`crc16`), frames (`frames`), the incremental
parser and what a repaired frame must look like (`parser`), single-erasure repair (`repair`),
payload codecs (`messages`), what the robot reports (`results`), waiting for one reply and
counting what else came (`replies`) and `RobotClient` with its timeouts, retries and
duplicate handling (`client`). Pure protocol code with no I/O of its own;
imports `mazelab.directions`, `mazelab.errors` and `mazelab.state_keys` only. Transports live
outside the core: the twin's simulated link in `twin/`, pyserial in `hardware/`.
"""

from __future__ import annotations

from mazelab.link.client import RetryPolicy, RobotClient
from mazelab.link.frames import Frame, MsgType, encode
from mazelab.link.parser import FrameParser
from mazelab.link.port import Link, LinkStats
from mazelab.link.results import AlignOutcome, AlignResult, MoveOutcome, MoveResult, Readings

__all__ = [
    "AlignOutcome",
    "AlignResult",
    "Frame",
    "FrameParser",
    "Link",
    "LinkStats",
    "MoveOutcome",
    "MoveResult",
    "MsgType",
    "Readings",
    "RetryPolicy",
    "RobotClient",
    "encode",
]
