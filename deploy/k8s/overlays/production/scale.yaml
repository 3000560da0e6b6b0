apiVersion: apps/v1
kind: Deployment
metadata:
  name: nova
spec:
  replicas: 3
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: animator
spec:
  minReplicas: 4
  maxReplicas: 32
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: worker
spec:
  minReplicas: 4
  maxReplicas: 64
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: worker
spec:
  template:
    spec:
      containers:
        - name: worker
          env:
            - name: AWS_ACCESS_KEY_ID
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: s3-access-key-id
            - name: AWS_SECRET_ACCESS_KEY
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: s3-secret-access-key
            - name: NOVA_WEBHOOK_SECRET
              valueFrom:
                secretKeyRef:
                  name: gesture-secrets
                  key: webhook-secret
