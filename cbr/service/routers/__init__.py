"""The service's routers, one per resource: info (health, info), cases, retrievals, page."""
