# `uavrecon` in the namespace: gRPC for the CLI (uavrecon --server uavrecon:50051) and the
# import Job, HTTP for the REST API and the web viewer; both over TLS (the server's
# --tls-cert), so no appProtocol says h2c or plain http.
apiVersion: v1
kind: Service
metadata:
  name: uavrecon
  labels:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: uavrecon
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
    - name: http
      port: 8080
      targetPort: http
      protocol: TCP
      appProtocol: https
