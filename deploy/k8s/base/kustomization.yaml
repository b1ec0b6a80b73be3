# uavrecon on Kubernetes: the service (one server, its data PVC, a Service for gRPC and HTTP)
# and the sweep Jobs (an Indexed Job that flies one mission per pod, then a suspended Job
# that imports the result folders into the server). An overlay supplies the namespace, the
# sweep file (ConfigMap uavrecon-sweep) and the Job's completions = `uavrecon sweep count`.
# docs/deploy.md, section Kubernetes, has the commands.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization

labels:
  - pairs:
      app.kubernetes.io/part-of: uavrecon
    includeSelectors: false

resources:
  - server-config.yaml
  - server-data-pvc.yaml
  - server-deployment.yaml
  - server-service.yaml
  - results-pvc.yaml
  - sweep-job.yaml
  - sweep-import-job.yaml
