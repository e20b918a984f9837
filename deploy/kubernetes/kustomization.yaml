# kubectl apply -k deploy/kubernetes   (after creating the tessera-tokens Secret; see
# secret.example.yaml)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - master.yaml
  - worker.yaml
