"""One correction's attempts: an edge refused twice is avoided; a back-out is given up after
two refusals, or after two that left the robot as far past its tape, judged by the look after
each; one that brought it nearer counts for nothing; a move answered MOVED that left the
robot in the cell it left counts as refused."""

from __future__ import annotations

from mazelab.directions import Direction
from mazelab.interface.attempts import Attempts
from mazelab.interface.routes import Edge
from mazelab.link.results import Readings

EDGE = ((4, 4), Direction.W)
OTHER = ((4, 4), Direction.N)


def _looked(attempts: Attempts, edge: Edge, past_cells: float) -> bool:
    """The look after a drive: the last back-out judged, then whether to back out again."""
    attempts.judge_back_out(edge, past_cells)
    return attempts.worth_backing_out(edge)


def test_an_edge_refused_twice_is_avoided() -> None:
    attempts = Attempts()
    assert attempts.refuse(EDGE) == 1
    assert attempts.avoid() == set(), "once is not twice"
    assert attempts.refuse(EDGE) == 2
    assert attempts.avoid() == {EDGE}


def test_a_back_out_leaving_the_robot_as_far_past_twice_is_given_up() -> None:
    attempts = Attempts()
    assert _looked(attempts, EDGE, 0.22)
    attempts.backed_out_along(EDGE, True, 0.22)
    assert _looked(attempts, EDGE, 0.21), "one futile back-out may be bad luck"
    attempts.backed_out_along(EDGE, True, 0.21)
    assert not _looked(attempts, EDGE, 0.23), "two futile back-outs: give it up"
    assert attempts.avoid() == set(), "a futile back-out is no refusal: routes may use it"


def test_a_back_out_that_brought_the_robot_nearer_is_not_futile() -> None:
    attempts = Attempts()
    for past in (0.3, 0.2):  # each 0.1 cells nearer its centre than the last
        attempts.backed_out_along(EDGE, True, past + 0.1)
        assert _looked(attempts, EDGE, past), f"nearer by 0.1 cells at {past}"
    assert attempts.futile == {}


def test_a_back_out_is_judged_only_by_the_look_right_after_it() -> None:
    attempts = Attempts()
    attempts.backed_out_along(EDGE, True, 0.22)
    assert _looked(attempts, OTHER, 0.22), "another edge: nothing to judge"
    attempts.judge_back_out(EDGE, 0.22)
    assert attempts.futile == {}, "already judged, by the look after it"
    attempts.backed_out_along(EDGE, True, 0.22)
    assert _looked(attempts, EDGE, 0.22)
    assert attempts.futile == {EDGE: 1}, "only the back-out judged right after it counts"


def test_a_back_out_refused_twice_is_given_up() -> None:
    attempts = Attempts()
    attempts.backed_out_along(EDGE, False, 0.22)
    attempts.backed_out_along(EDGE, False, 0.22)
    assert not attempts.worth_backing_out(EDGE)
    assert attempts.avoid() == {EDGE}


def test_with_no_way_round_a_step_aside_is_followed_by_the_refused_move_again() -> None:
    """A one-cell corridor, (3, 1) - (4, 1) - (5, 1), the target north of it: the move north
    from (4, 1), refused twice, has no way round. The robot steps aside south and back, and
    then tries north again; 0.28.0 stepped back and forth between (4, 1) and (5, 1) until its
    corrections ran out."""
    free = {(1, 1), (2, 1), (3, 1), (4, 1), (5, 1)}
    attempts = Attempts()
    north = ((4, 1), Direction.N)
    for _ in range(2):
        assert attempts.first_step((4, 1), (1, 1), free) is Direction.N
        attempts.refuse(north)
    assert attempts.first_step((4, 1), (1, 1), free) is Direction.S, "no way round: step aside"
    assert attempts.first_step((5, 1), (1, 1), free) is Direction.N, "and come back"
    assert attempts.avoid() == set(), "the refusals are forgotten after the step aside"
    assert attempts.first_step((4, 1), (1, 1), free) is Direction.N, "then try north again"


def test_a_refused_move_with_a_way_round_is_routed_round_and_not_forgotten() -> None:
    free = {(0, 0), (0, 1), (1, 0), (1, 1)}
    attempts = Attempts()
    east = ((0, 0), Direction.E)
    attempts.refuse(east)
    attempts.refuse(east)
    assert attempts.first_step((0, 0), (0, 1), free) is Direction.S, "round by (1, 0)"
    assert attempts.first_step((1, 0), (0, 1), free) is Direction.E
    assert attempts.avoid() == {east}, "no step aside: the refusal stands"


READINGS = Readings((20, 8, 200, 10), (False, False, True, False), (30, 35, 28),
                    (False, False, False), False, Direction.N)  # fmt: skip


def test_a_move_answered_moved_that_left_the_robot_where_it_was_counts_as_refused() -> None:
    attempts = Attempts()
    attempts.moved = (EDGE, READINGS, 3, 0)
    judged = attempts.judge_move((4, 4))
    assert judged == (EDGE, READINGS, 3, 0), "seen in the cell it left: it went nowhere"
    assert attempts.moved is None, "a move is judged once, by the look right after it"
    assert attempts.judge_move((4, 4)) is None, "no move since: nothing to judge"
    attempts.moved = (EDGE, READINGS, 0, 0)
    assert attempts.judge_move((4, 4)) is not None
    assert attempts.avoid() == {EDGE}, "twice nowhere along an edge: routes go round it"


def test_a_move_answered_moved_and_seen_elsewhere_went() -> None:
    attempts = Attempts()
    for seen in ((4, 3), None):  # in the cell it was sent to, or in no cell
        attempts.moved = (EDGE, READINGS, 0, 0)
        assert attempts.judge_move(seen) is None, f"seen in {seen}: not nowhere"
    assert attempts.refused == {}, "a move that went is no refusal"
