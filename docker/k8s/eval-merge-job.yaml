# Combines the shard reports of eval-job.yaml into /reports/merged
# (report.json, report.md, SVG plots), once every shard has completed.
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
        fsGroup: 10001
      containers:
        - name: merge
          image: selp:latest
          command: ["/bin/sh", "-c"]
          args:
            - selp eval merge /reports/shard-*/report.json --out /reports/merged
          volumeMounts:
            - {name: reports, mountPath: /reports}
      volumes:
        - name: reports
          persistentVolumeClaim: {claimName: selp-reports}
