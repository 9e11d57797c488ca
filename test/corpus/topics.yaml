# Bad messages published on the suite's topics. A topic cannot answer, so the test checks that
# every node survives and that the good requests still get the reference answers afterwards.
- {id: topic/candidates-nan, topic: candidates, base: candidates,
   set: {candidates.0.hand_pose.pose.position.x: .nan, candidates.1.hand: /etc}}
- {id: topic/candidates-unknown-object, topic: candidates, base: candidates,
   set: {candidates.0.object_id: no_such_object}}
- {id: topic/candidates-too-many, topic: candidates, base: candidates,
   repeat: {candidates: 2001}}
- {id: topic/evaluations-1e308, topic: evaluations, base: evaluations,
   set: {evaluations.0.metrics.qa1: 1.0e+308, evaluations.1.metrics.qb1: .inf}}
- {id: topic/experiments-nan, topic: experiments, base: experiment,
   set: {true_object_pose.pose.position.x: .nan}}
- {id: topic/experiments-hand-etc, topic: experiments, base: experiment, set: {hand: /etc}}
- {id: topic/experiments-evaluated-1e308, topic: experiments/evaluated, base: experiment,
   set: {metrics.qa1: 1.0e+308, object_mass: -1.0}}
- {id: topic/object-pose-nonsense, topic: object_pose, base: pose,
   set: {header.frame_id: nonsense, pose.position.x: 1.0e+308}}
- {id: topic/ground-truth-nan, topic: sim/object_pose_true, base: pose,
   set: {pose.position.x: .nan}}
