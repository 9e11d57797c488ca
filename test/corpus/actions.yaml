# Bad ExecuteGrasp goals: each edits the good goal (a top-down grasp of the box, one try) and must
# be aborted with success = false and one line matching `expect`; the good goal must then still
# succeed (the executor is not disabled by a bad goal).
- {id: execute/unknown-candidate, set: {candidate.id: never-generated,
   candidate.hand_pose.header.frame_id: ''}, expect: unknown candidate}
- {id: execute/hand-unknown, set: {candidate.hand: no_such_hand}, expect: unknown hand}
- {id: execute/object-unknown, set: {candidate.object_id: no_such_object},
   expect: unknown object}
- {id: execute/hand-etc, set: {candidate.hand: /etc}, expect: unknown hand}
- {id: execute/hand-yaml-list, set: {candidate.hand: hand_list}, expect: must be a YAML mapping}
- {id: execute/object-garbage-mesh, set: {candidate.object_id: mesh_garbage.obj},
   expect: not an OBJ mesh}
- {id: execute/max-tries-1000, set: {max_tries: 1000}, expect: at most 20 tries per goal}
- {id: execute/min-tries-1000, set: {min_tries: 1000, max_tries: 3}, expect: at most 20 tries}
- {id: execute/min-over-max, set: {min_tries: 5, max_tries: 3}, expect: min_valid <= max_valid}
- {id: execute/variant-unknown, set: {variant: medium}, expect: variant must be}
- {id: execute/pose-nan, set: {candidate.hand_pose.pose.position.x: .nan}, expect: NaN}
- {id: execute/pose-far, set: {candidate.hand_pose.pose.position.z: 1.0e+308},
   expect: more than 1 m}
- {id: execute/quaternion-norm, set: {candidate.hand_pose.pose.orientation.w: 5.0},
   expect: not normalised}
- {id: execute/frame-world, set: {candidate.hand_pose.header.frame_id: world},
   expect: object frame}
- {id: execute/preshape-joint, set: {candidate.preshape.name.0: no_such_joint},
   expect: preshape names joints}
