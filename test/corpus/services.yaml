# Bad requests to the four services of the suite. Each case edits the service's good request
# (test_corpus.py: GOOD) at dotted paths (`set`), or replicates a list element (`repeat`), and
# must be answered with success = false and one line matching `expect` (a regular expression).
# `same_as`: the message must equal that case's message (the reply reveals nothing about which
# of two paths exists). After every case the good request must still get the reference answer.
# ${name} is a fixture of corpus/fixtures.py.

# --- rank_grasps ---------------------------------------------------------------------------------
- {id: rank/seed-negative, service: rank_grasps, set: {seed: -1}, expect: seed must be in}
- {id: rank/seed-int64-min, service: rank_grasps, set: {seed: -9223372036854775808},
   expect: seed must be in}
- {id: rank/max-grasps-zero, service: rank_grasps, set: {max_grasps: 0}, expect: max_grasps}
- {id: rank/max-grasps-cap, service: rank_grasps, set: {max_grasps: 1000000}, expect: cap is 2000}
- {id: rank/max-candidates-1e6, service: rank_grasps, set: {max_candidates: 1000000},
   expect: max_candidates is 1000000, the cap is 2000}
- {id: rank/max-candidates-over-cap, service: rank_grasps, set: {max_candidates: 2001},
   expect: the cap is 2000}
- {id: rank/min-p-nan, service: rank_grasps, set: {min_success_probability: .nan},
   expect: min_success_probability must be a finite}
- {id: rank/min-p-negative, service: rank_grasps, set: {min_success_probability: -0.1},
   expect: min_success_probability}
- {id: rank/min-p-above-one, service: rank_grasps, set: {min_success_probability: 1.5},
   expect: min_success_probability}
- {id: rank/min-p-inf, service: rank_grasps, set: {min_success_probability: .inf},
   expect: min_success_probability}
- {id: rank/object-unknown, service: rank_grasps, set: {object_id: no_such_object},
   expect: unknown object 'no_such_object'}
- {id: rank/object-empty, service: rank_grasps, set: {object_id: ''}, expect: required}
- {id: rank/hand-empty, service: rank_grasps, set: {hand: ''}, expect: required}
- {id: rank/hand-unknown, service: rank_grasps, set: {hand: no_such_hand},
   expect: unknown hand 'no_such_hand'}
- {id: rank/hand-etc, service: rank_grasps, set: {hand: /etc}, expect: "unknown hand '/etc'"}
- {id: rank/hand-outside-folder, service: rank_grasps, set: {hand: '${outside_hand}'},
   expect: unknown hand}
- {id: rank/hand-missing-folder, service: rank_grasps, set: {hand: '${missing}'},
   expect: unknown hand}
- {id: rank/hand-symlink-out, service: rank_grasps, set: {hand: link_to_outside_hand},
   expect: unknown hand}
- {id: rank/hand-dotdot, service: rank_grasps, set: {hand: ../../../../etc}, expect: unknown hand}
- {id: rank/hand-yaml-list, service: rank_grasps, set: {hand: hand_list},
   expect: 'hand_list/hand.yaml: must be a YAML mapping, not a list'}
- {id: rank/hand-urdf-escape, service: rank_grasps, set: {hand: hand_urdf_escape},
   expect: urdf must name a file inside the hand folder}
- {id: rank/hand-bad-urdf, service: rank_grasps, set: {hand: hand_bad_urdf},
   expect: cannot read URDF}
- {id: rank/hand-yaml-not-utf8, service: rank_grasps, set: {hand: hand_not_utf8},
   expect: not UTF-8}
- {id: rank/hand-palm-string, service: rank_grasps, set: {hand: hand_palm_string},
   expect: palm_offset must be a number}
- {id: rank/hand-palm-nan, service: rank_grasps, set: {hand: hand_nan_palm},
   expect: palm_offset must be a number}
- {id: rank/hand-no-closing, service: rank_grasps, set: {hand: hand_no_closing},
   expect: lacks the key 'closing'}
- {id: rank/hand-preshape-joint, service: rank_grasps, set: {hand: hand_bad_preshape},
   expect: preshape names unknown joints}
- {id: rank/object-etc-passwd, service: rank_grasps, set: {object_id: /etc/passwd},
   expect: unknown object}
- {id: rank/object-dotdot, service: rank_grasps, set: {object_id: ../../../etc/passwd},
   expect: unknown object}
- {id: rank/object-outside-mesh, service: rank_grasps, set: {object_id: '${outside_mesh}'},
   expect: unknown object}
- {id: rank/object-garbage-mesh, service: rank_grasps, set: {object_id: mesh_garbage.obj},
   expect: not an OBJ mesh}
- {id: rank/object-long, service: rank_grasps, set: {object_id: "${long_name}"},
   expect: longer than 256}
- {id: rank/object-control-chars, service: rank_grasps, set: {object_id: "box\u0001"},
   expect: control characters}
- {id: rank/pose-nan, service: rank_grasps, set: {object_pose.pose.position.x: .nan},
   expect: NaN}
