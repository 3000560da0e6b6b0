# The batch worker: Celery tasks (one per job item) that plan with NOVA's core and ask the
# animator for each clip over HTTP. It runs from the NOVA image. The broker and the job store
# come from the Secret `gesture-secrets`, the results bucket from the ConfigMap and the
# Secret; its health endpoints (/healthz alive, /readyz connected to broker and store) are on
# NOVA_WORKER_HEALTH_PORT. Scaled on CPU; items are acknowledged late, so a pod that is
# drained or killed loses no item.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: worker
  labels:
    app.kubernetes.io/name: worker
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: worker
    spec:
      automountServiceAccountToken: false
      # An item in progress finishes or is redelivered; give it time to finish.
      terminationGracePeriodSeconds: 300
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: worker
          image: gesture/nova
          command: ["python", "-m", "nova.jobs.worker"]
          ports:
            - name: health
              containerPort: 8003
          envFrom:
            - configMapRef:
                name: gesture-settings
          env:
            - name: NOVA_WORKER_HEALTH_PORT
              value: "8003"
            - name: NOVA_BROKER_URL
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: broker-url
            - name: NOVA_JOB_STORE_URL
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: job-store-url
          readinessProbe:
            httpGet:
              path: /readyz
              port: health
            periodSeconds: 10
            failureThreshold: 3
          livenessProbe:
            httpGet:
              path: /healthz
              port: health
            initialDelaySeconds: 10
            periodSeconds: 15
            failureThreshold: 4
          resources:
            requests:
              cpu: 500m
              memory: 512Mi
            limits:
              cpu: "1"
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
            - name: secrets
              mountPath: /run/secrets/gesture
              readOnly: true
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 512Mi
        - name: secrets
          secret:
            secretName: gesture-secrets
            items:
              - key: api-keys
                path: api-keys
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: worker
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: worker
  minReplicas: 2
  maxReplicas: 16
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 75
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: worker
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: worker
