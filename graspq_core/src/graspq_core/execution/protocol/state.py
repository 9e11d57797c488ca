"""The state of one running try and its result."""

from dataclasses import dataclass, field

import numpy as np

from graspq_core.types import ExperimentalGrasp


@dataclass
class TryResult:
    """One try: the experimental grasp plus bookkeeping.

    record : types.ExperimentalGrasp
    sim_time : float, s of the robot's clock the try took
    steps : list of str, the protocol steps run, in order
    cancelled : bool, a cancel request stopped the try early (after releasing the object)
    stream : dict or None, the time series of the try (the fields of
        :class:`graspq_core.bags.TryStream`: tracked_poses, true_object_poses, hand_poses,
        joint_states), sampled at ``protocol.record_rate``
    fault : str, what the robot reported when a :class:`~graspq_core.execution.robot.RobotFault`
        ended the try ('' otherwise)
    """

    record: ExperimentalGrasp
    sim_time: float
    steps: list
    cancelled: bool = False
    stream: dict | None = None
    fault: str = ''


@dataclass
class TryState:
    """What the steps of one try share; each step reads what earlier steps wrote.

    record : the ExperimentalGrasp being filled in
    candidate : candidates.Candidate; orientation_id : int; try_index : int
    rng : numpy Generator of the try's noise
    q_open : (n,) float, the hand's open preshape
    start_clock : float, s, the robot's clock when the try began
    true_pose, estimate : (4, 4) float or None, the object after step 1 / its estimate (step 2)
    grasp, pregrasp : (4, 4) float or None, hand base targets planned in step 3
    q_pre, q_grasp : (7,) float or None, their arm joints
    place_target : (4, 4) float or None, where step 8 puts the object down (grasp pose + 2 cm)
    lift_base_z : float, m, the object's height when the lift began
    holding : bool, the hand has closed on the object and not released it
    decided : bool, the score is known
    steps : list of str, steps entered
    """

    record: ExperimentalGrasp
    candidate: object
    orientation_id: int
    try_index: int
    rng: np.random.Generator
    q_open: np.ndarray
    start_clock: float = 0.0
    true_pose: np.ndarray | None = None
    estimate: np.ndarray | None = None
    grasp: np.ndarray | None = None
    pregrasp: np.ndarray | None = None
    q_pre: np.ndarray | None = None
    q_grasp: np.ndarray | None = None
    place_target: np.ndarray | None = None
    lift_base_z: float = 0.0
    holding: bool = False
    decided: bool = False
    steps: list = field(default_factory=list)
