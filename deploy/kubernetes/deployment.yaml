# srblab replicas sharing one PostgreSQL run store (docs/DEPLOY.md). The image is the repo's
# Dockerfile, pushed to your registry: replace the image name.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: srblab
  labels:
    app.kubernetes.io/name: srblab
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: srblab
  template:
    metadata:
      labels:
        app.kubernetes.io/name: srblab
    spec:
      # srblab drains for up to --drain-timeout (30 s) on SIGTERM: give it that and a margin.
      terminationGracePeriodSeconds: 45
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: srblab
          image: registry.example.com/srblab:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["srblab", "serve", "--host", "0.0.0.0", "--port", "8080", "--data-dir", "/data"]
          ports:
            - name: http
              containerPort: 8080
          env:
            - name: SRBLAB_STORE
              valueFrom:
                secretKeyRef:
                  name: srblab-store
                  key: url
            # The pod name: unique among live replicas, which the lease rule needs.
            - name: SRBLAB_INSTANCE
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
            # Job workers default to the node's core count; match the CPU limit instead.
            - name: SRBLAB_WORKERS
              value: "2"
            # Connections come from the ingress controller's pods: ingress-nginx's
            # limit-connections (ingress.yaml) is the per-client cap.
            - name: SRBLAB_MAX_CONNECTIONS_PER_ADDRESS
              value: "0"
          resources:
            requests:
              cpu: 500m
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 2Gi
          readinessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
            - name: tmp
              mountPath: /tmp
      volumes:
        # Runs live in PostgreSQL; /data is only scratch (and HOME) with --store postgresql.
        - name: data
          emptyDir: {}
        - name: tmp
          emptyDir: {}
