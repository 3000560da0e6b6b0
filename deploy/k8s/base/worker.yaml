# The batch worker: Celery tasks (one per job item) that plan with NOVA's core and ask the
# animator for each clip through NOVA's API (NOVA_URL). It runs from the NOVA image. The
# broker and the job store come from the Secret `gesture-secrets`; results go where
# NOVA_RESULTS_URL says (the shared volume `nova-data` here, a bucket in production), where NOVA
# serves them from. Its health endpoints (/healthz alive, /readyz connected to broker, job
# store and result store) are on NOVA_WORKER_HEALTH_PORT. Scaled
# on CPU; items are leased and acknowledged late, so a pod that is drained or killed loses no
# item.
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
            - name: NOVA_WORKER_API_KEY
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: worker-api-key
            - name: NOVA_WEBHOOK_SECRET
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: webhook-secret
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
            # The results bucket's keys (NOVA_RESULTS_URL=s3://...), optional: without them
            # boto3's credential chain applies (e.g. the pod's web identity).
            - name: NOVA_S3_ACCESS_KEY_ID
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: s3-access-key-id
                  optional: true
            - name: NOVA_S3_SECRET_ACCESS_KEY
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: s3-secret-access-key
                  optional: true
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
            - name: data
              mountPath: /data
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 512Mi
        - name: data
          persistentVolumeClaim:
            claimName: nova-data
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
