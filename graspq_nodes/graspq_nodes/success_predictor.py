"""success_predictor: service /graspq/predict_grasps; predicts /graspq/evaluations and re-evaluated
tries (/graspq/experiments/evaluated) onto /graspq/predictions.

The model comes from the ``model`` parameter ('' = the model shipped with graspq_core) and can be
replaced at run time by setting the parameter; a model that does not load is refused with the
reason and the old model stays.
"""

import os
import threading

from graspq_msgs.msg import ExperimentalGrasp, GraspEvaluationArray, GraspPredictionArray
from graspq_msgs.srv import PredictGrasps
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node

from graspq_core.errors import GraspqError
from graspq_core.learning import load_default_predictor, load_model
from graspq_core.ranking import GraspPipeline
from graspq_nodes import conversions as cv
from graspq_nodes.spin import declare, run


def load_predictor(path):
    """(predictor, model_id) from a model directory, or the shipped default for ''."""
    predictor = load_model(path) if path else load_default_predictor()
    card = getattr(predictor, 'card_', {}) or {}
    model_id = card.get('model_id') or card.get('created') or (os.path.basename(path.rstrip('/'))
                                                                if path else 'default')
    return predictor, f'{os.path.basename(path.rstrip("/")) if path else "default"}:{model_id}'


class SuccessPredictor(Node):

    def __init__(self):
        super().__init__('success_predictor')
        path = declare(self, 'model', '', "model directory ('' = the shipped default model)")
        self._lock = threading.Lock()
        self._pending = {}
        self.predictor, self.model_id = load_predictor(path)
        self.get_logger().info(f'model {self.model_id} loaded')
        self.add_on_set_parameters_callback(self._check_model)
        self.add_post_set_parameters_callback(self._apply_model)
        self._pub = self.create_publisher(GraspPredictionArray, '/graspq/predictions', 50)
        group = ReentrantCallbackGroup()
        self.create_service(PredictGrasps, '/graspq/predict_grasps', self._on_predict,
                            callback_group=group)
        self.create_subscription(GraspEvaluationArray, '/graspq/evaluations', self._on_evaluations,
                                 10, callback_group=group)
        self.create_subscription(ExperimentalGrasp, '/graspq/experiments/evaluated',
                                 self._on_experiment, 50, callback_group=group)

    # The on-set callback only validates (it may be rejected later); loading is the validation,
    # so the loaded model is kept aside and swapped in by the post-set callback.
    def _check_model(self, params):
        for p in params:
            if p.name == 'model':
                try:
                    self._pending[p.value] = load_predictor(p.value)
                except GraspqError as exc:
                    self.get_logger().error(f'model refused, keeping {self.model_id}: {exc}')
                    return SetParametersResult(successful=False, reason=str(exc))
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
        return GraspPipeline.predict(predictor, rows), model_id

    def _on_predict(self, request, response):
        if not request.evaluations:
            response.success, response.message = False, 'no evaluations to predict'
            return response
        context = {'object_mass': request.object_mass, 'object_volume': request.object_volume,
                   'gravity_x': request.gravity.x, 'gravity_y': request.gravity.y,
                   'gravity_z': request.gravity.z}
        usable = [i for i, e in enumerate(request.evaluations) if e.closure_status == 0]
        rows = [{**cv.evaluation_features(request.evaluations[i]), **context} for i in usable]
        try:
            predictions, model_id = self.predict_rows(rows)
        except GraspqError as exc:
            response.success, response.message = False, str(exc)
            return response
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
        ok = [e for e in msg.evaluations if e.closure_status == 0]
        if not ok:
            return
        predictions, model_id = self.predict_rows([cv.evaluation_features(e) for e in ok])
        out = GraspPredictionArray(predictions=[
            cv.prediction_to_msg(e.candidate.id, p, model_id) for e, p in zip(ok, predictions)])
        out.header = msg.header
        self._pub.publish(out)

    def _on_experiment(self, msg):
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
    return run(SuccessPredictor, args)


if __name__ == '__main__':
    main()
