# Workers: a Deployment to scale at will (kubectl scale deployment tessera-worker --replicas=N).
# Each worker renders with as many threads as its CPU limit (downward API), not with every core
# of its node. It serves grpc.health.v1 on port 7071: "readiness" is NOT_SERVING while the
# worker cannot reach its master, "liveness" is SERVING while the process runs (a master outage
# makes workers unready, not restarted).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: tessera-worker
  labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: worker }
spec:
  replicas: 4
  selector:
    matchLabels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: worker }
  template:
    metadata:
      labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: worker }
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: { type: RuntimeDefault }
      # SIGTERM stops a worker in order; a tile cut off is leased again by another worker.
      terminationGracePeriodSeconds: 30
      containers:
        - name: worker
          image: localhost/tessera:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["worker", "--master", "tessera-master-0.tessera-master:7070",
                 "--threads", "$(TESSERA_THREADS)", "--cache", "/cache/tessera",
                 "--health-listen", "0.0.0.0:7071"]
          env:
            - name: TESSERA_WORKER_TOKEN
              valueFrom: { secretKeyRef: { name: tessera-tokens, key: worker-token } }
            # limits.cpu in whole cores, rounded up (a limit of 1500m gives 2 threads).
            - name: TESSERA_THREADS
              valueFrom:
                resourceFieldRef: { containerName: worker, resource: limits.cpu, divisor: "1" }
          ports:
            - { name: health, containerPort: 7071 }
          readinessProbe:
            grpc: { port: 7071, service: readiness }
            periodSeconds: 5
          livenessProbe:
            grpc: { port: 7071, service: liveness }
            initialDelaySeconds: 5
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: { cpu: "2", memory: 2Gi }
            limits: { cpu: "2", memory: 4Gi }
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: ["ALL"] }
          volumeMounts:
            # The worker makes --cache itself and refuses one it does not own; an emptyDir's
            # root belongs to root, so the cache is a folder inside it.
            - { name: cache, mountPath: /cache }
            - { name: tmp, mountPath: /tmp }
      volumes:
        - name: cache
          emptyDir: { sizeLimit: 10Gi }
        - name: tmp
          emptyDir: {}
---
# Node drains and upgrades take workers away one at a time; their tiles are leased again.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: tessera-worker
  labels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: worker }
spec:
  maxUnavailable: 1
  selector:
    matchLabels: { app.kubernetes.io/name: tessera, app.kubernetes.io/component: worker }
