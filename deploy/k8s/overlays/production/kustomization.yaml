# Production: the namespace `gesture`, more replicas and headroom, managed Redis (broker) and
# PostgreSQL (job store) outside the cluster, reached by the URLs in the Secret
# `gesture-secrets`, which the cluster's secret manager provides (referenced here, never
# written: keys worker-api-key, nova-api-keys (the clients' keys and worker-api-key),
# animator-api-key, broker-url, job-store-url, webhook-secret, s3-access-key-id,
# s3-secret-access-key). Results live in the S3-compatible bucket that settings.yaml names.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: gesture
resources:
  - ../../base
patches:
  - path: settings.yaml
  - path: scale.yaml
