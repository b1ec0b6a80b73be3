# Result folders of the sweep Jobs, written by many pods at once on any node and read by the
# import Job: ReadWriteMany (NFS, CephFS, ...). Each pod writes only its own folder
# <sweep-id>-<index>/, so the volume needs no locking.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: uavrecon-results
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: sweep
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 50Gi
