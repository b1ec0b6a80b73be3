# The step after the sweep Job: loads its result folders into the server over gRPC (mission id
# = folder name, labels from labels.json, so `uavrecon sweep report <sweep-id>` sees them).
# Created suspended; resume it when the sweep Job has ended (docs/deploy.md, Kubernetes):
#   kubectl -n NS patch job uavrecon-sweep-import --type=merge -p '{"spec":{"suspend":false}}'
# It imports the folders that exist, names the missing ones, and fails if any is missing.
apiVersion: batch/v1
kind: Job
metadata:
  name: uavrecon-sweep-import
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: sweep-import
spec:
  suspend: true
  backoffLimit: 3
  template:
    metadata:
      labels:
        app.kubernetes.io/name: uavrecon
        app.kubernetes.io/component: sweep-import
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: import
          image: uavrecon:latest
          imagePullPolicy: IfNotPresent
          command: [/bin/sh, -c]
          args:
            - |
              set -eu
              server="$UAVRECON_SERVER"
              tries=0
              until /usr/local/bin/uavrecon health --server "$server"; do
                tries=$((tries + 1)); [ "$tries" -lt 60 ] || exit 1; sleep 5
              done
              n=$(/usr/local/bin/uavrecon sweep count /sweeps/sweep.json)
              missing=0
              set --
              i=0
              while [ "$i" -lt "$n" ]; do
                dir=/results/$(printf '%s-%03d' "$SWEEP_ID" "$i")
                if [ -f "$dir/summary.json" ]; then set -- "$@" "$dir"
                else echo "missing result folder $dir" >&2; missing=$((missing + 1)); fi
                i=$((i + 1))
              done
              if [ "$#" -gt 0 ]; then /usr/local/bin/uavrecon import "$@" --server "$server"; fi
              echo "imported $# of $n result folders of sweep $SWEEP_ID"
              [ "$missing" -eq 0 ]
          env:
            - name: UAVRECON_SERVER
              value: uavrecon:50051
            # A `full` token of the server's tokens file (import changes state), and the CA
            # of its certificate, which must name the Service `uavrecon`.
            - name: UAVRECON_TOKEN
              valueFrom:
                secretKeyRef:
                  name: uavrecon-auth
                  key: import-token
            - name: UAVRECON_TLS_CA
              value: /etc/uavrecon/tls/ca.crt
            - name: SWEEP_ID
              valueFrom:
                configMapKeyRef:
                  name: uavrecon-sweep
                  key: sweep-id
          resources:
            requests:
              cpu: 100m
              memory: 256Mi
            limits:
              cpu: "1"
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: sweep
              mountPath: /sweeps
              readOnly: true
            - name: results
              mountPath: /results
              readOnly: true
            - name: tls
              mountPath: /etc/uavrecon/tls
              readOnly: true
      volumes:
        - name: sweep
          configMap:
            name: uavrecon-sweep
        - name: results
          persistentVolumeClaim:
            claimName: uavrecon-results
        - name: tls
          secret:
            secretName: uavrecon-tls
            items:
              - key: ca.crt
                path: ca.crt
