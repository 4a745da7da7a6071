"""Analysis tools: backbone shape fitting (:mod:`.fitting`), the shape-validation pipeline
(:mod:`.validate`), batched-backend agreement (:mod:`.backend_agreement`)."""
