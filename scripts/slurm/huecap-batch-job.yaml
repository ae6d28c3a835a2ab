# A huecap batch manifest as a Kubernetes Indexed Job: `completions` pods, pod k running shard k
# (`huecap batch --shard auto` reads JOB_COMPLETION_INDEX, and HUECAP_SHARDS, which must equal
# `completions`). The manifest's folder is a volume every pod mounts read-write; outputs are
# renamed into place when complete. A failed row makes its pod exit 1; re-creating the Job
# finishes only what is missing.
#
#   kubectl apply -f scripts/slurm/huecap-batch-job.yaml
#   kubectl exec ... huecap batch status /takes/takes.csv
apiVersion: batch/v1
kind: Job
metadata:
  name: huecap-batch
spec:
  completionMode: Indexed
  completions: 3            # the number of shards: keep HUECAP_SHARDS equal
  parallelism: 3
  backoffLimit: 6
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: huecap
          image: huecap:latest          # an image with huecap installed (cmake --install / the .deb)
          command: ["huecap", "batch", "/takes/takes.csv", "--shard", "auto", "--jobs", "2"]
          env:
            - name: HUECAP_SHARDS
              value: "3"
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: takes
              mountPath: /takes
      volumes:
        - name: takes
          persistentVolumeClaim:
            claimName: huecap-takes     # ReadWriteMany: every pod writes its own rows' outputs
