"""The facts every graspq module shares, defined once.

Metric names (thesis Table 2.2) and the seven independent ones (Table 5.1), try scores and grasp
classes (the numbers of ``graspq_msgs/GraspOutcome`` and ``GraspClass``), protocol steps
(``graspq_msgs/ProtocolStep``), the metrics' default friction and cone size, and the format of
cluster, group and try ids (docs/contracts.md). Importing this module imports nothing else.
"""

#: The ten quality metrics, in the order of every metric array in graspq (thesis Table 2.2).
METRIC_NAMES = ('QA1', 'QA2', 'QA3', 'QB1', 'QB2', 'QB3', 'QC1', 'QC2', 'QD1', 'QD2')
#: The seven metrics left after dropping the correlated ones (thesis 4.4, Table 5.1): the QM signal.
INDEPENDENT_METRICS = ('QA1', 'QB1', 'QB2', 'QB3', 'QC2', 'QD1', 'QD2')

#: Coulomb friction coefficient of the metrics (thesis 4.5, 5.4.1): mu = 0.4.
FRICTION = 0.4
#: Edges of each linearised friction cone in the wrench space.
CONE_EDGES = 8
#: The ranges the metrics accept (docs/reliability.md): 3 edges are the fewest that span a cone,
#: 32 bound the wrench hull's time; mu above 10 has no pair of real materials.
MAX_CONE_EDGES = 32
MAX_FRICTION = 10.0

#: Scores of a try, in graspq_msgs/GraspOutcome order; UNKNOWN = Not valid (thesis 5.5.2).
SUCCESS, FAIL, UNKNOWN = 'SUCCESS', 'FAIL', 'UNKNOWN'
SCORES = (UNKNOWN, SUCCESS, FAIL)
#: Scores that carry an outcome.
VALID_SCORES = (SUCCESS, FAIL)

#: Robust / Fragile / Futile (thesis 5.6); CLASSES orders every three-class probability array.
ROBUST, FRAGILE, FUTILE = 'ROBUST', 'FRAGILE', 'FUTILE'
CLASSES = (ROBUST, FRAGILE, FUTILE)
#: The classes of graspq_msgs/GraspClass; UNLABELED = no valid try (written '' in try tables).
UNLABELED = 'UNLABELED'
GRASP_CLASSES = (UNLABELED, ROBUST, FRAGILE, FUTILE)

#: Protocol steps (thesis 5.5.2), the numbers of graspq_msgs/ProtocolStep.
#: DISTURB (optional, ``protocol.disturbance``) runs between HOLD and PLACE.
PROTOCOL_STEPS = ('NONE', 'INITIAL_POSE', 'ESTIMATE_POSE', 'CHECK_FEASIBLE', 'APPROACH', 'CLOSE',
                  'LIFT', 'HOLD', 'PLACE', 'OPEN', 'RETURN', 'DISTURB')


def cluster_id(candidate_id, orientation_id, variant):
    """The id of a cluster (thesis 5.5.1): one candidate under one gravity vector and weight.

    >>> cluster_id('948df8c1-015753', 0, 'light')
    '948df8c1-015753/o0/light'
    """
    return f'{candidate_id}/o{int(orientation_id)}/{variant}'


def group_id(candidate_id):
    """The id of a group (thesis 5.6): every try of one candidate, over weights and gravity."""
    return str(candidate_id)


def try_id(cluster, try_index):
    """The id of try ``try_index`` of cluster ``cluster``."""
    return f'{cluster}/t{int(try_index)}'

#: the candidate samplers (graspq_core.candidates): ``table`` (an object resting on a support, the
#: default) and ``thesis`` (the thesis's approach rays, section 3.4)
SAMPLERS = ('table', 'thesis')

#: what a closure tells beyond the ten metrics (graspq_core.closure.features), in column order
CLOSURE_FEATURES = ('n_contacts', 'n_fingers', 'palm_contacts', 'proximal_contacts',
                    'distal_contacts', 'contact_spread', 'contact_height', 'approach_gravity',
                    'palm_distance', 'closing_fraction')

#: how a test split is held out (graspq_core.learning.splits.SPLITS, spelled here so that the
#: ``graspq`` parser names them without importing scikit-learn)
SPLITS = ('random', 'clusters', 'groups', 'objects', 'hand')
#: the weights of every built-in object (graspq_core.objects.library.VARIANTS, spelled here so
#: that the parser names them without importing trimesh)
VARIANTS = ('light', 'heavy')
