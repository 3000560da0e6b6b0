apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_RESULTS_URL: s3://gesture-results/jobs
  NOVA_S3_ENDPOINT_URL: https://s3.example.internal
  NOVA_WEBHOOK_ALLOWED_HOSTS: hooks.example.com
