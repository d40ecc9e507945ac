# docker compose -f docker/compose.yaml up -d   (from the repository root)
# Then, on the host: GRAINSTORM_SERVER=127.0.0.1:7878 grainstorm submit scenes/demo.json --watch
#
# The fleet profile adds PostgreSQL and three daemons sharing it (docs/server.md, Fleet); any of
# them answers for any job:
#   docker compose -f docker/compose.yaml --profile fleet up -d fleet-1 fleet-2 fleet-3
#   GRAINSTORM_SERVER=127.0.0.1:7881 grainstorm submit scenes/demo.json --watch
x-fleet-daemon: &fleet-daemon
  image: grainstorm:latest
  profiles: ["fleet"]
  depends_on:
    postgres:
      condition: service_healthy
  stop_signal: SIGTERM
  stop_grace_period: 30s
  restart: unless-stopped

services:
  postgres:
    image: postgres:15
    profiles: ["fleet"]
    environment:
      POSTGRES_USER: grainstorm
      POSTGRES_PASSWORD: grainstorm  # change it, or use a secret, beyond a test bed
      POSTGRES_DB: grainstorm
    volumes:
      - grainstorm-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "grainstorm"]
      interval: 5s
      retries: 10
  fleet-1:
    <<: *fleet-daemon
    command: ["--workers", "2", "--name", "fleet-1",
              "--store", "postgresql://grainstorm:grainstorm@postgres/grainstorm"]
    ports: ["127.0.0.1:7881:7878"]
  fleet-2:
    <<: *fleet-daemon
    command: ["--workers", "2", "--name", "fleet-2",
              "--store", "postgresql://grainstorm:grainstorm@postgres/grainstorm"]
    ports: ["127.0.0.1:7882:7878"]
  # A worker only: it opens no port, so its health check (grainstorm info) cannot answer.
  fleet-3:
    <<: *fleet-daemon
    command: ["--workers", "2", "--name", "fleet-3", "--no-listen",
              "--store", "postgresql://grainstorm:grainstorm@postgres/grainstorm"]
    healthcheck:
      disable: true

  grainstormd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: grainstorm:latest
    # Extra flags go after the entrypoint's: workers, limits, a token.
    command: ["--workers", "2"]
    ports:
      - "127.0.0.1:7878:7878"  # loopback only; put a TLS proxy in front for remote clients
      - "127.0.0.1:8080:8080"  # the read-only HTTP port: dashboard, /metrics
    volumes:
      - grainstorm-data:/var/lib/grainstorm
    # SIGTERM lets running jobs reach a step boundary and be re-queued; allow it the time.
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped

volumes:
  grainstorm-data:
  grainstorm-postgres:
