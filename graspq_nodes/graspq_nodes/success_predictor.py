"""success_predictor: service predict_grasps; predicts the sets on evaluations and re-evaluated
tries (experiments/evaluated) onto predictions (names relative to the node's namespace).

The model comes from the ``model`` parameter ('' = the model shipped with graspq_core) and can be
replaced at run time by setting the parameter: the model must be a directory in the node's
``data_dirs`` (file policy), and one that is refused or does not load leaves the old model in
place. Requests are checked before prediction: metric values finite (NaN where undefined) and
within range, at least one defined, the context (mass, volume, gravity) physical.
"""

import os
import threading

from graspq_msgs.msg import ExperimentalGrasp, GraspEvaluationArray, GraspPredictionArray
from graspq_msgs.srv import PredictGrasps
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import ReentrantCallbackGroup

from graspq_core.errors import InputError
from graspq_core.learning import load_default_predictor, load_model
from graspq_core.ranking import GraspPipeline
from graspq_nodes import conversions as cv
from graspq_nodes import names, qos
from graspq_nodes import validation as check
from graspq_nodes.guard import GuardedNode, one_line
from graspq_nodes.spin import declare, run


def load_predictor(path):
    """(predictor, model_id) from a model directory, or the shipped default for ''."""
    predictor = load_model(path) if path else load_default_predictor()
    card = getattr(predictor, 'card_', {}) or {}
    model_id = card.get('model_id') or card.get('created') or (os.path.basename(path.rstrip('/'))
                                                                if path else 'default')
    return predictor, f'{os.path.basename(path.rstrip("/")) if path else "default"}:{model_id}'


def load_allowed(policy, path):
    """load_predictor of a path the policy allows; errors name the path as the peer gave it."""
    real = policy.model(path)
    try:
        return load_predictor(real)
    except InputError as exc:
        # the loader's messages name the real path; the peer only learns what it sent
        raise InputError(str(exc).replace(real, path) if real else str(exc)) from None


def predict_rows(predictor, rows):
    """GraspPipeline.predict with the predictor's failures as one-line errors."""
    try:
        return GraspPipeline.predict(predictor, rows)
    except (ValueError, FloatingPointError) as exc:
        raise InputError(f'the model cannot predict these metrics ({one_line(exc)})') from None


