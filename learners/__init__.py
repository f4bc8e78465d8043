"""Tabular reinforcement learners; they know nothing of mazes, robots or I/O."""

from learners.base import Learner, TabularLearner
from learners.dyna import Dyna
from learners.environmental import EnvironmentalInformation
from learners.fast_q_lambda import FastQLambda
from learners.peng_q_lambda import PengQLambda
from learners.q_learning import QLearning
from learners.registry import LEARNERS, UnknownLearnerError, learner_names, make_learner
from learners.schedule import EpsilonSchedule
from learners.watkins_q_lambda import WatkinsQLambda

__all__ = [
    "LEARNERS",
    "Dyna",
    "EnvironmentalInformation",
    "EpsilonSchedule",
    "FastQLambda",
    "Learner",
    "PengQLambda",
    "QLearning",
    "TabularLearner",
    "UnknownLearnerError",
    "WatkinsQLambda",
    "learner_names",
    "make_learner",
]
