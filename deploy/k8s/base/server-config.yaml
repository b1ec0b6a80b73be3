# Flags of uavrecon-server, read by the Deployment as environment variables and passed as
# arguments. The server binds 0.0.0.0 in the pod (its default, 127.0.0.1, would be unreachable
# from the Service), which it allows only with --auth-tokens (the Deployment gives them); the
# ports must stay those of the container's ports and probes.
apiVersion: v1
kind: ConfigMap
metadata:
  name: uavrecon-server-config
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: server
data:
  GRPC_ADDRESS: "0.0.0.0:50051"
  HTTP_ADDRESS: "0.0.0.0:8080"
  DATA_DIR: /var/lib/uavrecon
  WEB_DIR: /usr/local/share/uavrecon/web
  # Missions run at once; each takes about one core while it flies.
  WORKERS: "2"
  QUEUE_CAPACITY: "64"
  # Below the pod's terminationGracePeriodSeconds, so running missions are recorded CANCELLED
  # by the server itself before the kubelet's SIGKILL.
  GRACE_PERIOD_S: "30"