class SuccessPredictor(GuardedNode):

    #: the model may be swapped at run time (under the file policy, loaded before it is taken)
    WRITABLE_PARAMETERS = frozenset({'model'})

    def __init__(self):
        super().__init__('success_predictor')
        path = declare(self, 'model', '', "model directory in data_dirs ('' = the shipped model);"
                       ' may be set at run time')
        self._cap = check.declare_cap(self, 'max_evaluations_limit', check.MAX_EVALUATIONS,
                                      'evaluations per request or published set')
        self.policy = check.declare_policy(self)
        self._lock = threading.Lock()
        self._pending = {}
        self.predictor, self.model_id = load_allowed(self.policy, path)
        self.get_logger().info(f'model {self.model_id} loaded')
        self.add_on_set_parameters_callback(self._check_model)
        self.add_post_set_parameters_callback(self._apply_model)
        self._pub = self.create_publisher(GraspPredictionArray, names.PREDICTIONS, qos.RECORDS)
        group = ReentrantCallbackGroup()
        self.guarded_service(PredictGrasps, names.PREDICT_GRASPS, self._on_predict,
                             callback_group=group)
        self.guarded_subscription(GraspEvaluationArray, names.EVALUATIONS, self._on_evaluations,
                                  qos.DEFAULT, callback_group=group)
        self.guarded_subscription(ExperimentalGrasp, names.EXPERIMENTS_EVALUATED,
                                  self._on_experiment, qos.RECORDS, callback_group=group)

    # The on-set callback only validates (it may be rejected later); loading is the validation,
    # so the loaded model is kept aside and swapped in by the post-set callback.
    def _check_model(self, params):
        for p in params:
            if p.name == 'model':
                try:
                    if not isinstance(p.value, str):
                        raise InputError('model must be a string')
                    self._pending[p.value] = load_allowed(self.policy, p.value)
                except Exception as exc:  # noqa: BLE001 - a refused model never stops the node
                    reason = one_line(exc)
                    self.get_logger().error(f'model refused, keeping {self.model_id}: {reason}')
                    return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _apply_model(self, params):
        for p in params:
            if p.name == 'model' and p.value in self._pending:
                with self._lock:
                    self.predictor, self.model_id = self._pending.pop(p.value)
                self.get_logger().info(f'model {self.model_id} loaded')

    def predict_rows(self, rows):
        with self._lock:
            predictor, model_id = self.predictor, self.model_id
        return predict_rows(predictor, rows), model_id

    def _on_predict(self, request, response, work):
        if not request.evaluations:
            raise InputError('no evaluations to predict')
        check.count(len(request.evaluations), self._cap, 'the number of evaluations')
        check.context(request.object_mass, request.object_volume, request.gravity)
        context = {'object_mass': request.object_mass, 'object_volume': request.object_volume,
                   'gravity_x': request.gravity.x, 'gravity_y': request.gravity.y,
                   'gravity_z': request.gravity.z}
        usable = [i for i, e in enumerate(request.evaluations) if e.closure_status == 0]
        for i, e in enumerate(request.evaluations):
            check.contacts(e.contacts, f'evaluations[{i}]')
            if e.closure_status == 0:
                check.metrics(e.metrics, f'evaluations[{i}]')
        rows = [{**cv.evaluation_features(request.evaluations[i]), **context} for i in usable]
        work.check()
        predictions, model_id = self.predict_rows(rows)
        by_index = dict(zip(usable, predictions))
        response.predictions = [
            cv.prediction_to_msg(e.candidate.id, by_index.get(i, {'class': 'UNLABELED'}), model_id)
            for i, e in enumerate(request.evaluations)]
        response.model_id, response.success = model_id, True
        skipped = len(request.evaluations) - len(usable)
        response.message = f'{len(usable)} predicted' + (
            f', {skipped} without a closed grasp left UNLABELED' if skipped else '')
        return response

    def _on_evaluations(self, msg):
        check.count(len(msg.evaluations), self._cap, 'the published evaluation set')
        ok = []
        for e in msg.evaluations:
            if e.closure_status == 0:
                try:
                    check.metrics(e.metrics, f'evaluation {e.candidate.id}')
                    ok.append(e)
                except InputError as exc:
                    self.get_logger().warning(f'skipping: {exc}')
        if not ok:
            return
        predictions, model_id = self.predict_rows([cv.evaluation_features(e) for e in ok])
        out = GraspPredictionArray(predictions=[
            cv.prediction_to_msg(e.candidate.id, p, model_id) for e, p in zip(ok, predictions)])
        out.header = msg.header
        self._pub.publish(out)

    def _on_experiment(self, msg):
        check.metrics(msg.metrics, f'try {msg.try_id}')
        check.context(msg.object_mass, msg.object_volume, msg.gravity)
        raw, _, fc = cv.metrics_from_msg(msg.metrics)
        row = {**raw, 'force_closure': fc, 'object_mass': msg.object_mass,
               'object_volume': msg.object_volume, 'gravity_x': msg.gravity.x,
               'gravity_y': msg.gravity.y, 'gravity_z': msg.gravity.z}
        predictions, model_id = self.predict_rows([row])
        out = GraspPredictionArray(predictions=[cv.prediction_to_msg(msg.try_id, predictions[0],
                                                                     model_id)])
        out.header = msg.header
        self._pub.publish(out)


def main(args=None):
    return run(SuccessPredictor, args, threads=4)


if __name__ == '__main__':
    main()
