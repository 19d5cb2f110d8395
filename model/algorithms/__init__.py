"""The paper's algorithms as a reference implementation (see registry)."""
