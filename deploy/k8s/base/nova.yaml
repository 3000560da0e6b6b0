# NOVA: plans scripts, serves the public API (and the job API), calls the animator. Its
# speaker profiles live on the shared volume `nova-data` (ReadWriteMany, so that replicas share
# them; writes are atomic renames); at least one pod stays through a voluntary disruption.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: nova
  labels:
    app.kubernetes.io/name: nova
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: nova
  template:
    metadata:
      labels:
        app.kubernetes.io/name: nova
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
        - name: nova
          image: gesture/nova
          command: ["python", "-m", "service_common.serve", "nova.api.app:create_app"]
          ports:
            - name: http
              containerPort: 8001
          envFrom:
            - configMapRef:
                name: gesture-settings
          env:
            - name: NOVA_API_KEYS
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: nova-api-keys
            - name: NOVA_ANIMATOR_API_KEY
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: animator-api-key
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
              memory: 512Mi
            limits:
              cpu: "2"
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
apiVersion: v1
kind: Service
metadata:
  name: nova
  labels:
    app.kubernetes.io/name: nova
spec:
  selector:
    app.kubernetes.io/name: nova
  ports:
    - name: http
      port: 8001
      targetPort: http
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: nova
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: nova
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: nova-data
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 5Gi
