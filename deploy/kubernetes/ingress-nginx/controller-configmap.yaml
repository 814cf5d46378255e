# The controller-wide half of deploy/nginx/srblab.conf.template for ingress-nginx: merge these
# keys into your controller's ConfigMap (its name and namespace depend on how it was installed;
# the Helm chart's default is ingress-nginx-controller in ingress-nginx). They apply to every
# Ingress of that controller, which is why kustomization.yaml does not apply this file.
apiVersion: v1
kind: ConfigMap
metadata:
  name: ingress-nginx-controller
  namespace: ingress-nginx
data:
  client-header-timeout: "10"
  client-body-timeout: "10"
  keep-alive: "5"
  keep-alive-requests: "100"
  large-client-header-buffers: "4 8k"
