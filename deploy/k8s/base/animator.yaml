# The animator: stateless, CPU-bound (kinematic clips, MuJoCo simulation, software rendering).
# Scaled on CPU by the HorizontalPodAutoscaler; at least one pod stays through a voluntary
# disruption.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: animator
  labels:
    app.kubernetes.io/name: animator
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: animator
  template:
    metadata:
      labels:
        app.kubernetes.io/name: animator
    spec:
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: animator
          image: gesture/animator
          command: ["python", "-m", "service_common.serve", "animator.api.app:create_app"]
          ports:
            - name: http
              containerPort: 8002
          envFrom:
            - configMapRef:
                name: gesture-settings
          env:
            - name: ANIMATOR_API_KEYS
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: animator-api-key
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
              httpHeaders:
                - name: Host
                  value: localhost
            periodSeconds: 5
            failureThreshold: 3
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
              httpHeaders:
                - name: Host
                  value: localhost
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          startupProbe:
            httpGet:
              path: /healthz
              port: http
              httpHeaders:
                - name: Host
                  value: localhost
            periodSeconds: 2
            failureThreshold: 60
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 512Mi
---
apiVersion: v1
kind: Service
metadata:
  name: animator
  labels:
    app.kubernetes.io/name: animator
spec:
  selector:
    app.kubernetes.io/name: animator
  ports:
    - name: http
      port: 8002
      targetPort: http
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: animator
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: animator
  minReplicas: 2
  maxReplicas: 8
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: animator
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: animator