- {id: rank/pose-inf, service: rank_grasps, set: {object_pose.pose.position.z: -.inf},
   expect: NaN or infinite}
- {id: rank/pose-1e308, service: rank_grasps, set: {object_pose.pose.position.x: 1.0e+308},
   expect: outside the workspace}
- {id: rank/pose-outside-workspace, service: rank_grasps, set: {object_pose.pose.position.x: 5.0},
   expect: outside the workspace}
- {id: rank/pose-quaternion-norm, service: rank_grasps, set: {object_pose.pose.orientation.w: 3.0},
   expect: not normalised}
- {id: rank/pose-quaternion-zero, service: rank_grasps, set: {object_pose.pose.orientation.w: 0.0},
   expect: not normalised}
- {id: rank/pose-frame-nonsense, service: rank_grasps, set: {object_pose.header.frame_id: nonsense},
   expect: "unknown frame 'nonsense'"}
- {id: rank/pose-frame-object, service: rank_grasps, set: {object_pose.header.frame_id: object},
   expect: unknown frame}

# --- generate_candidates -------------------------------------------------------------------------
- {id: generate/seed-negative, service: generate_candidates, set: {seed: -1},
   expect: seed must be in}
- {id: generate/max-candidates-1e6, service: generate_candidates, set: {max_candidates: 1000000},
   expect: the cap is 2000}
- {id: generate/hand-yaml-list, service: generate_candidates, set: {hand: hand_list},
   expect: must be a YAML mapping}
- {id: generate/hand-etc, service: generate_candidates, set: {hand: /etc}, expect: unknown hand}
- {id: generate/hand-outside, service: generate_candidates, set: {hand: '${outside_hand}'},
   expect: unknown hand, same_as: generate/hand-missing}
- {id: generate/hand-missing, service: generate_candidates, set: {hand: '${missing}'},
   expect: unknown hand}
- {id: generate/object-etc, service: generate_candidates, set: {object_id: /etc/hostname},
   expect: unknown object}
- {id: generate/object-outside, service: generate_candidates, set: {object_id: '${outside_mesh}'},
   expect: unknown object, same_as: generate/object-missing}
- {id: generate/object-missing, service: generate_candidates,
   set: {object_id: '${missing}.obj'}, expect: unknown object}
- {id: generate/mesh-garbage, service: generate_candidates, set: {object_id: mesh_garbage.obj},
   expect: not an OBJ mesh}
- {id: generate/mesh-tiny-stl, service: generate_candidates, set: {object_id: mesh_tiny.stl},
   expect: not an STL mesh}
- {id: generate/pose-frame-nonsense, service: generate_candidates,
   set: {object_pose.header.frame_id: nonsense}, expect: unknown frame}
- {id: generate/pose-1e308, service: generate_candidates,
   set: {object_pose.header.frame_id: world, object_pose.pose.orientation.w: 1.0,
         object_pose.pose.position.y: 1.0e+308}, expect: outside the workspace}
- {id: generate/pose-nan-quaternion, service: generate_candidates,
   set: {object_pose.header.frame_id: world, object_pose.pose.orientation.x: .nan},
   expect: NaN}

# --- evaluate_grasps -----------------------------------------------------------------------------
- {id: evaluate/no-candidates, service: evaluate_grasps, set: {candidates: []},
   expect: no candidates}
- {id: evaluate/pose-nan, service: evaluate_grasps,
   set: {candidates.0.hand_pose.pose.position.x: .nan}, expect: 'candidates\[0\].*NaN'}
- {id: evaluate/pose-nan-last, service: evaluate_grasps,
   set: {candidates.3.hand_pose.pose.orientation.z: .nan}, expect: 'candidates\[3\].*NaN'}
- {id: evaluate/quaternion-norm, service: evaluate_grasps,
   set: {candidates.1.hand_pose.pose.orientation.w: 2.0}, expect: not normalised}
- {id: evaluate/frame-world, service: evaluate_grasps,
   set: {candidates.0.hand_pose.header.frame_id: world}, expect: must be in the object frame}
- {id: evaluate/pose-far, service: evaluate_grasps,
   set: {candidates.0.hand_pose.pose.position.x: 1.0e+308}, expect: more than 1 m from the object}
- {id: evaluate/empty-id, service: evaluate_grasps, set: {candidates.0.id: ''},
   expect: empty id}
- {id: evaluate/hand-unknown, service: evaluate_grasps, set: {candidates.2.hand: no_such_hand},
   expect: unknown hand}
- {id: evaluate/hand-etc, service: evaluate_grasps, set: {candidates.0.hand: /etc},
   expect: unknown hand}
- {id: evaluate/hand-yaml-list, service: evaluate_grasps, set: {candidates.0.hand: hand_list},
   expect: must be a YAML mapping}
- {id: evaluate/preshape-unknown-joint, service: evaluate_grasps,
   set: {candidates.0.preshape.name.0: no_such_joint}, expect: preshape names joints}
