# uavrecon-server from deploy/Dockerfile, its data in a named volume, gRPC and HTTP published.
#   podman compose -f deploy/compose.yaml up -d     (or: docker compose -f deploy/compose.yaml up -d)
#   build/client/uavrecon health --server 127.0.0.1:50051; viewer at http://127.0.0.1:8080/
# Details: docs/deploy.md, section Container.
services:
  uavrecon:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: localhost/uavrecon:latest
    # The image's default: --grpc-address 0.0.0.0:50051 --http-address 0.0.0.0:8080.
    # To change server flags, give the whole command, e.g.:
    # command: ["--grpc-address", "0.0.0.0:50051", "--http-address", "0.0.0.0:8080", "--workers", "4"]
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
