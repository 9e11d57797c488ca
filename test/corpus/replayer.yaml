# Bags the bag_replayer node is started with: it must exit 2 with one line on stderr (the other
# broken bags of the corpus go through `graspq bag`, cli.yaml: the same reader).
- {id: replayer/no-metadata, bag: '${bag_no_metadata}', expect: no metadata.yaml}
- {id: replayer/garbage-mcap, bag: '${bag_garbage_mcap}', expect: not a readable bag}
- {id: replayer/file-listed-twice, bag: '${bag_listed_twice}', expect: lists .* twice}
- {id: replayer/bag-file-is-a-fifo, bag: '${bag_lists_a_fifo}', expect: is a FIFO, not a regular bag file}
