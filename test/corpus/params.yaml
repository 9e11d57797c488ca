# Runtime parameter changes a peer may try: the model must be a directory in the data folders and
# load; every other parameter is read-only. Each is refused with a reason matching `expect`; the
# good requests must still get the reference answers (the old model stays).
- {id: param/model-outside, node: success_predictor, set: {model: '${outside_model}'},
   expect: "refused: a model must be a directory", same_as: param/model-missing}
- {id: param/model-missing, node: success_predictor, set: {model: '${missing}'},
   expect: "refused: a model must be a directory"}
- {id: param/model-etc, node: success_predictor, set: {model: /etc}, expect: refused}
- {id: param/model-dotdot, node: success_predictor, set: {model: ../../../../etc},
   expect: refused}
- {id: param/model-empty-dir, node: success_predictor, set: {model: model_empty}, expect: model_empty}
- {id: param/model-bad-card, node: success_predictor, set: {model: model_bad_card},
   expect: not a graspq model card}
- {id: param/model-card-not-json, node: success_predictor, set: {model: model_card_not_json},
   expect: model_card_not_json}
- {id: param/model-not-a-string, node: success_predictor, set: {model: 5},
   expect: '.'}
- {id: param/data-dirs-read-only, node: success_predictor, set: {data_dirs: ['/']},
   expect: read-only}
- {id: param/generator-cap-read-only, node: candidate_generator, set: {max_candidates_limit: 1000000},
   expect: read-only}
- {id: param/evaluator-friction-read-only, node: metric_evaluator, set: {friction: 1.0e+200},
   expect: read-only}
- {id: param/executor-bag-dir-read-only, node: grasp_executor, set: {bag_dir: /etc},
   expect: read-only}
- {id: param/ranker-timeout-read-only, node: grasp_ranker, set: {stage_timeout: 0.001},
   expect: read-only}
- {id: param/ranker-use-sim-time-read-only, node: grasp_ranker, set: {use_sim_time: true},
   expect: use_sim_time is read-only at run time}
- {id: param/predictor-use-sim-time-read-only, node: success_predictor, set: {use_sim_time: true},
   expect: use_sim_time is read-only at run time}
- {id: param/executor-undeclared, node: grasp_executor, set: {no_such_parameter: 1},
   expect: '.'}
