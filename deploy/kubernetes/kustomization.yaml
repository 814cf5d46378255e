# kubectl apply -k deploy/kubernetes (after replacing the Secret's CHANGE_ME and the image).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - secret.example.yaml
  - postgres.yaml
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - ingress.yaml
