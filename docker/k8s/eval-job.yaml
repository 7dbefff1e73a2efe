# A sharded batch evaluation through the selpd Service (selpd.yaml): an
# Indexed Job whose pod k evaluates shard k/N of a generated test set, then
# a merge Job (merge/) that combines the shard reports exactly. Every pod
# generates the same dataset from the same seed, so no input volume is
# needed; the reports go to a ReadWriteMany volume (where the cluster's
# storage classes have none, see docker/README.md). Change SHARDS together
# with completions and parallelism.
#   kubectl apply -k docker/k8s
#   kubectl wait --for=condition=complete job/selp-eval --timeout=2h
#   kubectl apply -k docker/k8s/merge
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: selp-reports
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests: {storage: 1Gi}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: selp-eval
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: eval
          image: selp:0.1.0
          imagePullPolicy: IfNotPresent
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          env:
            - {name: SHARDS, value: "4"}
            - {name: DOMAIN, value: drone}
            - {name: TASKS, value: "500"}
            - {name: SEED, value: "7"}
            - {name: PLANNERS, value: "selp,unconstrained,reprompt,bfs,optimal"}
          command: ["/bin/sh", "-c"]
          args:
            - >
              selp dataset generate --domain "$DOMAIN" --tasks "$TASKS"
              --seed "$SEED" --out /tmp/dataset.jsonl &&
              selp eval --dataset /tmp/dataset.jsonl
              --server http://selpd:8080 --compare "$PLANNERS"
              --concurrency 8 --shard "$JOB_COMPLETION_INDEX/$SHARDS"
              --out "/reports/shard-$JOB_COMPLETION_INDEX" --no-progress
          volumeMounts:
            - {name: reports, mountPath: /reports}
            # The root file system is read-only; the dataset goes here.
            - {name: tmp, mountPath: /tmp}
          resources:
            requests: {cpu: 500m, memory: 256Mi}
      volumes:
        - name: reports
          persistentVolumeClaim: {claimName: selp-reports}
        - name: tmp
          emptyDir: {sizeLimit: 256Mi}
