# One host: nginx in front of two srblab replicas on PostgreSQL (`docker compose -f
# deploy/compose.yaml up --build`, on 127.0.0.1:8080), or srblab alone on SQLite in a named volume
# (`docker compose -f deploy/compose.yaml --profile sqlite up --build srblab-sqlite`, on port
# 8081). Set POSTGRES_PASSWORD in the environment or a .env file. The front's settings are
# deploy/nginx/srblab.conf.template (docs/DEPLOY.md "A front for exposed deployments").
name: srblab
services:
  postgres:
    image: postgres:15-bookworm
    environment:
      POSTGRES_USER: srblab
      POSTGRES_DB: srblab
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-srblab-change-me}
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "srblab", "-d", "srblab"]
      interval: 5s
      timeout: 3s
      retries: 10
    restart: unless-stopped

  srblab:
    build:
      context: ..
      dockerfile: Dockerfile
    image: srblab:local
    command: ["srblab", "serve", "--host", "0.0.0.0", "--port", "8080", "--data-dir", "/data"]
    environment:
      SRBLAB_STORE: postgresql://srblab:${POSTGRES_PASSWORD:-srblab-change-me}@postgres:5432/srblab
      # Behind the front every connection comes from nginx, whose limit_conn is the per-client
      # cap; srblab's own per-address cap would count nginx as one client.
      SRBLAB_MAX_CONNECTIONS_PER_ADDRESS: "0"
    expose:
      - "8080"
    deploy:
      replicas: 2
    depends_on:
      postgres:
        condition: service_healthy
    stop_grace_period: 40s
    restart: unless-stopped

  nginx:
    image: nginx:stable-bookworm
    environment:
      SRBLAB_UPSTREAM: srblab:8080
      SRBLAB_FRONT_PORT: "8080"
    volumes:
      # The image's entrypoint fills the template into /etc/nginx/conf.d/srblab.conf.
      - ./nginx/srblab.conf.template:/etc/nginx/templates/srblab.conf.template:ro
    ports:
      - "127.0.0.1:8080:8080"
    depends_on:
      srblab:
        condition: service_healthy
    restart: unless-stopped

  srblab-sqlite:
    profiles: ["sqlite"]
    build:
      context: ..
      dockerfile: Dockerfile
    image: srblab:local
    command: ["srblab", "serve", "--host", "0.0.0.0", "--port", "8080", "--data-dir", "/data"]
    volumes:
      - srblab-data:/data
    ports:
      - "127.0.0.1:8081:8080"
    stop_grace_period: 40s
    restart: unless-stopped

volumes:
  pgdata:
  srblab-data:
