# uavrecon-server from deploy/Dockerfile, its data in a named volume, gRPC and HTTP published,
# bearer tokens from the secret file deploy/uavrecon-tokens.txt (make it first; git ignores it):
#   deploy/make-auth-tokens.sh > deploy/uavrecon-tokens.txt
#   podman compose -f deploy/compose.yaml up -d     (or: docker compose -f deploy/compose.yaml up -d)
#   export UAVRECON_TOKEN=<the full token>; build/client/uavrecon list --server 127.0.0.1:50051
#   viewer at http://127.0.0.1:8080/ (it asks for a token)
# TLS: add the certificate and key as two more secrets and --tls-cert/--tls-key to the command.
# Details: docs/deploy.md, section Container.
services:
  uavrecon:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: localhost/uavrecon:latest
    # The image's default: --grpc-address 0.0.0.0:50051 --http-address 0.0.0.0:8080
    # --auth-tokens /run/secrets/uavrecon-tokens. To change server flags, give the whole command:
    # command: ["--grpc-address", "0.0.0.0:50051", "--http-address", "0.0.0.0:8080",
    #           "--auth-tokens", "/run/secrets/uavrecon-tokens", "--workers", "4"]
    secrets:
      - uavrecon-tokens
    ports:
      - "50051:50051"   # gRPC (uavrecon CLI, grpcurl)
      - "8080:8080"     # HTTP: REST, Server-Sent Events, the web viewer
    volumes:
      - uavrecon-data:/var/lib/uavrecon
    healthcheck:
      test: ["CMD", "uavrecon", "health", "--server", "127.0.0.1:50051"]
      interval: 30s
      timeout: 10s
      start_period: 20s
      retries: 3
    # Longer than the server's --grace-period-s (30 s) so running missions end cleanly.
    stop_grace_period: 40s
    restart: unless-stopped

volumes:
  uavrecon-data:

secrets:
  uavrecon-tokens:
    file: ./uavrecon-tokens.txt
