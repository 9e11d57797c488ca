# Bad input to the graspq command: each must exit 2 with one line on stderr, `graspq CMD: error:
# ...` matching `expect`, and no traceback. `stdin`: a fixture fed on standard input.
- {id: cli/metrics-401-digit-integer, argv: [metrics, --input, '${json_401_digits}'],
   expect: must be 3 finite numbers}
- {id: cli/metrics-5000-digit-integer, argv: [metrics, --input, '${json_5000_digits}'],
   expect: a number has too many digits}
- {id: cli/metrics-brackets, argv: [metrics], stdin: '${json_brackets}',
   expect: nested too deeply}
- {id: cli/metrics-braces, argv: [metrics, --input, '${json_braces}'], expect: nested too deeply}
- {id: cli/metrics-not-utf8, argv: [metrics, --input, '${json_not_utf8}'], expect: not UTF-8}
- {id: cli/metrics-string-coordinate, argv: [metrics, --input, '${json_string_coord}'],
   expect: must be numbers}
- {id: cli/metrics-bool-coordinate, argv: [metrics, --input, '${json_bool_coord}'],
   expect: must be numbers}
- {id: cli/metrics-null-coordinate, argv: [metrics, --input, '${json_null_coord}'],
   expect: must be numbers}
- {id: cli/metrics-cone-edges-1e7, argv: [metrics, --input, '${json_cone_edges}'],
   expect: cone_edges must be in}
- {id: cli/metrics-cone-edges-256, argv: [metrics, --input, '${json_cone_256}'],
   expect: cone_edges must be in}
- {id: cli/metrics-friction-1e200, argv: [metrics, --input, '${json_friction}'],
   expect: friction must be <=}
- {id: cli/metrics-friction-string, argv: [metrics, --input, '${json_friction_string}'],
   expect: friction must be a number}
- {id: cli/metrics-coordinate-1e300, argv: [metrics, --input, '${json_big_point}'],
   expect: out of range}
- {id: cli/metrics-nan, argv: [metrics, --input, '${json_nan}'], expect: not finite}
- {id: cli/metrics-100001-contacts, argv: [metrics, --input, '${json_contacts}'],
   expect: at most 10000 contacts}
- {id: cli/metrics-zero-normal, argv: [metrics, --input, '${json_zero_normal}'],
   expect: zero length}
- {id: cli/metrics-top-level-string, argv: [metrics, --input, '${json_string}'],
   expect: must be a JSON object}
- {id: cli/metrics-distance-401-digits, argv: [metrics, --input, '${json_distance_huge}'],
   expect: distance_max is not finite}
- {id: cli/metrics-missing-file, argv: [metrics, --input, '${missing}'], expect: cannot read}
- {id: cli/bag-info-no-metadata, argv: [bag, info, '${bag_no_metadata}'],
   expect: not a rosbag2 bag \(no metadata.yaml\)}
- {id: cli/bag-info-empty-folder, argv: [bag, info, '${bag_empty}'], expect: no metadata.yaml}
- {id: cli/bag-info-metadata-not-utf8, argv: [bag, info, '${bag_metadata_not_utf8}'],
   expect: not UTF-8}
- {id: cli/bag-info-metadata-list, argv: [bag, info, '${bag_metadata_list}'],
   expect: not a rosbag2 metadata file}
- {id: cli/bag-info-file-escape, argv: [bag, info, '${bag_escape}'],
   expect: names a file outside the bag}
- {id: cli/bag-info-garbage-mcap, argv: [bag, info, '${bag_garbage_mcap}'],
   expect: not a readable bag}
- {id: cli/bag-info-truncated, argv: [bag, export, '${bag_truncated}', --out, '${outside}/t.csv'],
   expect: not a readable bag|cannot read|truncated}
- {id: cli/bag-info-missing, argv: [bag, info, '${missing}'], expect: no such bag}
- {id: cli/bag-export-empty-folder, argv: [bag, export, '${bag_empty}', --out, '${outside}/x.csv'],
   expect: no metadata.yaml}
- {id: cli/generate-out-under-a-file, argv: [generate, --object, box, --hand, barrett, --max, '3',
   --out, '${a_file}/sub'], expect: cannot make the folder}
- {id: cli/generate-out-is-a-file, argv: [generate, --object, box, --hand, barrett, --max, '3',
   --out, '${a_file}'], expect: is a file}
