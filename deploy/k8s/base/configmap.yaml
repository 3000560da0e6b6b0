# Settings every pod reads (environment variables named as in the services' settings classes).
# URLs with credentials and secrets are not here: they come from the Secret `gesture-secrets`
# (keys `broker-url`, `job-store-url`, `webhook-secret`, `worker-api-key`, and optionally
# `s3-access-key-id`, `s3-secret-access-key` for a results bucket), which an overlay or the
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
  NOVA_URL: http://nova:8001
  NOVA_RESULTS_URL: file:///data/job-results
  ANIMATOR_URL: http://animator:8002
  ANIMATOR_HOST: 0.0.0.0
  ANIMATOR_PORT: "8002"
  ANIMATOR_LOG_LEVEL: INFO
