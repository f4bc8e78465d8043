"""The protocol codec: documented vectors, parser behaviour, repair, property tests."""

from __future__ import annotations

import itertools
import json
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mazelab.directions import Direction
from mazelab.interface.squaring import knows_align
from mazelab.link.client import RetryPolicy
from mazelab.link.crc16 import crc16
from mazelab.link.frames import (
    MAX_FRAME_BYTES,
    MAX_LEN,
    MAX_PAYLOAD,
    MIN_LEN,
    SOURCE_ROBOT,
    Frame,
    MsgType,
    encode,
    make_flags,
)
from mazelab.link.messages import (
    StatusReply,
    align_payload,
    decode_align_reply,
    decode_move_reply,
    decode_move_request,
    decode_readings,
    decode_status_reply,
    decode_trim,
    describe_periods,
    encode_status_reply,
    trim_payload,
)
from mazelab.link.parser import FrameParser, Role, plausible
from mazelab.link.repair import repair_single_erasure
from mazelab.link.results import AlignOutcome, Readings
from tests.conftest import REPO_ROOT


def role_of(frame: Frame) -> Role:
    return "reply" if frame.is_reply else "request"


def vectors() -> list[tuple[str, bytes, Frame]]:
    text = (REPO_ROOT / "docs" / "protocol.md").read_text(encoding="utf-8")
    block = text.split("<!-- vectors:begin -->")[1].split("<!-- vectors:end -->")[0]
    out = []
    for line in block.strip().strip("`").splitlines():
        if "|" not in line:
            continue
        name, raw, header, payload = (part.strip() for part in line.split("|"))
        flags, seq, kind = (int(v, 16) for v in header.split())
        data = b"" if payload == "-" else bytes.fromhex(payload)
        out.append((name, bytes.fromhex(raw), Frame(flags, seq, kind, data)))
    return out


def test_crc_check_value() -> None:
    assert crc16(b"123456789") == 0x29B1


def _crc_bit_by_bit(data: bytes, crc: int = 0xFFFF) -> int:
    """CRC-16/CCITT-FALSE shifted one bit at a time, as its definition reads."""
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = (crc << 1) ^ 0x1021 if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


@given(st.binary(max_size=96), st.integers(0, 0xFFFF))
def test_crc_matches_the_bitwise_definition(data: bytes, start: int) -> None:
    assert crc16(data) == _crc_bit_by_bit(data), f"{data.hex()} from 0xFFFF"
    assert crc16(data, start) == _crc_bit_by_bit(data, start), f"{data.hex()} from {start:#06x}"


def test_documented_vectors_are_read() -> None:
    assert len(vectors()) >= 12


