# Combines the shard reports of eval-job.yaml into /reports/merged
# (report.json, report.md, SVG plots), once every shard has completed; it
# fails when a shard's report is missing.
#   kubectl apply -k docker/k8s/merge
apiVersion: batch/v1
kind: Job
metadata:
  name: selp-eval-merge
spec:
  backoffLimit: 2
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
        - name: merge
          image: selp:0.1.0
          imagePullPolicy: IfNotPresent
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          command: ["/bin/sh", "-c"]
          args:
            - selp eval merge /reports/shard-*/report.json --out /reports/merged
          volumeMounts:
            - {name: reports, mountPath: /reports}
      volumes:
        - name: reports
          persistentVolumeClaim: {claimName: selp-reports}
