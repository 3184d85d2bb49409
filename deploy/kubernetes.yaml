# tire2d on Kubernetes: a Deployment of 3 pods and a Service with session affinity, plus an
# Ingress (ingress-nginx) with cookie affinity and long websocket timeouts.
#   kubectl apply -f deploy/kubernetes.yaml
# Replace tire2d.example.org by the host name your users type. Not run here (see
# docs/deploy.md); only parsed (tests/test_deploy_files.py: kinds, ports, affinity, env).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: tire2d
  labels: {app: tire2d}
spec:
  replicas: 3
  selector:
    matchLabels: {app: tire2d}
  template:
    metadata:
      labels: {app: tire2d}
    spec:
      containers:
        - name: tire2d
          image: tire2d:latest
          ports:
            - {name: http, containerPort: 5006}
          env:
            - name: TIRE2D_ALLOW_WEBSOCKET_ORIGIN
              value: "tire2d.example.org"
            - name: TIRE2D_NUM_PROCS
              value: "1"
          resources:
            requests: {cpu: "1", memory: 512Mi}
            limits: {memory: 1Gi}
          readinessProbe:
            httpGet: {path: /liveness, port: http}
            periodSeconds: 10
          livenessProbe:
            httpGet: {path: /liveness, port: http}
            initialDelaySeconds: 20
            periodSeconds: 30
---
apiVersion: v1
kind: Service
metadata:
  name: tire2d
spec:
  selector: {app: tire2d}
  ports:
    - {name: http, port: 80, targetPort: http}
  # traffic through the Service's address: one client IP stays on one pod (3 h)
  sessionAffinity: ClientIP
  sessionAffinityConfig:
    clientIP: {timeoutSeconds: 10800}
---
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: tire2d
  annotations:
    # ingress-nginx sends traffic to the pods directly (not through the Service's address),
    # so the Service's ClientIP affinity does not apply there: affinity by cookie instead
    nginx.ingress.kubernetes.io/affinity: "cookie"
    nginx.ingress.kubernetes.io/session-cookie-name: "tire2d_route"
    nginx.ingress.kubernetes.io/session-cookie-max-age: "10800"
    nginx.ingress.kubernetes.io/proxy-read-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "3600"
spec:
  rules:
    - host: tire2d.example.org
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: tire2d
                port: {name: http}