@pytest.mark.parametrize(
    ("name", "raw", "frame"), vectors(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_vectors_encode_and_parse(name: str, raw: bytes, frame: Frame) -> None:
    assert encode(frame) == raw, f"{name}: encoder disagrees with docs/protocol.md"
    assert FrameParser().feed(raw) == [frame], f"{name}: parser disagrees"


def test_sense_vector_decodes_to_the_documented_readings() -> None:
    frame = next(f for n, _, f in vectors() if n == "sense reply")
    readings = decode_readings(frame.payload)
    assert readings.ir_counts == (12, 9, 250, 255)
    assert readings.line_detected == (False, False, True)
    assert readings.heading is Direction.E
    assert readings.blocked() == (True, False, False, True), "facing E: back is W, left is N"
    # believed facing E but really facing S (one quarter turn clockwise): back is N, left is E
    assert readings.blocked(1) == (True, True, False, False)
    # the old rotation of the believed flags, for every offset
    believed = readings.blocked()
    for k in range(4):
        assert readings.blocked(k) == tuple(believed[(i - k) % 4] for i in range(4)), k
    assert Readings.from_dict(readings.as_dict()) == readings, "checkpoint round trip"


def test_move_vectors_decode() -> None:
    frames = {n: f for n, _, f in vectors()}
    assert decode_move_request(frames["move request W"].payload) == (Direction.W, 0xFF)
    assert decode_move_reply(frames["move reply bumped"].payload).outcome.name == "BUMPED"


def test_align_vectors_decode() -> None:
    frames = {n: f for n, _, f in vectors()}
    assert frames["align request"].payload == align_payload(9)
    outcome, reply = decode_align_reply(frames["align reply squared"].payload)
    assert (outcome, reply.command_id, reply.heading) == (AlignOutcome.SQUARED, 9, Direction.E)
    assert reply.ir_detected == (True, False, True, False), "front and back: a corridor E-W"
    outcome, reply = decode_align_reply(frames["align reply no edge"].payload)
    assert (outcome, reply.heading) == (AlignOutcome.NO_EDGE, Direction.N)
    with pytest.raises(ValueError, match="ALIGN reply with unknown outcome 2"):
        decode_align_reply(bytes([9, 0x02, 0]))


@pytest.mark.parametrize(
    ("firmware", "aligns"),
    [("mazefw-c7-T", True), ("mazefw-c6-T", True), ("mazefw-c12-H", True), ("mazefw-c5-H", False),
     (None, False), ("mazelab-twin", False)],
)  # fmt: skip
def test_align_is_known_from_core_version_6(firmware: str | None, aligns: bool) -> None:
    assert knows_align(firmware) is aligns, firmware


@pytest.mark.parametrize("trim", [0, 1, 60, -1, -60, -128, 127, None])
def test_a_status_reply_carries_the_signed_trim_and_an_older_one_none(trim: int | None) -> None:
    reply = StatusReply(busy=True, last_command_id=0xAB, moves=0x1234, trim_per_mille=trim)
    payload = encode_status_reply(reply)
    assert len(payload) == (4 if trim is None else 5), payload.hex()
    assert decode_status_reply(payload) == reply, payload.hex()


@pytest.mark.parametrize(("mean_ms", "longest_ms"), [(10.0, 10), (10.4, 23), (3276.7, 255)])
def test_a_status_reply_carries_the_control_periods(mean_ms: float, longest_ms: int) -> None:
    reply = StatusReply(False, 7, 300, -3, period_mean_ms=mean_ms, period_longest_ms=longest_ms)
    payload = encode_status_reply(reply)
    assert len(payload) == 8, payload.hex()
    assert decode_status_reply(payload) == reply, payload.hex()
    frame = Frame(make_flags(ack=True, source=SOURCE_ROBOT), 1, MsgType.STATUS, payload)
    assert plausible(frame, "reply"), "today's STATUS reply must be vouched for"


def test_a_status_reply_with_a_mean_of_0_was_not_timed() -> None:
    status = decode_status_reply(bytes([0, 7, 1, 44, 0, 0, 0, 0]))
    assert (status.period_mean_ms, status.period_longest_ms) == (None, None), status
    assert describe_periods(status) == "control period not timed"
    timed = StatusReply(False, 7, 300, 0, period_mean_ms=10.4, period_longest_ms=23)
    assert describe_periods(timed) == (
        "control period 10.4 ms on average, at most 23 ms (the firmware counts on 10)"
    )


def test_trim_vectors_decode_to_the_signed_trim() -> None:
    frames = {n: f for n, _, f in vectors()}
    assert decode_trim(frames["trim request -25"].payload) == -25
    assert decode_trim(frames["trim reply -25"].payload) == -25
    assert decode_status_reply(frames["status reply with trim"].payload).trim_per_mille == -25
    assert all(plausible(frames[name], "reply") for name in ("trim reply -25",
                                                             "status reply with trim")), (
        "a repaired TRIM or STATUS reply of today's firmware must be vouched for"
    )  # fmt: skip


@pytest.mark.parametrize("trim", [-60, -1, 0, 1, 60])
def test_a_trim_payload_round_trips(trim: int) -> None:
    assert decode_trim(trim_payload(trim)) == trim


@pytest.mark.parametrize("trim", [-61, 61, 127, -128])
def test_a_trim_past_the_firmwares_limit_is_refused_before_it_is_sent(trim: int) -> None:
    with pytest.raises(ValueError, match=f"trim {trim} per mille \\(allowed: -60 to 60\\)"):
        trim_payload(trim)


@pytest.mark.parametrize("size", [0, 3, 6, 7, 9])
def test_a_status_reply_of_another_length_is_refused(size: int) -> None:
    with pytest.raises(
        ValueError, match=f"STATUS reply payload has {size} bytes, expected 4, 5 or 8"
    ):
        decode_status_reply(bytes(size))


def test_chunks_of_any_size_give_the_same_frames() -> None:
    stream = b"".join(raw for _, raw, _ in vectors())
    expected = [f for _, _, f in vectors()]
    for size in (1, 2, 3, 7, 64):
        parser = FrameParser()
        got = [f for i in range(0, len(stream), size) for f in parser.feed(stream[i : i + size])]
        assert got == expected, f"chunk size {size}"


def test_idle_garbage_gives_no_frame() -> None:
    parser = FrameParser()
    garbage = bytes(range(256)) * 4 + b"\x55\x55\xa7\xa7" * 10
    assert parser.feed(garbage) == []
    assert parser.flush() == []


def test_bad_sync_rescans_from_that_byte() -> None:
    raw = vectors()[0][1]
    assert FrameParser().feed(b"\x55\x55" + raw) == [vectors()[0][2]]


def test_length_out_of_range_is_rejected_before_buffering() -> None:
    parser = FrameParser()
    parser.feed(b"\x55\xa7" + bytes([MAX_LEN + 1]))
    assert parser.buffered == 0
    assert parser.stats.length_errors == 1
    parser.feed(b"\x55\xa7\x02")
    assert parser.stats.length_errors == 2


def test_frame_hidden_after_a_corrupt_one_is_found() -> None:
    _, good, frame = vectors()[4]
    corrupt = bytearray(vectors()[2][1])
    corrupt[5] ^= 0x40
    parser = FrameParser()
    assert parser.feed(bytes(corrupt[:-1]) + good) == [frame]
    assert parser.stats.crc_errors == 1


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "raw", "frame"), vectors(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_every_single_and_double_bit_flip_is_rejected(name: str, raw: bytes, frame: Frame) -> None:
    bits = range(len(raw) * 8)
    for flips in itertools.chain(((b,) for b in bits), itertools.combinations(bits, 2)):
        damaged = bytearray(raw)
        for bit in flips:
            damaged[bit // 8] ^= 1 << (bit % 8)
        parser = FrameParser(expect=role_of(frame))
        got = parser.feed(bytes(damaged)) + parser.flush()
        if any(bit // 8 >= 2 for bit in flips):  # LEN onwards: CRC-covered, must be refused
            assert got == [], f"{name}: flips {flips} were accepted as {got}"
        else:  # the preamble or sync changed: the frame is lost or, rarely, repaired intact
            assert all(f == frame for f in got), f"{name}: flips {flips} gave {got}"


@pytest.mark.parametrize(
    ("name", "raw", "frame"), vectors(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_one_dropped_byte_anywhere_is_repaired_or_refused(
    name: str, raw: bytes, frame: Frame
) -> None:
    repaired = 0
    for k in range(len(raw)):
        parser = FrameParser(expect=role_of(frame))
        got = parser.feed(raw[:k] + raw[k + 1 :]) + parser.flush()
        assert got in ([], [frame]), f"{name}: dropping byte {k} produced {got}"
        repaired += got == [frame]
    if frame.type == MsgType.HELLO and frame.is_reply:
        assert repaired == 0, "HELLO replies vary in length and are never repaired"
    else:
        assert repaired >= len(raw) - 2, f"{name}: only {repaired} of {len(raw)} drops repaired"


def test_two_missing_bytes_give_no_frame() -> None:
    raw = vectors()[6][1]
    for i, j in itertools.combinations(range(len(raw)), 2):
        short = bytes(b for k, b in enumerate(raw) if k not in (i, j))
        assert repair_single_erasure(short, MIN_LEN, MAX_LEN) is None
        parser = FrameParser(expect="reply")
        assert parser.feed(short) + parser.flush() == [], f"bytes {i}, {j} dropped"


frames = st.builds(
    Frame,
    flags=st.integers(0, 255),
    seq=st.integers(0, 255),
    type=st.integers(0, 255),
    payload=st.binary(max_size=MAX_PAYLOAD),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.binary(max_size=40), max_size=20))
def test_parser_never_crashes_and_stays_bounded(chunks: list[bytes]) -> None:
    parser = FrameParser()
    seen = b""
    for chunk in chunks:
        seen += chunk
        for frame in parser.feed(chunk):
            assert encode(frame) in seen, "a frame was accepted that is not in the input"
        assert parser.buffered <= MAX_FRAME_BYTES
        assert parser.residue <= MAX_FRAME_BYTES


@settings(max_examples=300, deadline=None)
@given(frames, st.binary(max_size=30), st.binary(max_size=30))
def test_a_frame_inside_garbage_is_found_intact(frame: Frame, before: bytes, after: bytes) -> None:
    got = FrameParser().feed(before + encode(frame) + after)
    assert frame in got


@settings(max_examples=300, deadline=None)
@given(frames, st.integers(0, 10_000), st.integers(1, 255))
def test_a_changed_byte_is_never_accepted(frame: Frame, where: int, xor: int) -> None:
    raw = bytearray(encode(frame))
    index = 2 + where % (len(raw) - 2)
    raw[index] ^= xor
    parser = FrameParser(expect="reply" if frame.flags & 1 else "request")
    got = parser.feed(bytes(raw)) + parser.flush()
    assert got == [], f"a frame with a changed byte was accepted: {got}"


@settings(max_examples=200, deadline=None)
@given(frames, st.integers(0, 10_000))
def test_a_dropped_byte_never_yields_a_wrong_frame(frame: Frame, where: int) -> None:
    raw = encode(frame)
    k = where % len(raw)
    parser = FrameParser(expect="reply" if frame.flags & 1 else "request")
    got = parser.feed(raw[:k] + raw[k + 1 :]) + parser.flush()
    assert got in ([], [frame])


def test_encode_rejects_oversized_payload() -> None:
    with pytest.raises(ValueError, match="payload of 17 bytes"):
        encode(Frame(make_flags(), 0, MsgType.SENSE, bytes(17)))
    assert re.match(r"^55a7", encode(Frame(0, 0, 2, b"")).hex())


def test_the_docs_give_the_silent_timeouts_the_client_allows() -> None:
    """The client gives up after its first try and `retries` more, all silent; the docs say so."""
    text = (REPO_ROOT / "docs" / "protocol.md").read_text(encoding="utf-8")
    stated = [int(n) for n in re.findall(r"after (\d+) silent timeouts", text, re.IGNORECASE)]
    assert stated, "docs/protocol.md no longer says when LinkDown comes"
    assert set(stated) == {RetryPolicy().retries + 1}, f"docs say {stated}"


def test_missing_counts_the_header_then_the_rest_of_the_frame() -> None:
    raw = encode(Frame(make_flags(), 7, int(MsgType.SENSE), b""))
    parser = FrameParser()
    seen = []
    for byte in raw:
        seen.append(parser.missing)
        parser.feed(bytes([byte]))
    assert parser.missing == 0, "a complete frame leaves nothing missing"
    # nothing held; after the preamble 2 header bytes; after the length, the rest of the frame
    assert seen[:4] == [0, 2, 1, len(raw) - 3], seen
    assert seen[3:] == list(range(len(raw) - 3, 0, -1)), seen


def test_parser_state_of_0_10_with_listed_stats_loads_the_same() -> None:
    parser = FrameParser()
    parser.feed(encode(Frame(make_flags(), 5, int(MsgType.SENSE), b"")) + b"\x55\x01")
    state = parser.state_dict()
    old = {**state, "stats": list(state["stats"].values())}
    again = FrameParser()
    again.load_state_dict(json.loads(json.dumps(old)))
    assert again.stats == parser.stats, "the statistics from 0.10.0's list"
    assert again.state_dict() == state, "the rest of the parser's state"
