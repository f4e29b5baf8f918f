"""The household simulator on ALFRED's real floor plans, its Environment API, and adapters (Gymnasium)."""
