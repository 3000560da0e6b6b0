# Settings every pod reads (environment variables named as in the services' settings classes).
# URLs with credentials and secrets are not here: they come from the Secret `gesture-secrets`
# (keys `broker-url`, `job-store-url`, `webhook-secret`, `worker-api-key`, `nova-api-keys`,
# `animator-api-key`, and optionally `s3-access-key-id`, `s3-secret-access-key` for a results
# bucket), which an overlay or the cluster's secret manager provides.
#
# Security: every write needs an API key (NOVA: `nova-api-keys`, which must include the
# worker's `worker-api-key`, since the worker calls NOVA's public API; the animator:
# `animator-api-key`, the one NOVA presents). Each service answers only the Host names listed
# here (the Service's name for calls inside the cluster, localhost for the probes); an overlay
# adds the public name its Ingress routes. Worker processes per pod follow the CPU limit (2).
apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_HOST: 0.0.0.0
  NOVA_PORT: "8001"
  NOVA_LOG_LEVEL: INFO
  NOVA_DATA_DIR: /data
  NOVA_URL: http://nova:8001
  NOVA_RESULTS_URL: file:///data/job-results
  ANIMATOR_URL: http://animator:8002
  ANIMATOR_HOST: 0.0.0.0
  ANIMATOR_PORT: "8002"
  ANIMATOR_LOG_LEVEL: INFO
  NOVA_WORKERS: "2"
  ANIMATOR_WORKERS: "2"
  NOVA_ALLOWED_HOSTS: nova,localhost,127.0.0.1
  ANIMATOR_ALLOWED_HOSTS: animator,localhost,127.0.0.1