- {id: evaluate/preshape-lengths, service: evaluate_grasps, set: {candidates.0.preshape.position: []},
   expect: names and positions differ}
- {id: evaluate/preshape-nan, service: evaluate_grasps,
   set: {candidates.0.preshape.position.0: .nan}, expect: joint values must be finite}
- {id: evaluate/alpha-inf, service: evaluate_grasps, set: {candidates.0.alpha: .inf},
   expect: alpha must be a finite}
- {id: evaluate/standoff-negative, service: evaluate_grasps, set: {candidates.0.standoff: -1.0},
   expect: standoff}
- {id: evaluate/surface-nan, service: evaluate_grasps,
   set: {candidates.0.surface_normal.x: .nan}, expect: surface_normal must be finite}
- {id: evaluate/other-object, service: evaluate_grasps, set: {candidates.0.object_id: box},
   expect: "is for box, not bottle"}
- {id: evaluate/object-unknown, service: evaluate_grasps, set: {object_id: no_such_object},
   expect: unknown object}
- {id: evaluate/friction-negative, service: evaluate_grasps, set: {friction: -1.0},
   expect: friction}
- {id: evaluate/friction-huge, service: evaluate_grasps, set: {friction: 1.0e+200},
   expect: friction}
- {id: evaluate/friction-nan, service: evaluate_grasps, set: {friction: .nan}, expect: friction}
- {id: evaluate/too-many, service: evaluate_grasps, repeat: {candidates: 2001},
   expect: the cap is 2000}
- {id: evaluate/object-pose-nan, service: evaluate_grasps,
   set: {object_pose.header.frame_id: world, object_pose.pose.position.x: .nan}, expect: NaN}
- {id: evaluate/object-pose-quaternion-zero, service: evaluate_grasps,
   set: {object_pose.header.frame_id: world, object_pose.pose.orientation.w: 0.0},
   expect: not normalised}
- {id: evaluate/object-pose-frame-nonsense, service: evaluate_grasps,
   set: {object_pose.header.frame_id: nonsense}, expect: unknown frame}
- {id: evaluate/object-pose-outside-workspace, service: evaluate_grasps,
   set: {object_pose.header.frame_id: world, object_pose.pose.position.x: 5.0},
   expect: outside the workspace}

# --- predict_grasps ------------------------------------------------------------------------------
- {id: predict/no-evaluations, service: predict_grasps, set: {evaluations: []},
   expect: no evaluations}
- {id: predict/metrics-1e308, service: predict_grasps,
   set: {evaluations.0.metrics.qa1: 1.0e+308, evaluations.0.metrics.qb1: 1.0e+308},
   expect: must be finite and within}
- {id: predict/metrics-inf, service: predict_grasps, set: {evaluations.1.metrics.qc1: .inf},
   expect: QC1 must be finite}
- {id: predict/metrics-all-nan, service: predict_grasps,
   set: {evaluations.0.metrics.qa1: .nan, evaluations.0.metrics.qa2: .nan,
         evaluations.0.metrics.qa3: .nan, evaluations.0.metrics.qb1: .nan,
         evaluations.0.metrics.qb2: .nan, evaluations.0.metrics.qb3: .nan,
         evaluations.0.metrics.qc1: .nan, evaluations.0.metrics.qc2: .nan,
         evaluations.0.metrics.qd1: .nan, evaluations.0.metrics.qd2: .nan},
   expect: every metric is NaN}
- {id: predict/mass-nan, service: predict_grasps, set: {object_mass: .nan}, expect: object_mass}
- {id: predict/mass-negative, service: predict_grasps, set: {object_mass: -1.0},
   expect: object_mass}
- {id: predict/mass-huge, service: predict_grasps, set: {object_mass: 1.0e+12},
   expect: object_mass}
- {id: predict/volume-negative, service: predict_grasps, set: {object_volume: -0.001},
   expect: object_volume}
- {id: predict/volume-inf, service: predict_grasps, set: {object_volume: .inf},
   expect: object_volume}
- {id: predict/gravity-nan, service: predict_grasps, set: {gravity.z: .nan}, expect: gravity}
- {id: predict/gravity-huge, service: predict_grasps, set: {gravity.x: 1.0e+10}, expect: gravity}
- {id: predict/too-many, service: predict_grasps, repeat: {evaluations: 2001},
   expect: the cap is 2000}
- {id: predict/too-many-contacts, service: predict_grasps, repeat: {evaluations.0.contacts: 10001},
   expect: more than 10000 contacts}
- {id: evaluate/same-id-twice, service: evaluate_grasps, set: {candidates.2.id: '${first_id}'},
   expect: "candidates\\[2\\] has the id .* of candidates\\[0\\]: ids name one candidate each"}
- {id: evaluate/preshape-joint-twice, service: evaluate_grasps,
   set: {candidates.0.preshape.name.0: f1_med_joint, candidates.0.preshape.name.1: f1_med_joint},
   expect: names joint 'f1_med_joint' twice}
