# A master (one replica, persistent job store) and a scalable worker Deployment.
# Create the tokens first:
#   kubectl create secret generic tessera-tokens --from-literal=client=... --from-literal=worker=...
apiVersion: v1
kind: Service
metadata:
  name: tessera-master
spec:
  selector: { app: tessera-master }
  ports: [{ name: grpc, port: 7070, targetPort: 7070 }]
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: tessera-master
spec:
  serviceName: tessera-master
  replicas: 1
  selector: { matchLabels: { app: tessera-master } }
  template:
    metadata: { labels: { app: tessera-master } }
    spec:
      containers:
        - name: master
          image: tessera:latest
          args: ["master", "--listen", "0.0.0.0:7070", "--data", "/data",
                 "--output-root", "/data/output", "--asset-root", "/data/scenes"]
          env:
            - { name: TESSERA_CLIENT_TOKEN, valueFrom: { secretKeyRef: { name: tessera-tokens, key: client } } }
            - { name: TESSERA_WORKER_TOKEN, valueFrom: { secretKeyRef: { name: tessera-tokens, key: worker } } }
          ports: [{ containerPort: 7070 }]
          volumeMounts: [{ name: data, mountPath: /data }]
  volumeClaimTemplates:
    - metadata: { name: data }
      spec:
        accessModes: ["ReadWriteOnce"]
        resources: { requests: { storage: 50Gi } }
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: tessera-worker
spec:
  replicas: 4
  selector: { matchLabels: { app: tessera-worker } }
  template:
    metadata: { labels: { app: tessera-worker } }
    spec:
      containers:
        - name: worker
          image: tessera:latest
          args: ["worker", "--master", "tessera-master:7070", "--cache", "/cache"]
          env:
            - { name: TESSERA_WORKER_TOKEN, valueFrom: { secretKeyRef: { name: tessera-tokens, key: worker } } }
          resources: { requests: { cpu: "2", memory: 4Gi } }
          volumeMounts: [{ name: cache, mountPath: /cache }]
      volumes: [{ name: cache, emptyDir: {} }]
