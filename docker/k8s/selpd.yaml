# selpd as a horizontally scaled, stateless service: a Deployment, a
# ClusterIP Service in front of it, and an autoscaler on CPU. Build and push
# the image from the repository root first (docker/Dockerfile), then:
#   kubectl apply -f docker/k8s/selpd.yaml
apiVersion: apps/v1
kind: Deployment
metadata:
  name: selpd
  labels: {app: selpd}
spec:
  replicas: 3
  selector:
    matchLabels: {app: selpd}
  template:
    metadata:
      labels: {app: selpd}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: selpd
          image: selp:latest
          command: ["selpd", "--host", "0.0.0.0", "--port", "8080"]
          env:
            - {name: SELP_LOG_LEVEL, value: warn}
          ports:
            - {name: http, containerPort: 8080}
          # /readyz: ready to take requests; /healthz: the process is alive.
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 15
            failureThreshold: 3
          resources:
            requests: {cpu: "1", memory: 512Mi}
            limits: {cpu: "2", memory: 2Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
---
apiVersion: v1
kind: Service
metadata:
  name: selpd
  labels: {app: selpd}
spec:
  selector: {app: selpd}
  ports:
    - {name: http, port: 8080, targetPort: http}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: selpd
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: selpd
  minReplicas: 2
  maxReplicas: 20
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
