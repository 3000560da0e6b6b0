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
