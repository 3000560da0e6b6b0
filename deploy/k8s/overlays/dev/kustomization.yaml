# Development on one small cluster (kind, minikube): everything in the namespace `gesture-dev`,
# one replica each, Redis and PostgreSQL run here, and a
# generated Secret with development values (never use them elsewhere).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: gesture-dev
resources:
  - ../../base
  - redis.yaml
  - postgres.yaml
patches:
  - path: small.yaml
secretGenerator:
  - name: gesture-secrets
    literals:
      - worker-api-key=dev-key-change-me
      - nova-api-keys=dev-client-key-change-me,dev-key-change-me
      - animator-api-key=dev-animator-key-change-me
      - broker-url=redis://redis:6379/0
      - job-store-url=postgresql://gesture:gesture@postgres:5432/gesture
      - webhook-secret=dev-webhook-secret
      - postgres-password=gesture
