"""Serving the dashboard: ``tire2d serve`` (:mod:`app.serve.server`) and the memory it gives
back after a class (:mod:`app.serve.memory`). It imports the dashboard; nothing imports it."""
