"""Analysis tools: backbone shape fitting, deviation metrics, batched-backend agreement."""
