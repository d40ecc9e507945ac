# docker compose -f docker/compose.yaml up -d   (from the repository root)
# Then, on the host: GRAINSTORM_SERVER=127.0.0.1:7878 grainstorm submit scenes/demo.json --watch
services:
  grainstormd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: grainstorm:latest
    # Extra flags go after the entrypoint's: workers, limits, a token.
    command: ["--workers", "2"]
    ports:
      - "127.0.0.1:7878:7878"  # loopback only; put a TLS proxy in front for remote clients
    volumes:
      - grainstorm-data:/var/lib/grainstorm
    # SIGTERM lets running jobs reach a step boundary and be re-queued; allow it the time.
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped

volumes:
  grainstorm-data:
