# Settings every pod reads (environment variables named as in the services' settings classes).
# Keys and URLs with credentials are not here: they come from the Secret `gesture-secrets`
# (keys `api-keys`, `worker-api-key`, `broker-url`, `job-store-url`, `webhook-secret`), which an
# overlay or the
# cluster's secret manager provides.
apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_HOST: 0.0.0.0
  NOVA_PORT: "8001"
  NOVA_LOG_LEVEL: INFO
  NOVA_DATA_DIR: /data
  NOVA_WORKERS: "2"
  NOVA_API_KEYS_FILE: /run/secrets/gesture/api-keys
  # The Service's names, and localhost for the kubelet's probes (which send Host: localhost).
  NOVA_ALLOWED_HOSTS: nova,nova.gesture.svc,nova.gesture.svc.cluster.local,localhost
  NOVA_URL: http://nova:8001
  NOVA_RESULTS_URL: file:///data/job-results
  ANIMATOR_URL: http://animator:8002
  ANIMATOR_HOST: 0.0.0.0
  ANIMATOR_PORT: "8002"
  ANIMATOR_LOG_LEVEL: INFO
  ANIMATOR_WORKERS: "2"
  ANIMATOR_API_KEYS_FILE: /run/secrets/gesture/api-keys
  ANIMATOR_ALLOWED_HOSTS: animator,animator.gesture.svc,animator.gesture.svc.cluster.local,localhost
