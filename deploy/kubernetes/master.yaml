# The master: one replica with its job store (SQLite) and tile spool on a ReadWriteOnce volume.
# A StatefulSet keeps the volume and the name tessera-master-0 across restarts and rescheduling;
# a restarted master resumes every job from its store.
#
# Image: localhost/tessera:0.1.0, built by `podman build -f deploy/Containerfile` (see
# docs/DEPLOY.md). Push it to your cluster's registry and change `image:`, or import it on the
# nodes; IfNotPresent never pulls an image that a node already has.
#
# Two Services: the headless tessera-master gives the pod its stable DNS name
# (tessera-master-0.tessera-master), which workers use; the ClusterIP tessera-api is the address
# for clients inside the cluster (tessera submit --master tessera-api:7070), the web monitor
# (http://tessera-api:7074/, sign in with the client token) and the metrics
# (http://tessera-api:7075/metrics, Authorization: Bearer <client token>). Both are plain HTTP:
# keep them inside the cluster, or put a TLS proxy or ingress in front of the monitor.
apiVersion: v1
kind: Service
metadata:
  name: tessera-master
  labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
spec:
  clusterIP: None
  selector: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
  ports:
    - { name: grpc, port: 7070, targetPort: grpc }
---
apiVersion: v1
kind: Service
metadata:
  name: tessera-api
  labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
spec:
  type: ClusterIP
  selector: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
  ports:
    - { name: grpc, port: 7070, targetPort: grpc }
    - { name: monitor, port: 7074, targetPort: monitor }
    - { name: metrics, port: 7075, targetPort: metrics }
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: tessera-master
  labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
spec:
  serviceName: tessera-master
  replicas: 1  # one master per farm: the job store is not shared
  selector:
    matchLabels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
  template:
    metadata:
      labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: master }
      # For a Prometheus that discovers pods by these annotations. Every scrape must send the
      # client token (Authorization: Bearer), so its scrape job needs `authorization:` with the
      # tessera-tokens Secret's client-token mounted as a file (docs/DEPLOY.md, Metrics).
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "7075"
        prometheus.io/path: /metrics
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001  # the volume is writable by the image's tessera user
        seccompProfile: { type: RuntimeDefault }
      terminationGracePeriodSeconds: 30
      initContainers:
        # A new claim is empty. The master makes --data and --output-root itself but only reads
        # --asset-root (copy scenes there with kubectl cp), and refuses every job while it is
        # missing, even one whose files are all uploaded.
        - name: folders
          image: localhost/tessera:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["/bin/mkdir", "-p", "/data/scenes"]
          resources:
            requests: { cpu: 10m, memory: 16Mi }
            limits: { cpu: 100m, memory: 64Mi }
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: ["ALL"] }
          volumeMounts:
            - { name: data, mountPath: /data }
      containers:
        - name: master
          image: localhost/tessera:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["master", "--listen", "0.0.0.0:7070", "--data", "/data/store",
                 "--output-root", "/data/output", "--asset-root", "/data/scenes",
                 "--monitor-listen", "0.0.0.0:7074", "--metrics-listen", "0.0.0.0:7075"]
          env:
            - name: TESSERA_CLIENT_TOKEN
              valueFrom: { secretKeyRef: { name: tessera-tokens, key: client-token } }
            - name: TESSERA_WORKER_TOKEN
              valueFrom: { secretKeyRef: { name: tessera-tokens, key: worker-token } }
          ports:
            - { name: grpc, containerPort: 7070 }
            - { name: monitor, containerPort: 7074 }
            - { name: metrics, containerPort: 7075 }
          # grpc.health.v1 on the API port: SERVING from the moment the master listens.
          readinessProbe:
            grpc: { port: 7070, service: "" }
            periodSeconds: 5
          livenessProbe:
            grpc: { port: 7070, service: "" }
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 6
          resources:
            requests: { cpu: 500m, memory: 1Gi }
            limits: { cpu: "2", memory: 4Gi }
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: ["ALL"] }
          volumeMounts:
            - { name: data, mountPath: /data }
            - { name: tmp, mountPath: /tmp }
      volumes:
        - name: tmp
          emptyDir: {}
  volumeClaimTemplates:
    # A local block volume (ReadWriteOnce), not NFS: SQLite's locks are not safe on NFS.
    # Frames land in /data/output on this volume; see docs/DEPLOY.md for getting them out.
    - metadata: { name: data }
      spec:
        accessModes: ["ReadWriteOnce"]
        resources: { requests: { storage: 50Gi } }