- {id: cli/generate-hand-yaml-list, argv: [generate, --object, box, --hand, '${hand_list}',
   --max, '3', --out, '${outside}/gen'], expect: must be a YAML mapping}
- {id: cli/objects-garbage-obj, argv: [objects, show, '${mesh_garbage}', --mass, '0.2'],
   expect: not an OBJ mesh}
- {id: cli/objects-tiny-stl, argv: [objects, show, '${mesh_tiny_stl}', --mass, '0.2'],
   expect: not an STL mesh}
- {id: cli/hands-constants-yaml-list, argv: [hands, constants, '${hand_list}'],
   expect: must be a YAML mapping}
- {id: cli/hands-constants-bad-urdf, argv: [hands, constants, '${hand_bad_urdf}'],
   expect: cannot read URDF}
- {id: cli/score-truncated-row, argv: [score, --model, '${model_bad_card}', --data,
   '${tries_truncated}'], expect: not a graspq model card|truncated}
- {id: cli/score-truncated-row-default-model, argv: [score, --model, '${default_model}', --data,
   '${tries_truncated}'], expect: 'has \d+ fields, the header \d+ \(truncated or malformed row\)'}
- {id: cli/score-not-utf8, argv: [score, --model, '${default_model}', --data, '${tries_not_utf8}'],
   expect: not UTF-8}
- {id: cli/score-missing-data, argv: [score, --model, '${default_model}', --data, '${missing}'],
   expect: no tries.csv}
- {id: cli/score-model-empty, argv: [score, --model, '${model_empty}', --data,
   '${tries_truncated}'], expect: model_empty}
- {id: cli/run-unknown-executable, argv: [run, graspq_nodes, no_such_node],
   expect: "no executable 'no_such_node'"}
- {id: cli/up-unknown-node, argv: [up, --nodes, no_such_node], expect: unknown node}
- {id: cli/up-bad-namespace, argv: [up, --namespace, 'not a namespace'],
   expect: --namespace must look like}
- {id: cli/up-missing-data-dir, argv: [up, --data-dir, '${missing}'], expect: is not a folder}
- {id: cli/generate-negative-seed, argv: [generate, --object, box, --hand, barrett, --seed, '-1'],
   expect: 'argument --seed: must be in \[0, 4294967295\], got -1'}
- {id: cli/relabel-two-cone-edges, argv: [relabel, '${missing}', --out, '${outside}/r',
   --cone-edges, '2'], expect: 'argument --cone-edges: must be in \[3, 32\]'}
- {id: cli/relabel-friction-1e6, argv: [relabel, '${missing}', --out, '${outside}/r', --friction,
   '1e6'], expect: 'argument --friction: must be in \(0, 10\]'}
- {id: cli/rank-no-candidates, argv: [rank, --object, box, --hand, barrett, --candidates, '0'],
   expect: 'argument --candidates: must be in \[1, inf\)'}
- {id: cli/bag-export-listed-twice, argv: [bag, export, '${bag_listed_twice}', --out,
   '${outside}/twice.csv'], expect: 'relative_file_paths lists \./box_barrett_18\.mcap twice'}
- {id: cli/bag-export-out-fifo, argv: [bag, export, '${sample_bag}', --out, '${a_fifo}'],
   expect: 'a_fifo is a FIFO, not a regular file'}
- {id: cli/bag-export-out-symlink, argv: [bag, export, '${sample_bag}', --out, '${a_link}'],
   expect: 'a_link\.csv is a symbolic link, not a regular file'}
- {id: cli/metrics-input-fifo, argv: [metrics, --input, '${a_fifo}'],
   expect: 'a_fifo is a FIFO, not a regular JSON file'}
- {id: cli/bag-info-fifo, argv: [bag, info, '${a_fifo}'], expect: 'is a FIFO, not a regular bag file'}
- {id: cli/bag-export-lists-a-fifo, argv: [bag, export, '${bag_lists_a_fifo}', --out,
   '${outside}/f.csv'], expect: 'box_barrett_18\.mcap is a FIFO, not a regular bag file'}
- {id: cli/objects-fifo-mesh, argv: [objects, show, '${fifo_mesh}', --mass, '0.2'],
   expect: 'fifo_mesh\.obj is a FIFO, not a regular mesh'}
