graph: edges
scheduler: { threads: 2, max_in_flight: 4 }
nodes:
  - id: src
    type: test_source
    params: { frames: 5, width: 16, height: 8 }
    max_in_flight: 2
  - id: a
    type: identity
    inputs: { in: { from: src.image, overflow: drop_oldest, capacity: 1 } }
  - id: b
    type: identity
    inputs: { in: a.out@prev }
  - id: log
    type: jsonl_writer
    inputs: { in: b.out }
    params: { path: "x/log.jsonl" }
