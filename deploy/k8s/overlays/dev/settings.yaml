apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_ALLOWED_HOSTS: nova,nova.gesture-dev.svc,nova.gesture-dev.svc.cluster.local,localhost
  ANIMATOR_ALLOWED_HOSTS: animator,animator.gesture-dev.svc,animator.gesture-dev.svc.cluster.local,localhost
