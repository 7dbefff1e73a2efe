# The daemon and the sharded evaluation. Name your image here (or with
# `kustomize edit set image selp=REGISTRY/selp:TAG`), then:
#   kubectl apply -k docker/k8s
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - selpd.yaml
  - eval-job.yaml
images:
  - name: selp
    newName: selp
    newTag: 0.1.0
