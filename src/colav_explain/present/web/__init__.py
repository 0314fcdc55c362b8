"""present/web layer of colav_explain (see docs/architecture.md)."""
