"""The post-closure verdict (thesis chapter 5's setting): after step 5 the hand has closed on the
real object, so the metrics of that grasp are known before the arm lifts. A model trained on
those metrics (``graspq train --source try``) predicts whether lifting will hold; a try predicted
below a threshold is released instead of lifted, which saves the robot the lift, the hold and
the place.

:func:`post_closure_features` turns a try's record into the model's input; :class:`PostClosureGate`
is the ``after_close`` hook of :func:`graspq_core.execution.protocol.run_protocol`.
"""

import math

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError


def post_closure_features(record):
    """dict feature -> value of a try after step 5: the closed grasp's raw metrics, its force
    closure and the context (object mass kg, volume m^3, gravity direction in the object frame).

    Parameters
    ----------
    record : types.ExperimentalGrasp, filled in up to step 5 (contacts, metrics, gravity)
    """
    features = {name: float(record.metrics.get(name, math.nan)) for name in METRIC_NAMES}
    features['force_closure'] = bool(record.force_closure)
    features.update({'object_mass': float(record.object_mass),
                     'object_volume': float(record.object_volume),
                     'gravity_x': float(record.gravity[0]), 'gravity_y': float(record.gravity[1]),
                     'gravity_z': float(record.gravity[2])})
    return features


class PostClosureGate:
    """``after_close`` hook: predict success after step 5 and abort below ``threshold``.

    Parameters
    ----------
    predictor : fitted GraspSuccessPredictor (trained on executed grasps, ``source='try'``)
    threshold : float in [0, 1]; 0 never aborts (the prediction is still made and kept)

    Attributes
    ----------
    last : dict or None, the last prediction (``success_probability``, ``label``,
        ``probabilities``), e.g. for the action's feedback and result
    """

    def __init__(self, predictor, threshold=0.0):
        self.predictor = predictor
        self.threshold = threshold
        self.last = None

    def __call__(self, record):
        if not 0.0 <= self.threshold <= 1.0:
            raise InputError(f'post-closure threshold must be in [0, 1], got {self.threshold}')
        self.last = None
        if not record.contacts:   # step 5 found no contact: the try fails anyway
            return False
        self.last = self.predictor.predict_grasps(post_closure_features(record))[0]
        return self.last['success_probability'] < self.threshold
