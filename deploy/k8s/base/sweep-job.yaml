# A sweep at scale: pod i flies mission i of the sweep embedded (no server) and writes its
# result folder /results/<sweep-id>-<i:03d>/ on the shared volume. The overlay sets
# completions to `uavrecon sweep count` of the sweep file it ships, and the parallelism.
# Needs Kubernetes >= 1.29 (backoffLimitPerIndex, FailIndex).
apiVersion: batch/v1
kind: Job
metadata:
  name: uavrecon-sweep
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: sweep
spec:
  completionMode: Indexed
  completions: 1
  parallelism: 1
  # An index is retried once after a crash or an OOM kill; at most backoffLimit pod failures
  # in all before the Job gives up.
  backoffLimitPerIndex: 1
  backoffLimit: 10
  podFailurePolicy:
    rules:
      # Exit 2: the sweep or a spec is invalid. Every index would fail the same way.
      - action: FailJob
        onExitCodes:
          containerName: run-index
          operator: In
          values: [2]
      # Exit 3: the mission failed (collision, SLAM lost, time limit). Missions are
      # deterministic, so a retry would fail the same way; its result folder is written and
      # is imported like the others. The index is listed in the Job's status.failedIndexes.
      - action: FailIndex
        onExitCodes:
          containerName: run-index
          operator: In
          values: [3]
      # A pod evicted or preempted is not the mission's fault.
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    metadata:
      labels:
        app.kubernetes.io/name: uavrecon
        app.kubernetes.io/component: sweep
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
        - name: run-index
          image: uavrecon:latest
          imagePullPolicy: IfNotPresent
          command: [/usr/local/bin/uavrecon]
          args:
            - sweep
            - run-index
            - /sweeps/sweep.json
            - --index
            - $(JOB_COMPLETION_INDEX)
            - --sweep-id
            - $(SWEEP_ID)
            - --out
            - /results
          env:
            # The Job controller adds this variable too; declaring it here makes the
            # $(JOB_COMPLETION_INDEX) in args expand on every Kubernetes version.
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
            - name: SWEEP_ID
              valueFrom:
                configMapKeyRef:
                  name: uavrecon-sweep
                  key: sweep-id
          # One mission: one core while it flies (Embree rendering, SLAM, Bullet).
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 3Gi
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
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: sweep
          configMap:
            name: uavrecon-sweep
        - name: results
          persistentVolumeClaim:
            claimName: uavrecon-results
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
