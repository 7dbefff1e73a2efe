# selpd as a horizontally scaled, stateless service: a Deployment, a
# ClusterIP Service in front of it, and an autoscaler on CPU. Build the image
# and push it to your registry first, then apply through the kustomization,
# which names the image (docker/README.md):
#   kubectl apply -k docker/k8s
# The Deployment sets no replica count: the autoscaler owns it (2-20), so a
# later apply does not reset it. Meets the "restricted" Pod Security level.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: selpd
  labels: {app: selpd}
spec:
  selector:
    matchLabels: {app: selpd}
  template:
    metadata:
      labels: {app: selpd}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: selpd
          image: selp:0.1.0
          imagePullPolicy: IfNotPresent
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
            capabilities: {drop: [ALL]}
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
