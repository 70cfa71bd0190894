"""The EMD Suspension Lab user interfaces: CLI and viser dashboard (figures live here)."""
