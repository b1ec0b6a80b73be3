# The lab's server node has 4 cores for missions submitted to the server directly.
apiVersion: v1
kind: ConfigMap
metadata:
  name: uavrecon-server-config
data:
  WORKERS: "3"
