# ingress-nginx in front of the srblab Service (docs/DEPLOY.md "A front for exposed
# deployments"): the per-Ingress settings of deploy/nginx/srblab.conf.template as annotations.
# The per-connection timeouts are controller-wide ConfigMap keys in ingress-nginx:
# ingress-nginx/controller-configmap.yaml (not in kustomization.yaml: it configures the shared
# controller). Replace the host; add tls with your certificate's Secret.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: srblab
  labels:
    app.kubernetes.io/name: srblab
  annotations:
    nginx.ingress.kubernetes.io/proxy-body-size: "16m"
    nginx.ingress.kubernetes.io/client-body-buffer-size: "1m"
    nginx.ingress.kubernetes.io/proxy-request-buffering: "on"
    nginx.ingress.kubernetes.io/proxy-buffering: "on"
    nginx.ingress.kubernetes.io/proxy-connect-timeout: "5"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "60"
    nginx.ingress.kubernetes.io/proxy-read-timeout: "120"
    nginx.ingress.kubernetes.io/limit-connections: "64"
spec:
  ingressClassName: nginx
  rules:
    - host: srblab.example.com
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: srblab
                port:
                  name: http
