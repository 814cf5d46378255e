# A labelled dataset made by an Indexed Job (docs/DEPLOY.md, "Datasets on Kubernetes"): pod I of
# N runs `srblab run --dataset /spec/spec.json --shard I/N` and writes archive parts I, I+N, ...
# into the shared PostgreSQL store; any srblab replica then streams the whole archive from
# GET /v1/runs/{id}/archive.tar (the id is printed by every pod). Not part of the kustomization:
# apply it once per dataset, after changing the spec, SHARDS in the args and completions:
#   kubectl apply -f deploy/kubernetes/datasets/dataset-job.yaml
apiVersion: v1
kind: ConfigMap
metadata:
  name: srblab-dataset-spec
data:
  spec.json: |
    {"draw": "random", "count": 100000, "seed": 1,
     "axes": {"fault": ["none", "outer", "inner", "roller"],
              "speed_rpm": {"min": 300, "max": 1500}, "load_N": {"min": 2000, "max": 40000},
              "length_mm": {"min": 0.5, "max": 4}, "snr_db": {"min": -5, "max": 20},
              "slip": {"min": 0, "max": 0.03}, "resonance_hz": {"min": 2000, "max": 6000}}}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: srblab-dataset
  labels:
    app.kubernetes.io/name: srblab-dataset
spec:
  completionMode: Indexed
  completions: 16  # = N in --shard
  parallelism: 16
  backoffLimitPerIndex: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: srblab-dataset
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: shard
          image: registry.example.com/srblab:0.1.0
          imagePullPolicy: IfNotPresent
          # The Job controller sets JOB_COMPLETION_INDEX (0 .. completions-1) in each pod.
          command: ["srblab"]
          args: ["run", "--dataset", "/spec/spec.json",
                 "--shard", "$(JOB_COMPLETION_INDEX)/16", "--store", "$(SRBLAB_STORE)"]
          env:
            - name: SRBLAB_STORE
              valueFrom:
                secretKeyRef:
                  name: srblab-store
                  key: url
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: spec
              mountPath: /spec
              readOnly: true
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
      volumes:
        - name: spec
          configMap:
            name: srblab-dataset-spec
