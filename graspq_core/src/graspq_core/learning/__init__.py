"""Success prediction from grasp metrics (thesis chapter 5): datasets, labels, splits, the seven
classifiers, the Robust / Fragile / Futile two-step predictor, evaluation, model files, reports.

The main entry points are :class:`GraspSuccessPredictor`, :func:`load_model`, :func:`save_model`,
:func:`default_model_path` and :func:`load_default_predictor`.
"""

from graspq_core.learning.datasets import SIGNALS, load_tries, prepare
from graspq_core.constants import CLASSES, FRAGILE, FUTILE, ROBUST
from graspq_core.learning.persistence import (default_model_path, load_default_predictor,
                                              load_model, save_model)
from graspq_core.learning.predictor import GraspSuccessPredictor

__all__ = ['CLASSES', 'FRAGILE', 'FUTILE', 'GraspSuccessPredictor', 'ROBUST', 'SIGNALS',
           'default_model_path', 'load_default_predictor', 'load_model', 'load_tries', 'prepare',
           'save_model']
