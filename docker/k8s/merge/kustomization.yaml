# The merge Job, applied once every shard of the evaluation has completed:
#   kubectl apply -k docker/k8s/merge
# Name the same image as in ../kustomization.yaml.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - eval-merge-job.yaml
images:
  - name: selp
    newName: selp
    newTag: 0.1.0
