apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_WEBHOOK_ALLOWED_HOSTS: hooks.example.com
  # The public name the Ingress routes to NOVA, besides the in-cluster names.
  NOVA_ALLOWED_HOSTS: gesture.example.com,nova,localhost,127.0.0.1
