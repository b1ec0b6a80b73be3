# completions = `uavrecon sweep count sweep.json` (indices 0..8).
apiVersion: batch/v1
kind: Job
metadata:
  name: uavrecon-sweep
spec:
  completions: 9
  parallelism: 3
