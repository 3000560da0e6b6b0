apiVersion: v1
kind: ConfigMap
metadata:
  name: gesture-settings
data:
  NOVA_WEBHOOK_ALLOWED_HOSTS: hooks.example.com
