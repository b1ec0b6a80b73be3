apiVersion: apps/v1
kind: Deployment
metadata:
  name: uavrecon
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: server
spec:
  # One server only: SQLite (WAL) on a ReadWriteOnce volume. Recreate stops the old pod before
  # the new one mounts the volume; RollingUpdate would run two servers on one database.
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: uavrecon
      app.kubernetes.io/component: server
  template:
    metadata:
      labels:
        app.kubernetes.io/name: uavrecon
        app.kubernetes.io/component: server
    spec:
      # Longer than GRACE_PERIOD_S (30): SIGTERM lets running missions finish for 30 s, then the
      # server cancels and records them and exits 0 before the kubelet would kill it.
      terminationGracePeriodSeconds: 45
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: uavrecon-server
          image: uavrecon:latest
          # Explicit: with the tag `latest` Kubernetes would default to Always and fail on a node
          # that has the locally built image but no registry to pull it from.
          imagePullPolicy: IfNotPresent
          command: [/usr/local/bin/uavrecon-server]
          args:
            - --data-dir=$(DATA_DIR)
            - --grpc-address=$(GRPC_ADDRESS)
            - --http-address=$(HTTP_ADDRESS)
            - --web-dir=$(WEB_DIR)
            - --workers=$(WORKERS)
            - --queue-capacity=$(QUEUE_CAPACITY)
            - --grace-period-s=$(GRACE_PERIOD_S)
            # Auth on, TLS on (docs/deploy.md, Kubernetes, makes the two Secrets): tokens from
            # Secret uavrecon-auth, certificate and key from the kubernetes.io/tls Secret uavrecon-tls.
            - --auth-tokens=/etc/uavrecon/auth/tokens
            - --tls-cert=/etc/uavrecon/tls/tls.crt
            - --tls-key=/etc/uavrecon/tls/tls.key
          envFrom:
            - configMapRef:
                name: uavrecon-server-config
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: http
              containerPort: 8080
              protocol: TCP
          # GET /healthz over HTTPS (it needs no token): the kubelet's gRPC probe cannot speak TLS,
          # and its HTTPS probe does not verify the certificate. Host: localhost, a name the
          # server answers to whatever --http-allowed-host says.
          startupProbe:
            httpGet:
              path: /healthz
              port: 8080
              scheme: HTTPS
              httpHeaders:
                - name: Host
                  value: localhost
            periodSeconds: 2
            failureThreshold: 60
          readinessProbe:
            httpGet:
              path: /healthz
              port: 8080
              scheme: HTTPS
              httpHeaders:
                - name: Host
                  value: localhost
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: 8080
              scheme: HTTPS
              httpHeaders:
                - name: Host
                  value: localhost
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "3"
              memory: 6Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: data
              mountPath: /var/lib/uavrecon
            - name: tmp
              mountPath: /tmp
            - name: auth
              mountPath: /etc/uavrecon/auth
              readOnly: true
            - name: tls
              mountPath: /etc/uavrecon/tls
              readOnly: true
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: uavrecon-data
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
        # Readable by the server's group (fsGroup) only.
        - name: auth
          secret:
            secretName: uavrecon-auth
            defaultMode: 0440
            items:
              - key: tokens
                path: tokens
        - name: tls
          secret:
            secretName: uavrecon-tls
            defaultMode: 0440
