# The lab cluster: namespace uavrecon-lab, the voxel-resolution sweep of sweep.json
# (3 resolutions x 3 trials = 9 missions), 3 mission pods at once.
#   kubectl kustomize deploy/k8s/overlays/lab        # what is applied
#   kubectl apply -k deploy/k8s/overlays/lab
# After changing sweep.json, set the Job's completions in sweep-job-patch.yaml to
# `uavrecon sweep count deploy/k8s/overlays/lab/sweep.json` (tests/deploy checks it).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization

namespace: uavrecon-lab

labels:
  - pairs:
      environment: lab
    includeSelectors: false

resources:
  - namespace.yaml
  - ../../base

# The sweep file and its id, mounted by the sweep Jobs at /sweeps. No name hash: the Jobs name
# the ConfigMap as it is (a Job's pod template cannot change once created anyway).
generatorOptions:
  disableNameSuffixHash: true
configMapGenerator:
  - name: uavrecon-sweep
    files:
      - sweep.json
    literals:
      - sweep-id=lab-voxel-resolution

patches:
  - path: sweep-job-patch.yaml
  - path: server-config-patch.yaml
