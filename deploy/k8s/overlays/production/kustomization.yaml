# Production: the namespace `gesture`, more replicas and headroom, managed Redis (broker) and
# PostgreSQL (job store) and an S3-compatible bucket (results) outside the cluster, reached by
# the URLs in the Secret `gesture-secrets`, which the cluster's secret manager provides (it is
# referenced here, never written: keys api-keys, broker-url, job-store-url, webhook-secret,
# s3-access-key-id, s3-secret-access-key).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: gesture
resources:
  - ../../base
patches:
  - path: settings.yaml
  - path: scale.yaml
