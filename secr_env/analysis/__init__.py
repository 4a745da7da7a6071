"""Analysis tools: backbone shape fitting and deviation metrics."""
