apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_WEBHOOK_ALLOWED_HOSTS: hooks.example.com
  # The public name the Ingress routes to NOVA, besides the in-cluster names.
  NOVA_ALLOWED_HOSTS: gesture.example.com,nova,localhost,127.0.0.1
  # Results in an S3-compatible bucket instead of the shared volume (nova.jobs.results_s3);
  # its keys come from the Secret (s3-access-key-id, s3-secret-access-key) or the pod's
  # identity. For a bucket not on AWS, set NOVA_S3_ENDPOINT_URL (e.g. http://minio.storage:9000).
  NOVA_RESULTS_URL: s3://gesture-job-results/jobs
  NOVA_S3_REGION: eu-central-1
