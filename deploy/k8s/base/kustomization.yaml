# The gesture services on Kubernetes: NOVA, the animator and the batch worker, with their
# Services, probes, limits, autoscalers and disruption budgets. Overlays add where the broker,
# job store and results live: overlays/production references managed Redis and PostgreSQL,
# overlays/dev runs both inside the namespace.
#
# Render: kubectl kustomize deploy/k8s/overlays/production
# The images below are the ones docker-compose.yml builds (a test checks that they agree); a
# release changes the tag here.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: gesture
    includeSelectors: false
resources:
  - configmap.yaml
  - animator.yaml
  - nova.yaml
  - worker.yaml
images:
  - name: gesture/nova
    newTag: dev
  - name: gesture/animator
    newTag: dev
