# The farm's two tokens, as an example: clients (submit, status, ...) send the client token,
# workers send the worker token, and the master refuses each on the other's API. Do not apply
# these values; make your own, e.g.
#   kubectl create secret generic tessera-tokens \
#     --from-literal=client-token="$(openssl rand -hex 32)" \
#     --from-literal=worker-token="$(openssl rand -hex 32)"
apiVersion: v1
kind: Secret
metadata:
  name: tessera-tokens
  labels: { app.kubernetes.io/name: tessera }
type: Opaque
stringData:
  client-token: example-client-token-replace-me
  worker-token: example-worker-token-replace-me
