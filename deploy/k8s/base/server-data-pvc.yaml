# The server's data folder: SQLite in WAL mode and the result files. WAL needs every process on
# one host, so this volume is ReadWriteOnce and the Deployment has one replica, Recreate.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: uavrecon-data
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: server
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 20Gi
